"""Small hand-made body plans for the simulator's tests and benchmarks.

They are written directly as :class:`bodies.plan.BodyPlan` values (no genome, no development), so
the simulator can be checked independently of ``bodies.develop``: a single brick, a hinged chain
(snake-like), a six-hinge quadruped with a tail, and a four-bar loop. Dimensions are RoboGen-like
(core 9 cm cube 0.25 kg, segments 6 cm, servo 1 Nm / 6 rad/s).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from bodies.inertia import shapes_inertia
from bodies.plan import BodyPlan, Joint, JointKind, Link, LoopConstraint, PlacedModule, Shape, Vec3

SERVO_TORQUE_NM = 1.0
SERVO_SPEED_RAD_S = 6.0
CORE_SIZE_M = 0.09
CORE_MASS_KG = 0.25
SEGMENT_SIZE_M = (0.06, 0.05, 0.05)
SEGMENT_MASS_KG = 0.05


def make_link(index: int, name: str, shapes: tuple[Shape, ...]) -> Link:
    """A link with the exact mass properties of its solid boxes (:mod:`bodies.inertia`)."""
    inertia = shapes_inertia(shapes)
    return Link(
        index=index,
        name=name,
        shapes=shapes,
        mass_kg=inertia.mass_kg,
        com_m=inertia.com_m,
        inertia_diag_kg_m2=inertia.moments_kg_m2,
        inertia_orientation_xyzw=inertia.axes_xyzw,
    )


def box_shape(center: Vec3, size: Vec3, mass: float, module: int) -> Shape:
    return Shape(kind="box", size_m=size, position_m=center, mass_kg=mass, module_index=module)


def _module(index: int, parent: int | None, position: Vec3) -> PlacedModule:
    return PlacedModule(
        index=index,
        family="toy",
        module_type="core" if parent is None else "segment",
        parent=parent,
        parent_slot=None if parent is None else 0,
        rotation=0,
        position_m=position,
        orientation_xyzw=(0.0, 0.0, 0.0, 1.0),
        mass_kg=CORE_MASS_KG if parent is None else SEGMENT_MASS_KG,
        gene_id=index,
    )


def _joint(
    index: int, parent: int, position: Vec3, axis: Vec3, kind: JointKind = "revolute"
) -> Joint:
    return Joint(
        index=index,
        name=f"{index}",
        kind=kind,
        parent_link=parent,
        child_link=index + 1,
        position_m=position,
        axis=axis,
        lower_rad=-np.pi / 2,
        upper_rad=np.pi / 2,
        max_torque_nm=SERVO_TORQUE_NM,
        max_speed_rad_s=SERVO_SPEED_RAD_S,
        module_index=index + 1,
    )


def _core_link() -> Link:
    core = box_shape((0.0, 0.0, 0.0), (CORE_SIZE_M,) * 3, CORE_MASS_KG, 0)  # type: ignore[arg-type]
    return make_link(0, "core", (core,))


def brick_plan() -> BodyPlan:
    """One core brick, no joints."""
    return BodyPlan(
        family="toy", modules=(_module(0, None, (0.0, 0.0, 0.0)),), links=(_core_link(),),
        joints=(), name="toy-brick",
    )


def chain_plan(n_hinges: int = 4, *, axes: tuple[Vec3, ...] = ((0.0, 1.0, 0.0),)) -> BodyPlan:
    """A core followed along +x by ``n_hinges`` hinged segments (axes cycle through ``axes``)."""
    links = [_core_link()]
    modules = [_module(0, None, (0.0, 0.0, 0.0))]
    joints = []
    x = CORE_SIZE_M / 2.0
    length = SEGMENT_SIZE_M[0]
    for i in range(n_hinges):
        center = (x + length / 2.0, 0.0, 0.0)
        shape = box_shape(center, SEGMENT_SIZE_M, SEGMENT_MASS_KG, i + 1)
        links.append(make_link(i + 1, f"segment{i}", (shape,)))
        modules.append(_module(i + 1, i, center))
        joints.append(_joint(i, i, (x, 0.0, 0.0), axes[i % len(axes)]))
        x += length
    return BodyPlan(
        family="toy", modules=tuple(modules), links=tuple(links), joints=tuple(joints),
        name=f"toy-chain{n_hinges}",
    )


def _segment(index: int, name: str, center: Vec3, size: Vec3, mass: float) -> Link:
    return make_link(index, name, (box_shape(center, size, mass, index),))


def quadruped_plan() -> BodyPlan:
    """A core with four one-hinge legs (hinge axis x) and a two-hinge tail (yaw, then pitch)."""
    half, length = CORE_SIZE_M / 2.0, SEGMENT_SIZE_M[0]
    links: list[Link] = [_core_link()]
    joints: list[Joint] = []
    modules = [_module(0, None, (0.0, 0.0, 0.0))]
    for side_x, side_y in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        i = len(joints)
        anchor = (side_x * half * 0.6, side_y * half, 0.0)
        center = (anchor[0], side_y * (half + length / 2.0), 0.0)
        links.append(_segment(i + 1, f"leg{i}", center, (0.04, length, 0.04), SEGMENT_MASS_KG))
        modules.append(_module(i + 1, 0, center))
        joints.append(_joint(i, 0, anchor, (1.0, 0.0, 0.0)))
    x = -half
    for k, axis in enumerate(((0.0, 0.0, 1.0), (0.0, 1.0, 0.0))):
        i, parent = len(joints), 0 if k == 0 else len(joints)
        center = (x - length / 2.0, 0.0, 0.0)
        links.append(_segment(i + 1, f"tail{k}", center, SEGMENT_SIZE_M, SEGMENT_MASS_KG))
        modules.append(_module(i + 1, parent, center))
        joints.append(_joint(i, parent, (x, 0.0, 0.0), axis))
        x -= length
    return BodyPlan(
        family="toy", modules=tuple(modules), links=tuple(links), joints=tuple(joints),
        name="toy-quadruped",
    )


def four_bar_plan() -> BodyPlan:
    """A core with a two-link arm (active shoulder, passive elbow) whose tip is pinned back to
    the core by a loop constraint."""
    half = CORE_SIZE_M / 2.0
    upper_center, lower_center = (half + 0.03, 0.0, 0.0), (half + 0.06, 0.0, -0.03)
    links = (
        _core_link(),
        _segment(1, "upper", upper_center, (0.06, 0.02, 0.02), 0.02),
        _segment(2, "lower", lower_center, (0.02, 0.02, 0.06), 0.02),
    )
    elbow = replace(_joint(1, 1, (half + 0.06, 0.0, 0.0), (0.0, 1.0, 0.0)), active=False)
    joints = (_joint(0, 0, (half, 0.0, 0.0), (0.0, 1.0, 0.0)), elbow)
    pin = LoopConstraint(name="pin", link_a=0, link_b=2, point_m=(half + 0.06, 0.0, -0.06))
    modules = (
        _module(0, None, (0.0, 0.0, 0.0)), _module(1, 0, upper_center), _module(2, 1, lower_center)
    )
    return BodyPlan(
        family="toy", modules=modules, links=links, joints=joints, constraints=(pin,),
        name="toy-four-bar",
    )


__all__ = [
    "brick_plan",
    "chain_plan",
    "four_bar_plan",
    "make_link",
    "quadruped_plan",
]
