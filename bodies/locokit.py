"""The LocoKit quadruped of paper 000 (Fig. 2a) as a :class:`~bodies.plan.BodyPlan`.

Four legs of :mod:`bodies.locokit_leg` (a closed chain of the body, two actuator cranks and two
coupler sticks that meet in the knee) hang on a frame box that carries the eight actuators.
In the plan each leg is two open chains (base -> crank -> coupler) whose couplers are pinned
together at the knee by a :class:`~bodies.plan.LoopConstraint`; see :func:`quadruped_plan` for
how stiff that is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.spatial.transform import Rotation

from bodies.catalog import locokit as catalog
from bodies.errors import BodyError
from bodies.locokit_leg import MANUAL_LEG, LegDesign, crank_pins_mm, knee_and_foot_mm
from bodies.plan import (
    IDENTITY_QUAT,
    BodyPlan,
    Joint,
    Link,
    LoopConstraint,
    PlacedModule,
    Shape,
    Vec3,
)
from bodies.rotations import quat_to_matrix

LEG_NAMES: tuple[str, ...] = ("FL", "FR", "HL", "HR")
"""Legs in active-joint order: front-left, front-right, hind-left, hind-right."""

CRANK_NAMES: tuple[str, ...] = ("front", "rear")


@dataclass(frozen=True, kw_only=True)
class QuadrupedDesign:
    """Layout of the quadruped (metres): where the legs sit and how stiff the loops are.

    ``leg_x_m`` is the distance from the body centre to the middle of a leg's two actuators
    along x, ``leg_y_m`` the distance of an actuator's output face from the middle plane (the
    disks sit just outside it, the coupler sticks outside the disks). The axes of all eight
    actuators lie at the height ``axis_z_m`` above the body centre (0). The stance is wide
    (26 cm between the leg planes for a 19 cm tall robot): without the paper's boom (sec. 5.1),
    which held the robot upright, a narrower robot rolls over during learning.
    """

    leg: LegDesign = MANUAL_LEG
    body_size_m: tuple[float, float, float] = (0.36, 0.20, 0.05)
    leg_x_m: float = 0.14
    leg_y_m: float = 0.13
    axis_z_m: float = 0.0
    total_mass_kg: float = catalog.QUADRUPED_MASS_KG
    loop_max_force_n: float = 300.0
    """Max force of each knee LoopConstraint: about 4x the largest force one RX-10 can push
    through a crank pin (1.27 N m / 0.018 m = 71 N)."""


def quadruped_plan(design: QuadrupedDesign = QuadrupedDesign()) -> BodyPlan:
    """The 8-actuator LocoKit quadruped of paper 000 Fig. 2(a) as a BodyPlan.

    Links: link 0 is the body (frame box with the eight RX-10 actuators in it); every leg adds
    four links in this order: front crank, front coupler, rear crank, rear coupler (with foot).
    Joints: each crank hangs on a ``continuous`` *active* joint (an actuator shaft, axis +y);
    each coupler on a ``continuous`` *passive* joint (a free pin, ``active=False``, zero torque)
    at its crank pin. Active joints, in order: ``FL.front, FL.rear, FR.front, FR.rear, HL.front,
    HL.rear, HR.front, HR.rear``. At the development pose (all joint angles 0) every crank points
    straight down and the couplers meet at the knee.

    Closed loops: one :class:`LoopConstraint` per leg pins the knee point of the front coupler
    to the same point of the rear coupler (PyBullet ``createConstraint`` JOINT_POINT2POINT, built
    by ``ecosystem.sim.build``). A point-to-point pin is enough: both chains are planar (all
    their joint axes are parallel to y), so the pin only has to hold the knee in the plane.
    Stiffness: Bullet solves each pin as a hard constraint with its force capped at
    ``design.loop_max_force_n`` (300 N, about 4x what an actuator can push through its crank
    pin; the cap is never reached in walking). Position drift is corrected with Bullet's
    error-reduction parameter ``erp``: the LocoKit experiments set it to 0.8
    (``ecosystem.studies.locokit.robot.GaitSettings.loop_erp``; Bullet's default of 0.2 lets
    a knee open by up to 5 cm when a foot strikes). With 0.8 the two copies of a knee stay
    within 8 mm of each other (typically 1 mm) over 10 s of trotting
    (``tests/ecosystem/studies/test_locokit_life.py``).
    """
    base = _body_link(design)
    links: list[Link] = [base]
    joints: list[Joint] = []
    constraints: list[LoopConstraint] = []
    modules: list[PlacedModule] = [
        _module(0, "connector", None, (0.0, 0.0, 0.0), base.mass_kg)
    ]
    leg_mass = _legs_mass_kg(design.leg)
    for leg_name in LEG_NAMES:
        origin = _leg_origin_m(design, leg_name)
        leg_links, leg_joints, knee = _leg_links(design.leg, origin, leg_name, len(links))
        for link, joint in zip(leg_links, leg_joints, strict=True):
            kind = "actuator" if joint.active else "stick"
            modules.append(_module(len(modules), kind, 0, joint.position_m, link.mass_kg))
            links.append(replace(link, index=len(links)))
            joints.append(replace(joint, index=len(joints), module_index=len(modules) - 1))
        first = len(links) - 4
        constraints.append(
            LoopConstraint(
                name=f"{leg_name}.knee",
                link_a=first + 1,
                link_b=first + 3,
                point_m=knee,
                max_force_n=design.loop_max_force_n,
            )
        )
    if leg_mass * 4 >= design.total_mass_kg:
        raise BodyError("quadruped total_mass_kg is lighter than its legs")
    return BodyPlan(
        family="locokit",
        modules=tuple(modules),
        links=tuple(links),
        joints=tuple(joints),
        constraints=tuple(constraints),
        name="locokit-quadruped",
    )


def _module(
    index: int, module_type: str, parent: int | None, position_m: Vec3, mass_kg: float
) -> PlacedModule:
    return PlacedModule(
        index=index, family="locokit", module_type=module_type, parent=parent,
        parent_slot=None if parent is None else 0, rotation=0, position_m=position_m,
        orientation_xyzw=IDENTITY_QUAT, mass_kg=mass_kg, gene_id=index,
    )


def _legs_mass_kg(leg: LegDesign) -> float:
    sticks_m = (leg.front_coupler_mm + leg.rear_coupler_mm + leg.foot_extension_mm) / 1000.0
    disks = sum(
        catalog.DISK_DENSITY_KG_M3 * math.pi * (crank / 1000.0 + catalog.DISK_RIM_M) ** 2
        * catalog.DISK_THICKNESS_M
        for crank in (leg.front_crank_mm, leg.rear_crank_mm)
    )
    return (catalog.stick_mass_kg(sticks_m) + disks + catalog.FOOT_MASS_KG
            + catalog.CONNECTOR_MASS_KG)


def _body_link(design: QuadrupedDesign) -> Link:
    frame_mass = design.total_mass_kg - 4 * _legs_mass_kg(design.leg)
    actuators_mass = 8 * catalog.ACTUATOR_MASS_KG
    shapes = [
        Shape(kind="box", size_m=design.body_size_m, position_m=(0.0, 0.0, 0.0),
              mass_kg=frame_mass - actuators_mass, module_index=0, rgba=(0.2, 0.2, 0.25, 1.0))
    ]
    for leg_name in LEG_NAMES:
        origin = _leg_origin_m(design, leg_name)
        side = 1.0 if leg_name.endswith("L") else -1.0
        for x_mm in (design.leg.actuator_spacing_mm / 2.0, -design.leg.actuator_spacing_mm / 2.0):
            width, length, height = catalog.ACTUATOR_SIZE_M
            shapes.append(Shape(
                kind="box", size_m=(length, width, height),
                position_m=(origin[0] + x_mm / 1000.0, origin[1] - side * width / 2.0,
                            origin[2]),
                mass_kg=catalog.ACTUATOR_MASS_KG, module_index=0, rgba=(0.1, 0.1, 0.1, 1.0),
            ))
    return _link(0, "body", shapes)


def _leg_origin_m(design: QuadrupedDesign, leg_name: str) -> Vec3:
    x = design.leg_x_m if leg_name.startswith("F") else -design.leg_x_m
    y = design.leg_y_m if leg_name.endswith("L") else -design.leg_y_m
    return (x, y, design.axis_z_m)


def _leg_links(
    leg: LegDesign, origin: Vec3, leg_name: str, first_link: int
) -> tuple[list[Link], list[Joint], Vec3]:
    """Front crank, front coupler, rear crank, rear coupler (+foot) and their joints."""
    zero = np.zeros(1)
    p7, p8 = crank_pins_mm(leg, zero, zero)
    knee, foot, _ = knee_and_foot_mm(leg, zero, zero)
    half = leg.actuator_spacing_mm / 2.0
    outward = 1.0 if leg_name.endswith("L") else -1.0

    def world(point_mm: np.ndarray | tuple[float, float], layer_m: float) -> Vec3:
        """A leg-plane point, ``layer_m`` outside the actuator faces."""
        x_mm, z_mm = (float(v) for v in np.asarray(point_mm, dtype=float).reshape(2))
        return (origin[0] + x_mm / 1000.0, origin[1] + outward * layer_m,
                origin[2] + z_mm / 1000.0)

    disk_layer = catalog.DISK_THICKNESS_M / 2.0
    stick_layer = catalog.DISK_THICKNESS_M + catalog.STICK_DIAMETER_M
    p0, p1 = world((half, 0.0), disk_layer), world((-half, 0.0), disk_layer)
    w7, w8 = world(p7[0], stick_layer), world(p8[0], stick_layer)
    w3, w6 = world(knee[0], stick_layer), world(foot[0], stick_layer)
    foot_shape = Shape(kind="sphere", size_m=(catalog.FOOT_RADIUS_M, 0.0, 0.0), position_m=w6,
                       mass_kg=catalog.FOOT_MASS_KG, module_index=0, rgba=(0.9, 0.5, 0.1, 1.0))
    knee_shape = Shape(kind="box", size_m=(catalog.CONNECTOR_SIZE_M,) * 3, position_m=w3,
                       mass_kg=catalog.CONNECTOR_MASS_KG, module_index=0,
                       rgba=(0.9, 0.9, 0.9, 1.0))
    links = [
        _link(first_link, f"{leg_name}.front_crank", [_disk(p0, leg.front_crank_mm)]),
        _link(first_link + 1, f"{leg_name}.front_coupler", [_stick(w7, w3)]),
        _link(first_link + 2, f"{leg_name}.rear_crank", [_disk(p1, leg.rear_crank_mm)]),
        _link(first_link + 3, f"{leg_name}.rear_coupler",
              [_stick(w8, w3), _stick(w3, w6), knee_shape, foot_shape]),
    ]
    joints = [
        _joint(f"{leg_name}.front", 0, first_link, p0, active=True),
        _joint(f"{leg_name}.front.pin", first_link, first_link + 1, w7, active=False),
        _joint(f"{leg_name}.rear", 0, first_link + 2, p1, active=True),
        _joint(f"{leg_name}.rear.pin", first_link + 2, first_link + 3, w8, active=False),
    ]
    return links, joints, w3


def _joint(name: str, parent: int, child: int, position_m: Vec3, *, active: bool) -> Joint:
    return Joint(
        index=0, name=name, kind="continuous", parent_link=parent, child_link=child,
        position_m=position_m, axis=(0.0, 1.0, 0.0), lower_rad=-math.pi, upper_rad=math.pi,
        max_torque_nm=catalog.ACTUATOR_STALL_TORQUE_NM if active else 0.0,
        max_speed_rad_s=catalog.ACTUATOR_MAX_SPEED_RAD_S if active else 0.0,
        module_index=0, active=active,
    )


def _disk(centre: Vec3, crank_mm: float) -> Shape:
    """The actuator's output disk (crank): the crank pin sits ``crank_mm`` off its centre."""
    radius = crank_mm / 1000.0 + catalog.DISK_RIM_M
    mass = catalog.DISK_DENSITY_KG_M3 * math.pi * radius**2 * catalog.DISK_THICKNESS_M
    half = math.sqrt(0.5)
    return Shape(
        kind="cylinder", size_m=(radius, catalog.DISK_THICKNESS_M, 0.0), position_m=centre,
        orientation_xyzw=(-half, 0.0, 0.0, half), mass_kg=mass, module_index=0,
        rgba=(0.3, 0.5, 0.9, 1.0),
    )


