"""The biped of paper 003, after Peking University's PKU-HR3 humanoid, as a :class:`BodyPlan`.

PKU-HR3 (paper 003 sec. III.A) is 56 cm tall and weighs 3.51 kg; per leg it has 3 hip, 1 knee
and 2 ankle degrees of freedom, plus one torso joint (and arms and a head, which the paper's
walking does not move). The plan keeps the legs and the torso joint and makes arms and head
fixed masses on the torso. The paper gives no link lengths or masses beyond height and total
mass; the ones below (:class:`BipedDesign`) are chosen to match both, with servo masses of the
paper's ROBOTIS RX-28 (72 g) and RX-64 (125 g) in mind.

Frame and pose: x forward, y left, z up; the development pose stands straight, both feet flat,
every joint at 0. Per leg the three hip axes (yaw z, roll x, pitch y) meet in one point, the
hip, and the two ankle axes (pitch y, roll x) in another, the ankle: the leg has an analytic
inverse kinematics (:mod:`bodies.biped_kinematics`).

Links (index: name, mass): 0 ``pelvis`` (base, carrying the hip servos); per leg ``L``/``R``:
``hip_yaw``, ``hip_roll`` (servo blocks at the hip), ``thigh``, ``shank``, ``ankle`` (a servo
block at the ankle), ``foot`` (a flat sole); last ``torso`` on a yaw joint, with arms, head,
controller and battery as fixed solids. Active joints, in brain order: ``L.hip_yaw, L.hip_roll,
L.hip_pitch, L.knee, L.ankle_pitch, L.ankle_roll``, the same for ``R``, then ``torso_yaw``.

Servos: RX-64 (6.3 N m stall, 6.5 rad/s no-load at 18 V) on the knees and the torso (the paper
names three RX-64s without saying where; the knees carry most load), RX-28 (3.7 N m, 8.3 rad/s)
everywhere else.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bodies.errors import BodyError
from bodies.inertia import link_of_shapes
from bodies.plan import IDENTITY_QUAT, BodyPlan, Joint, Link, PlacedModule, Shape, Vec3

NAME = "biped"
FAMILY = "biped"
SIDES: tuple[str, ...] = ("L", "R")
LEG_JOINTS: tuple[str, ...] = (
    "hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"
)
"""Joints of one leg from the pelvis down (brain order within a leg)."""
LEG_AXES: tuple[Vec3, ...] = (
    (0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 1.0, 0.0), (0.0, 1.0, 0.0),
    (1.0, 0.0, 0.0),
)
"""Joint axes of a leg (world, development pose), in :data:`LEG_JOINTS` order."""

RX28_TORQUE_NM, RX28_SPEED_RAD_S = 3.7, 8.3
RX64_TORQUE_NM, RX64_SPEED_RAD_S = 6.3, 6.5

_LEG_LIMITS_RAD: tuple[tuple[float, float], ...] = (
    (-0.6, 0.6), (-0.6, 0.6), (-1.8, 1.0), (0.0, 2.4), (-1.2, 1.2), (-0.6, 0.6),
)
PELVIS_CLEARANCE_M = 0.008
"""Gap between the hip points and the pelvis's underside, for the thighs to swing."""
_GREY, _DARK, _BLUE = (0.75, 0.75, 0.78, 1.0), (0.15, 0.15, 0.18, 1.0), (0.25, 0.45, 0.85, 1.0)


