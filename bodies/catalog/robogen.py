"""RoboGen-like parts: core, brick and active hinge, sized and weighed like RoboGen's printed parts.

Figures are RoboGen's simulation constants for its 3D-printed parts (RoboGen framework,
``CoreComponentModel`` / ``ActiveHingeModel`` / ``ServoMotor``), lengths in metres and masses in
kilograms:

* **Core**: a 41 x 41 x 35.5 mm box of 44.5 g (the 10.2 g brick shell plus 34.3 g of electronics
  and battery). Slots in the middle of its four side faces: 0 front (+x), 1 left (+y),
  2 back (-x), 3 right (-y).
* **Brick** (fixed brick): the same 41 x 41 x 35.5 mm shell, 10.2 g, attached by its back face;
  slots 0 front, 1 left, 2 right.
* **Active hinge**: a 1-DOF servo hinge, 18 g in all, 38.5 mm long:
  the proximal slot plate (1.5 x 34 x 34 mm, 2 g) and frame (14 x 36 x 13 mm, 1 g) on the
  parent's side; the servo (21.5 x 36.5 x 16.25 mm, 13 g) and the distal slot plate (1.5 x 34 x
  34 mm, 2 g, slot 0) on the moving side. The axis is the hinge's local y (horizontal at
  rotation 0, so the hinge bends up and down), 15.5 mm from the attachment face (slot thickness
  plus RoboGen's 14 mm frame rotation offset). Range +-90 degrees (this catalog's range; RoboGen's
  own servos stop at +-60). Servo limits of RoboGen's hobby servo: 4 kgf cm = 0.392 N m stall
  torque, 100 rpm = 10.47 rad/s no-load speed.

Simplification: the servo body is modelled from the axis forward (in the part it hangs out
behind the axis inside the frame's fork), so the two halves do not overlap at the development
pose.
"""

from __future__ import annotations

import math

from bodies.catalog.base import (
    Catalog,
    JointGeometry,
    ModuleGeometry,
    PartShape,
    SlotFrame,
    constant,
    grams,
    kgf_cm_to_nm,
    mm,
    rpm_to_rad_s,
)

BRICK_WIDTH_M = mm(41.0)
BRICK_HEIGHT_M = mm(35.5)
BRICK_MASS_KG = grams(10.2)
CORE_MASS_KG = grams(10.2 + 34.3)

SLOT_THICKNESS_M = mm(1.5)
SLOT_WIDTH_M = mm(34.0)
SLOT_MASS_KG = grams(2.0)
FRAME_LENGTH_M = mm(14.0)
FRAME_WIDTH_M = mm(36.0)
FRAME_HEIGHT_M = mm(13.0)
FRAME_MASS_KG = grams(1.0)
SERVO_LENGTH_M = mm(21.5)
SERVO_WIDTH_M = mm(36.5)
SERVO_HEIGHT_M = mm(16.25)
SERVO_MASS_KG = grams(13.0)

HINGE_AXIS_OFFSET_M = SLOT_THICKNESS_M + FRAME_LENGTH_M
"""Distance from the attachment face to the hinge axis (15.5 mm)."""
HINGE_LENGTH_M = HINGE_AXIS_OFFSET_M + SERVO_LENGTH_M + SLOT_THICKNESS_M
"""Attachment face to distal slot face (38.5 mm)."""
HINGE_RANGE_RAD = math.pi / 2
SERVO_TORQUE_NM = kgf_cm_to_nm(4.0)
SERVO_SPEED_RAD_S = rpm_to_rad_s(100.0)

CORE_RGBA = (1.0, 0.85, 0.1, 1.0)
BRICK_RGBA = (0.2, 0.4, 0.9, 1.0)
HINGE_RGBA = (0.9, 0.25, 0.2, 1.0)
UP = (0.0, 0.0, 1.0)


