"""The hexapod of paper 002 (Barfoot, Earon, D'Eleuterio 2006; its robot Kafka) as a fixed
:class:`~bodies.plan.BodyPlan`: a core with six legs of two active joints each.

Layout (metres, x forward, y left, z up; the core's centre at the origin):

* core: a box 0.40 x 0.15 x 0.12, 1.0 kg (tall, so that a raised foot clears the ground
  even when the core lies on it);
* legs ``FL, FR, CL, CR, RL, RR`` (forward, centre, rear; left, right) at x = +0.15, 0, -0.15
  on both sides. Each leg: a **swing** joint (vertical axis at y = +-0.085, the core's side)
  turns a hip servo box (0.03 cube, 0.06 kg); a **lift** joint (axis along x at y = +-0.10)
  turns the leg: a femur bar 0.08 long outwards (0.02 x 0.02 section, 0.03 kg), a tibia bar
  0.10 down (0.04 kg) and a spherical foot (radius 0.015, 0.02 kg) at y = +-0.18,
  z = -0.10. A leg weighs 0.15 kg, the robot 1.9 kg; the feet stand 0.115 below the core's
  centre, the core's underside 0.055 above the ground.
* Joint signs: swing > 0 moves the foot forward (+x), lift > 0 raises it, on both sides.
  Servos: 1.5 N m, 6 rad/s (hobby servos like Kafka's); swing within +-0.6 rad, lift within
  [-0.3, 0.9] rad. At swing 0.35 rad the foot is 3.3 cm ahead of the hip, at lift 0.6 rad
  7.7 cm up.

Active joints, in order: ``FL.swing, FL.lift, FR.swing, FR.lift, ..., RR.lift`` (the leg
order of :mod:`brains.automaton`).
"""

from __future__ import annotations

from dataclasses import dataclass

from bodies.inertia import link_of_shapes
from bodies.plan import IDENTITY_QUAT, BodyPlan, Joint, PlacedModule, Shape, Vec3

HEXAPOD_LEGS: tuple[str, ...] = ("FL", "FR", "CL", "CR", "RL", "RR")
"""Legs in active-joint order (two joints each: swing, then lift)."""


@dataclass(frozen=True, kw_only=True)
class HexapodDesign:
    """Dimensions (m), masses (kg) and servo limits of the hexapod (see the module doc)."""

    core_size_m: tuple[float, float, float] = (0.40, 0.15, 0.12)
    core_mass_kg: float = 1.0
    leg_x_m: tuple[float, float, float] = (0.15, 0.0, -0.15)
    hip_y_m: float = 0.085
    lift_y_m: float = 0.10
    femur_m: float = 0.08
    tibia_m: float = 0.10
    bar_m: float = 0.02
    hip_mass_kg: float = 0.06
    femur_mass_kg: float = 0.03
    tibia_mass_kg: float = 0.04
    foot_radius_m: float = 0.015
    foot_mass_kg: float = 0.02
    servo_torque_nm: float = 1.5
    servo_speed_rad_s: float = 6.0
    swing_limit_rad: float = 0.6
    lift_limits_rad: tuple[float, float] = (-0.3, 0.9)