@dataclass(frozen=True, kw_only=True)
class BipedDesign:
    """Dimensions (m) and masses (kg) of the biped; the defaults total 0.56 m and 3.51 kg.

    Heights at the development pose: sole 0, ankle 0.04, knee 0.19, hip 0.34, pelvis
    0.348-0.378, torso top 0.475, head top 0.56; centre of mass 0.332 (0.5 mm ahead of the
    hips). Masses: pelvis 0.40, torso with arms and head 1.88, each leg 0.615.
    """

    thigh_m: float = 0.15
    shank_m: float = 0.15
    ankle_height_m: float = 0.04
    hip_half_spacing_m: float = 0.04
    """Lateral distance of each hip from the middle plane (hips 8 cm apart)."""
    foot_size_m: tuple[float, float, float] = (0.11, 0.06, 0.012)
    """Sole length (x), width (y) and thickness (z)."""
    pelvis_size_m: tuple[float, float, float] = (0.08, 0.13, 0.03)
    torso_size_m: tuple[float, float, float] = (0.09, 0.13, 0.097)
    head_size_m: float = 0.085
    arm_size_m: tuple[float, float, float] = (0.04, 0.035, 0.16)
    pelvis_mass_kg: float = 0.40
    torso_mass_kg: float = 1.16
    """Torso frame, controller (PC-104) and battery."""
    head_mass_kg: float = 0.20
    arm_mass_kg: float = 0.26
    hip_yaw_mass_kg: float = 0.05
    hip_roll_mass_kg: float = 0.075
    thigh_mass_kg: float = 0.17
    shank_mass_kg: float = 0.15
    ankle_mass_kg: float = 0.07
    foot_mass_kg: float = 0.10

    @property
    def hip_height_m(self) -> float:
        """Height of the hip point above the sole when standing straight."""
        return self.ankle_height_m + self.thigh_m + self.shank_m

    @property
    def leg_mass_kg(self) -> float:
        return (self.hip_yaw_mass_kg + self.hip_roll_mass_kg + self.thigh_mass_kg
                + self.shank_mass_kg + self.ankle_mass_kg + self.foot_mass_kg)

    @property
    def mass_kg(self) -> float:
        return (self.pelvis_mass_kg + self.torso_mass_kg + self.head_mass_kg
                + 2 * self.arm_mass_kg + 2 * self.leg_mass_kg)

    @property
    def height_m(self) -> float:
        return (self.hip_height_m + PELVIS_CLEARANCE_M + self.pelvis_size_m[2]
                + self.torso_size_m[2] + self.head_size_m)


DEFAULT_DESIGN = BipedDesign()


def biped_plan(design: BipedDesign = DEFAULT_DESIGN) -> BodyPlan:
    """The biped as a BodyPlan (links and joints as in the module doc)."""
    if min(design.thigh_m, design.shank_m, design.ankle_height_m) <= 0.0:
        raise BodyError("biped: thigh, shank and ankle height must be > 0")
    hip_z = design.hip_height_m
    links: list[Link] = [link_of_shapes(0, "pelvis", _pelvis_shapes(design, hip_z))]
    joints: list[Joint] = []
    for side in SIDES:
        y = design.hip_half_spacing_m * (1.0 if side == "L" else -1.0)
        for name, shapes, anchor in _leg_parts(design, y):
            parent = 0 if name == "hip_yaw" else len(links) - 1
            joints.append(_leg_joint(side, name, len(joints), parent, len(links), anchor))
            links.append(link_of_shapes(len(links), f"{side}.{_LINK_OF[name]}", shapes))
    torso_anchor: Vec3 = (0.0, 0.0, hip_z + PELVIS_CLEARANCE_M + design.pelvis_size_m[2])
    links.append(link_of_shapes(len(links), "torso", _torso_shapes(design, torso_anchor[2])))
    joints.append(Joint(
        index=len(joints), name="torso_yaw", kind="revolute", parent_link=0,
        child_link=len(links) - 1, position_m=torso_anchor, axis=(0.0, 0.0, 1.0),
        lower_rad=-0.8, upper_rad=0.8, max_torque_nm=RX64_TORQUE_NM,
        max_speed_rad_s=RX64_SPEED_RAD_S, module_index=0,
    ))
    return BodyPlan(family=FAMILY, modules=_modules(links), links=tuple(links),
                    joints=tuple(joints), name=NAME)


_LINK_OF = {
    "hip_yaw": "hip_yaw", "hip_roll": "hip_roll", "hip_pitch": "thigh", "knee": "shank",
    "ankle_pitch": "ankle", "ankle_roll": "foot",
}