def _core() -> ModuleGeometry:
    half = BRICK_WIDTH_M / 2
    return ModuleGeometry(
        module_type="core",
        shapes=(
            PartShape(kind="box", size_m=(BRICK_WIDTH_M, BRICK_WIDTH_M, BRICK_HEIGHT_M),
                      center_m=(0.0, 0.0, 0.0), mass_kg=CORE_MASS_KG, rgba=CORE_RGBA),
        ),
        slots={
            0: SlotFrame(position_m=(half, 0.0, 0.0), normal=(1.0, 0.0, 0.0), tangent=UP),
            1: SlotFrame(position_m=(0.0, half, 0.0), normal=(0.0, 1.0, 0.0), tangent=UP),
            2: SlotFrame(position_m=(-half, 0.0, 0.0), normal=(-1.0, 0.0, 0.0), tangent=UP),
            3: SlotFrame(position_m=(0.0, -half, 0.0), normal=(0.0, -1.0, 0.0), tangent=UP),
        },
    )


def _brick() -> ModuleGeometry:
    half = BRICK_WIDTH_M / 2
    return ModuleGeometry(
        module_type="brick",
        shapes=(
            PartShape(kind="box", size_m=(BRICK_WIDTH_M, BRICK_WIDTH_M, BRICK_HEIGHT_M),
                      center_m=(half, 0.0, 0.0), mass_kg=BRICK_MASS_KG, rgba=BRICK_RGBA),
        ),
        slots={
            0: SlotFrame(position_m=(BRICK_WIDTH_M, 0.0, 0.0), normal=(1.0, 0.0, 0.0), tangent=UP),
            1: SlotFrame(position_m=(half, half, 0.0), normal=(0.0, 1.0, 0.0), tangent=UP),
            2: SlotFrame(position_m=(half, -half, 0.0), normal=(0.0, -1.0, 0.0), tangent=UP),
        },
    )


def _box_along_x(
    start_m: float, length_m: float, width_m: float, height_m: float, mass_kg: float, part: int
) -> PartShape:
    return PartShape(
        kind="box",
        size_m=(length_m, width_m, height_m),
        center_m=(start_m + length_m / 2, 0.0, 0.0),
        mass_kg=mass_kg,
        part=part,
        rgba=HINGE_RGBA,
    )


def _active_hinge() -> ModuleGeometry:
    servo_start = HINGE_AXIS_OFFSET_M
    distal_plate_start = servo_start + SERVO_LENGTH_M
    return ModuleGeometry(
        module_type="active_hinge",
        shapes=(
            _box_along_x(0.0, SLOT_THICKNESS_M, SLOT_WIDTH_M, SLOT_WIDTH_M, SLOT_MASS_KG, 0),
            _box_along_x(SLOT_THICKNESS_M, FRAME_LENGTH_M, FRAME_WIDTH_M, FRAME_HEIGHT_M,
                         FRAME_MASS_KG, 0),
            _box_along_x(servo_start, SERVO_LENGTH_M, SERVO_WIDTH_M, SERVO_HEIGHT_M,
                         SERVO_MASS_KG, 1),
            _box_along_x(distal_plate_start, SLOT_THICKNESS_M, SLOT_WIDTH_M, SLOT_WIDTH_M,
                         SLOT_MASS_KG, 1),
        ),
        slots={
            0: SlotFrame(position_m=(HINGE_LENGTH_M, 0.0, 0.0), normal=(1.0, 0.0, 0.0),
                         tangent=UP, part=1),
        },
        joint=JointGeometry(
            position_m=(HINGE_AXIS_OFFSET_M, 0.0, 0.0),
            axis=(0.0, 1.0, 0.0),
            lower_rad=-HINGE_RANGE_RAD,
            upper_rad=HINGE_RANGE_RAD,
            max_torque_nm=SERVO_TORQUE_NM,
            max_speed_rad_s=SERVO_SPEED_RAD_S,
        ),
    )


CATALOG = Catalog(
    family="robogen",
    description="RoboGen-like printed parts: core, brick, active hinge (hobby servo)",
    modules={
        "core": constant(_core()),
        "brick": constant(_brick()),
        "active_hinge": constant(_active_hinge()),
    },
)

__all__ = ["CATALOG", "HINGE_LENGTH_M", "SERVO_SPEED_RAD_S", "SERVO_TORQUE_NM"]