def _stick(start: Vec3, end: Vec3) -> Shape:
    """A GFRP stick (cylinder) from ``start`` to ``end`` in the x-z plane."""
    a, b = np.asarray(start), np.asarray(end)
    delta = b - a
    length = float(np.linalg.norm(delta))
    pitch = math.atan2(delta[0], delta[2])  # rotation about y taking +z onto the stick
    return Shape(
        kind="cylinder", size_m=(catalog.STICK_DIAMETER_M / 2.0, length, 0.0),
        position_m=tuple(float(v) for v in (a + b) / 2.0),  # type: ignore[arg-type]
        orientation_xyzw=(0.0, math.sin(pitch / 2.0), 0.0, math.cos(pitch / 2.0)),
        mass_kg=catalog.stick_mass_kg(length), module_index=0, rgba=(0.85, 0.85, 0.6, 1.0),
    )


def _link(index: int, name: str, shapes: list[Shape]) -> Link:
    """A rigid link with mass, centre of mass and principal inertia computed from its shapes.

    The same physics as :func:`bodies.inertia.shapes_inertia` (``tests/bodies`` checks that the
    tensors agree), but the principal axes are always ``eigh``'s, moments sorted ascending, where
    :mod:`bodies.inertia` keeps a diagonal tensor on its axes. The rear coupler's two equal
    moments make its axes sensitive to the last bit, and the LocoKit study's published
    velocities (``docs/locokit.md``) were simulated with exactly these links: moving to the
    shared convention changes them (a two-window diagonal trot: 14.60 -> 14.47 cm/s).
    """
    masses = np.array([s.mass_kg for s in shapes])
    centres = np.array([s.position_m for s in shapes], dtype=float)
    mass = float(masses.sum())
    com = (masses[:, None] * centres).sum(axis=0) / mass
    tensor = np.zeros((3, 3))
    for shape, centre in zip(shapes, centres, strict=True):
        rot = quat_to_matrix(shape.orientation_xyzw)
        local = np.diag(_shape_inertia_diag(shape))
        offset = centre - com
        tensor += rot @ local @ rot.T + shape.mass_kg * (
            float(offset @ offset) * np.eye(3) - np.outer(offset, offset)
        )
    moments, axes = np.linalg.eigh(tensor)
    if np.linalg.det(axes) < 0:
        axes[:, 0] = -axes[:, 0]
    quat = Rotation.from_matrix(axes).as_quat()  # x, y, z, w
    return Link(
        index=index, name=name, shapes=tuple(shapes), mass_kg=mass,
        com_m=tuple(float(v) for v in com),  # type: ignore[arg-type]
        inertia_diag_kg_m2=tuple(float(max(v, 1e-9)) for v in moments),  # type: ignore[arg-type]
        inertia_orientation_xyzw=tuple(float(v) for v in quat),  # type: ignore[arg-type]
    )


def _shape_inertia_diag(shape: Shape) -> tuple[float, float, float]:
    m = shape.mass_kg
    if shape.kind == "box":
        x, y, z = shape.size_m
        return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)
    if shape.kind == "cylinder":
        r, h, _ = shape.size_m
        side = m * (3 * r * r + h * h) / 12
        return (side, side, m * r * r / 2)
    r = shape.size_m[0]
    return (0.4 * m * r * r,) * 3


__all__ = ["CRANK_NAMES", "LEG_NAMES", "QuadrupedDesign", "quadruped_plan"]