def hexapod_plan(design: HexapodDesign = HexapodDesign()) -> BodyPlan:
    """The hexapod of the module doc: link 0 the core, then per leg its hip and its leg."""
    core = Shape(kind="box", size_m=design.core_size_m, position_m=(0.0, 0.0, 0.0),
                 mass_kg=design.core_mass_kg, module_index=0, rgba=(0.25, 0.3, 0.35, 1.0))
    links = [link_of_shapes(0, "core", [core])]
    joints: list[Joint] = []
    modules = [_module(0, "core", None, (0.0, 0.0, 0.0), design.core_mass_kg)]
    for leg in HEXAPOD_LEGS:
        x = design.leg_x_m["FCR".index(leg[0])]
        side = 1.0 if leg[1] == "L" else -1.0
        hip_link, leg_link = len(links), len(links) + 1
        hip_at: Vec3 = (x, side * design.hip_y_m, 0.0)
        lift_at: Vec3 = (x, side * design.lift_y_m, 0.0)
        for name, at, mass in ((f"{leg}.hip", hip_at, design.hip_mass_kg),
                               (f"{leg}.leg", lift_at, design.femur_mass_kg
                                + design.tibia_mass_kg + design.foot_mass_kg)):
            modules.append(_module(len(modules), name, 0, at, mass))
        hip_shapes = [_hip_shape(design, x, side, hip_link)]
        links.append(link_of_shapes(hip_link, f"{leg}.hip", hip_shapes))
        links.append(link_of_shapes(leg_link, f"{leg}.leg", _leg_shapes(design, x, side, leg_link)))
        joints.append(_joint(design, len(joints), f"{leg}.swing", 0, hip_link, hip_at,
                             (0.0, 0.0, -side), (-design.swing_limit_rad, design.swing_limit_rad)))
        joints.append(_joint(design, len(joints), f"{leg}.lift", hip_link, leg_link, lift_at,
                             (side, 0.0, 0.0), design.lift_limits_rad))
    return BodyPlan(family="hexapod", modules=tuple(modules), links=tuple(links),
                    joints=tuple(joints), name="hexapod")


def _hip_shape(design: HexapodDesign, x: float, side: float, module: int) -> Shape:
    y = side * (design.hip_y_m + design.lift_y_m) / 2.0
    edge = design.lift_y_m - design.hip_y_m + design.bar_m
    return Shape(kind="box", size_m=(0.03, edge, 0.03), position_m=(x, y, 0.0),
                 mass_kg=design.hip_mass_kg, module_index=module, rgba=(0.1, 0.1, 0.1, 1.0))


def _leg_shapes(design: HexapodDesign, x: float, side: float, module: int) -> list[Shape]:
    foot_y = side * (design.lift_y_m + design.femur_m)
    bar = design.bar_m
    femur = Shape(kind="box", size_m=(bar, design.femur_m, bar),
                  position_m=(x, side * (design.lift_y_m + design.femur_m / 2.0), 0.0),
                  mass_kg=design.femur_mass_kg, module_index=module, rgba=(0.8, 0.8, 0.8, 1.0))
    tibia = Shape(kind="box", size_m=(bar, bar, design.tibia_m),
                  position_m=(x, foot_y, -design.tibia_m / 2.0),
                  mass_kg=design.tibia_mass_kg, module_index=module, rgba=(0.8, 0.8, 0.8, 1.0))
    foot = Shape(kind="sphere", size_m=(design.foot_radius_m, 0.0, 0.0),
                 position_m=(x, foot_y, -design.tibia_m), mass_kg=design.foot_mass_kg,
                 module_index=module, rgba=(0.9, 0.5, 0.1, 1.0))
    return [femur, tibia, foot]


def _joint(design: HexapodDesign, index: int, name: str, parent: int, child: int,
           at: Vec3, axis: Vec3, limits: tuple[float, float]) -> Joint:
    return Joint(index=index, name=name, kind="revolute", parent_link=parent, child_link=child,
                 position_m=at, axis=axis, lower_rad=limits[0], upper_rad=limits[1],
                 max_torque_nm=design.servo_torque_nm, max_speed_rad_s=design.servo_speed_rad_s,
                 module_index=child)


def _module(index: int, module_type: str, parent: int | None, at: Vec3, mass: float
            ) -> PlacedModule:
    return PlacedModule(index=index, family="hexapod", module_type=module_type, parent=parent,
                        parent_slot=None if parent is None else 0, rotation=0, position_m=at,
                        orientation_xyzw=IDENTITY_QUAT, mass_kg=mass, gene_id=index)


__all__ = ["HEXAPOD_LEGS", "HexapodDesign", "hexapod_plan"]