def _leg_parts(design: BipedDesign, y: float) -> list[tuple[str, list[Shape], Vec3]]:
    """(joint name, shapes of the link it moves, joint anchor) from the hip down."""
    hip_z = design.hip_height_m
    knee_z = hip_z - design.thigh_m
    ankle_z = design.ankle_height_m
    hip: Vec3 = (0.0, y, hip_z)
    knee: Vec3 = (0.0, y, knee_z)
    ankle: Vec3 = (0.0, y, ankle_z)
    length, width, thickness = design.foot_size_m
    beam = 0.035
    return [
        ("hip_yaw", [_box((0.035, 0.035, 0.02), (0.0, y, hip_z + 0.012),
                          design.hip_yaw_mass_kg, _DARK)], hip),
        ("hip_roll", [_box((0.05, 0.035, 0.03), (0.0, y, hip_z - 0.003),
                           design.hip_roll_mass_kg, _DARK)], hip),
        ("hip_pitch", [_box((beam, beam, design.thigh_m - 0.05),
                            (0.0, y, (hip_z + knee_z) / 2.0 - 0.005), design.thigh_mass_kg,
                            _GREY)], hip),
        ("knee", [_box((beam, beam, design.shank_m - 0.03), (0.0, y, (knee_z + ankle_z) / 2.0),
                       design.shank_mass_kg, _GREY)], knee),
        ("ankle_pitch", [_box((0.035, 0.03, 0.02), (0.0, y, ankle_z),
                              design.ankle_mass_kg, _DARK)], ankle),
        ("ankle_roll", [_box((length, width, thickness), (0.01, y, thickness / 2.0),
                             design.foot_mass_kg, _BLUE)], ankle),
    ]


def _leg_joint(side: str, name: str, index: int, parent: int, child: int, anchor: Vec3) -> Joint:
    position = LEG_JOINTS.index(name)
    lower, upper = _LEG_LIMITS_RAD[position]
    knee = name == "knee"
    return Joint(
        index=index, name=f"{side}.{name}", kind="revolute", parent_link=parent, child_link=child,
        position_m=anchor, axis=LEG_AXES[position], lower_rad=lower, upper_rad=upper,
        max_torque_nm=RX64_TORQUE_NM if knee else RX28_TORQUE_NM,
        max_speed_rad_s=RX64_SPEED_RAD_S if knee else RX28_SPEED_RAD_S, module_index=0,
    )


def _pelvis_shapes(design: BipedDesign, hip_z: float) -> list[Shape]:
    size = design.pelvis_size_m
    return [_box(size, (0.0, 0.0, hip_z + PELVIS_CLEARANCE_M + size[2] / 2.0),
                 design.pelvis_mass_kg, _GREY)]


def _torso_shapes(design: BipedDesign, base_z: float) -> list[Shape]:
    tx, ty, tz = design.torso_size_m
    ax, ay, az = design.arm_size_m
    head = design.head_size_m
    arm_y = ty / 2.0 + ay / 2.0 + 0.002
    shapes = [
        _box((tx, ty, tz), (0.0, 0.0, base_z + tz / 2.0), design.torso_mass_kg, _GREY),
        _box((head * 0.8, head * 0.9, head), (0.0, 0.0, base_z + tz + head / 2.0),
             design.head_mass_kg, _DARK),
    ]
    for sign in (1.0, -1.0):
        shapes.append(_box((ax, ay, az), (0.0, sign * arm_y, base_z + tz - az / 2.0),
                           design.arm_mass_kg, _DARK))
    return shapes


def _box(size: Vec3, position: Vec3, mass_kg: float, rgba: tuple[float, ...]) -> Shape:
    return Shape(kind="box", size_m=size, position_m=position, mass_kg=mass_kg, module_index=0,
                 rgba=rgba)  # type: ignore[arg-type]


def _modules(links: list[Link]) -> tuple[PlacedModule, ...]:
    """One module per link (the plan is not grown from modules; these are for reports)."""
    return tuple(
        PlacedModule(index=link.index, family=FAMILY, module_type=link.name.split(".")[-1],
                     parent=None if link.index == 0 else 0, parent_slot=None, rotation=0,
                     position_m=link.com_m, orientation_xyzw=IDENTITY_QUAT,
                     mass_kg=link.mass_kg, gene_id=link.index)
        for link in links
    )


def centre_of_mass_m(plan: BodyPlan) -> np.ndarray:
    """The whole body's centre of mass (m, world) at the development pose."""
    masses = np.array([link.mass_kg for link in plan.links])
    coms = np.array([link.com_m for link in plan.links])
    return np.asarray((masses[:, None] * coms).sum(axis=0) / masses.sum())


__all__ = [
    "DEFAULT_DESIGN",
    "FAMILY",
    "LEG_AXES",
    "LEG_JOINTS",
    "NAME",
    "SIDES",
    "BipedDesign",
    "biped_plan",
    "centre_of_mass_m",
]
