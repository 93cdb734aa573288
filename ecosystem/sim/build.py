"""Build a :class:`bodies.plan.BodyPlan` as one PyBullet multibody (``createMultiBody``, no files).

Frames. The plan is given in the world frame at the development pose. Every link's PyBullet link
frame is axis-aligned with the world at that pose: the base's frame sits at the base's centre of
mass, every other link's frame at its parent joint's position. So a joint axis in the child link
frame is the plan's world axis, and a shape's frame is its world pose minus the frame origin. The
inertial frame of a link is its centre of mass with its principal axes
(``Link.inertia_orientation_xyzw``) and the plan's principal moments (set with
``changeDynamics(localInertiaDiagonal=...)``, because ``createMultiBody`` would otherwise derive
them from the collision shapes).

Placement. The whole body is lifted so that its lowest point (computed exactly for boxes,
cylinders and spheres) touches the ground plane z = 0 at the development pose.

Joints. ``revolute`` joints get their limits (``changeDynamics(jointLowerLimit, jointUpperLimit)``);
``continuous`` joints are revolute joints without limits; ``fixed`` joints are ``JOINT_FIXED``.
Active joints are position-controlled servos: the motor's force is capped at the joint's
``max_torque_nm`` and its speed at ``max_speed_rad_s`` (the motor's velocity clamp, set once with
``setJointMotorControl2(maxVelocity=...)``; later ``setJointMotorControlArray`` calls keep it).
Passive joints have PyBullet's default velocity motor switched off (``VELOCITY_CONTROL`` with zero
force), so they swing freely. Loop constraints become ``JOINT_POINT2POINT`` constraints.

Contacts. Every link has lateral friction :data:`BODY_FRICTION`, no restitution, and Bullet's
*friction anchor* on: a contact that sticks stays where it is instead of creeping by solver drift
(without it, a resting body pressing on a loaded servo slides a few cm/s).

Self-collision. Links of one body collide with each other (``URDF_USE_SELF_COLLISION``), except a
link with its parent (``URDF_USE_SELF_COLLISION_EXCLUDE_PARENT``) and any pair of links that touch
already at the development pose (closer than :data:`TOUCHING_DISTANCE_M`): those are mounted
together and would otherwise fight from the first step.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from bodies.plan import BodyPlan, Link, Shape
from bodies.rotations import quat_to_matrix
from ecosystem.sim.errors import SimError
from ecosystem.sim.world import BODY_FRICTION, World

TOUCHING_DISTANCE_M = 0.002
"""Links closer than this at the development pose never collide with each other."""

DEFAULT_POSITION_GAIN = 0.1
"""Servo position gain: commanded joint speed = gain * error / timestep (clamped to max speed)."""


@dataclass(frozen=True, kw_only=True, eq=False)
class BuiltBody:
    """A plan standing in a world: PyBullet ids and what the episode loop needs per step.

    ``joint_indices`` are the PyBullet joint indices of the plan's active joints, in
    :attr:`BodyPlan.active_joints` order. ``frame_origins_m`` (L, 3) are the link frame origins at
    the (lifted) development pose; link frames are world-aligned there. The base's link frame sits
    at its centre of mass; ``base_com_orientation_xyzw`` is the orientation of its inertial frame
    in its link frame (PyBullet reports the base pose in the inertial frame).
    """

    body_id: int
    plan: BodyPlan
    joint_indices: tuple[int, ...]
    passive_joint_indices: tuple[int, ...]
    max_torques_nm: tuple[float, ...]
    max_speeds_rad_s: tuple[float, ...]
    frame_origins_m: np.ndarray
    base_com_orientation_xyzw: tuple[float, float, float, float]
    lift_m: float
    constraint_ids: tuple[int, ...]
    non_colliding_pairs: tuple[tuple[int, int], ...]
    """Plan link index pairs whose collision was switched off because they touch at the start."""


def build_body(
    world: World, plan: BodyPlan, *, position_gain: float = DEFAULT_POSITION_GAIN
) -> BuiltBody:
    """Create ``plan`` in ``world`` as one multibody resting on the ground (see module doc).

    The servos start holding angle 0 with ``position_gain`` (the episode's, so that settling
    uses the same servo stiffness as the run).
    """
    check_buildable(plan)
    lift_m = -lowest_point_z(plan)
    dev_origins = _frame_origins(plan)
    body_id = _create_multibody(world, plan, dev_origins, lift_m)
    _set_dynamics(world, body_id, plan)
    pairs = _disable_touching_pairs(world, body_id, plan)
    joint_indices = tuple(j.child_link - 1 for j in plan.active_joints)
    passive = tuple(
        j.child_link - 1 for j in plan.joints if not j.active and j.kind != "fixed"
    )
    _set_up_motors(world, body_id, plan, passive, position_gain)
    constraints = _create_loop_constraints(world, body_id, plan)
    base = plan.links[0]
    return BuiltBody(
        body_id=body_id,
        plan=plan,
        joint_indices=joint_indices,
        passive_joint_indices=passive,
        max_torques_nm=tuple(float(j.max_torque_nm) for j in plan.active_joints),
        max_speeds_rad_s=tuple(float(j.max_speed_rad_s) for j in plan.active_joints),
        frame_origins_m=dev_origins + np.array([0.0, 0.0, lift_m]),
        base_com_orientation_xyzw=tuple(float(v) for v in base.inertia_orientation_xyzw),  # type: ignore[arg-type]
        lift_m=float(lift_m),
        constraint_ids=constraints,
        non_colliding_pairs=pairs,
    )


def check_buildable(plan: BodyPlan) -> None:
    """Raise :class:`SimError` if PyBullet cannot build ``plan`` as a tree of links."""
    for position, joint in enumerate(plan.joints):
        if joint.child_link != position + 1:
            raise SimError(
                f"plan {plan.name!r}: joints[{position}] ({joint.name!r}) must connect link "
                f"{position + 1}, not {joint.child_link}"
            )
        if not 0 <= joint.parent_link < joint.child_link:
            raise SimError(
                f"plan {plan.name!r}: joint {joint.name!r} has parent link {joint.parent_link}; "
                f"a parent must come before its child link {joint.child_link}"
            )
    for link in plan.links:
        if not link.mass_kg > 0.0:
            raise SimError(f"plan {plan.name!r}: link {link.name!r} has mass {link.mass_kg} kg")
        if not link.shapes:
            raise SimError(f"plan {plan.name!r}: link {link.name!r} has no shapes")


def shape_lowest_z(shape: Shape) -> float:
    """The lowest world z of a box, cylinder (axis = local z) or sphere at its plan pose."""
    center_z = float(shape.position_m[2])
    if shape.kind == "sphere":
        return center_z - float(shape.size_m[0])
    rot = quat_to_matrix(shape.orientation_xyzw)
    if shape.kind == "box":
        half = np.asarray(shape.size_m, dtype=float) / 2.0
        return center_z - float(np.abs(rot[2, :]) @ half)
    radius, length = float(shape.size_m[0]), float(shape.size_m[1])
    axis_z = float(np.clip(abs(rot[2, 2]), 0.0, 1.0))
    return center_z - 0.5 * length * axis_z - radius * float(np.sqrt(1.0 - axis_z * axis_z))


def lowest_point_z(plan: BodyPlan) -> float:
    """The lowest world z of any shape of the plan (development pose)."""
    return min(shape_lowest_z(shape) for shape in plan.shapes())


def _frame_origins(plan: BodyPlan) -> np.ndarray:
    origins = [np.asarray(plan.links[0].com_m, dtype=float)]
    origins += [np.asarray(joint.position_m, dtype=float) for joint in plan.joints]
    return np.array(origins).reshape(len(plan.links), 3)


def _shape_arrays(link: Link, origin: np.ndarray, pb: object) -> dict[str, list[object]]:
    kinds = {"box": pb.GEOM_BOX, "cylinder": pb.GEOM_CYLINDER, "sphere": pb.GEOM_SPHERE}  # type: ignore[attr-defined]
    arrays: dict[str, list[object]] = {
        "shapeTypes": [], "radii": [], "halfExtents": [], "lengths": [], "positions": [],
        "orientations": [],
    }
    for shape in link.shapes:
        size = [float(v) for v in shape.size_m]
        arrays["shapeTypes"].append(kinds[shape.kind])
        arrays["radii"].append(size[0] if shape.kind != "box" else 0.0)
        arrays["halfExtents"].append([v / 2.0 for v in size] if shape.kind == "box" else [0.0] * 3)
        arrays["lengths"].append(size[1] if shape.kind == "cylinder" else 0.0)
        arrays["positions"].append((np.asarray(shape.position_m) - origin).tolist())
        arrays["orientations"].append([float(v) for v in shape.orientation_xyzw])
    return arrays


def _link_shapes(world: World, link: Link, origin: np.ndarray) -> tuple[int, int]:
    """(collision shape id, visual shape id) of one link's primitives, in its link frame."""
    arrays = _shape_arrays(link, origin, world.pybullet)
    common = {
        "shapeTypes": arrays["shapeTypes"],
        "radii": arrays["radii"],
        "halfExtents": arrays["halfExtents"],
        "lengths": arrays["lengths"],
    }
    collision = world.call(
        "createCollisionShapeArray",
        collisionFramePositions=arrays["positions"],
        collisionFrameOrientations=arrays["orientations"],
        **common,
    )
    visual = world.call(
        "createVisualShapeArray",
        visualFramePositions=arrays["positions"],
        visualFrameOrientations=arrays["orientations"],
        **common,
    )
    if collision < 0 or visual < 0:
        raise SimError(f"pybullet rejected the shapes of link {link.name!r}")
    return int(collision), int(visual)


def _create_multibody(world: World, plan: BodyPlan, origins: np.ndarray, lift_m: float) -> int:
    """``origins``: link frame origins at the development pose (before lifting by ``lift_m``)."""
    pb = world.pybullet
    shapes = [_link_shapes(world, link, origins[i]) for i, link in enumerate(plan.links)]
    kinds = {
        "revolute": pb.JOINT_REVOLUTE, "continuous": pb.JOINT_REVOLUTE, "fixed": pb.JOINT_FIXED
    }
    base, children, joints = plan.links[0], plan.links[1:], plan.joints
    body_id = world.call(
        "createMultiBody",
        baseMass=float(base.mass_kg),
        baseCollisionShapeIndex=shapes[0][0],
        baseVisualShapeIndex=shapes[0][1],
        basePosition=(origins[0] + [0.0, 0.0, lift_m]).tolist(),
        baseOrientation=[0.0, 0.0, 0.0, 1.0],
        baseInertialFramePosition=[0.0, 0.0, 0.0],
        baseInertialFrameOrientation=[float(v) for v in base.inertia_orientation_xyzw],
        linkMasses=[float(link.mass_kg) for link in children],
        linkCollisionShapeIndices=[s[0] for s in shapes[1:]],
        linkVisualShapeIndices=[s[1] for s in shapes[1:]],
        linkPositions=[
            (origins[i + 1] - origins[j.parent_link]).tolist() for i, j in enumerate(joints)
        ],
        linkOrientations=[[0.0, 0.0, 0.0, 1.0]] * len(children),
        linkInertialFramePositions=[
            (np.asarray(link.com_m) - origins[i + 1]).tolist()
            for i, link in enumerate(children)
        ],
        linkInertialFrameOrientations=[
            [float(v) for v in link.inertia_orientation_xyzw] for link in children
        ],
        linkParentIndices=[j.parent_link for j in joints],
        linkJointTypes=[kinds[j.kind] for j in joints],
        linkJointAxis=[[float(v) for v in j.axis] for j in joints],
        flags=pb.URDF_USE_SELF_COLLISION | pb.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT,
    )
    if body_id < 0:
        raise SimError(f"pybullet could not create the multibody of plan {plan.name!r}")
    return int(body_id)


def _set_dynamics(world: World, body_id: int, plan: BodyPlan) -> None:
    settings = world.settings
    for i, link in enumerate(plan.links):
        world.call(
            "changeDynamics",
            body_id,
            i - 1,
            localInertiaDiagonal=[float(v) for v in link.inertia_diag_kg_m2],
            lateralFriction=BODY_FRICTION,
            restitution=0.0,
            rollingFriction=0.0,
            spinningFriction=0.0,
            linearDamping=settings.linear_damping,
            angularDamping=settings.angular_damping,
            frictionAnchor=1,
        )
    for joint in plan.joints:
        if joint.kind == "revolute":
            world.call(
                "changeDynamics",
                body_id,
                joint.child_link - 1,
                jointLowerLimit=float(joint.lower_rad),
                jointUpperLimit=float(joint.upper_rad),
            )


def _disable_touching_pairs(
    world: World, body_id: int, plan: BodyPlan
) -> tuple[tuple[int, int], ...]:
    """Switch off collisions between non-adjacent links that touch at the development pose."""
    parents = {j.child_link: j.parent_link for j in plan.joints}
    boxes = np.array([world.call("getAABB", body_id, i - 1) for i in range(len(plan.links))])
    pairs = []
    for a, b in combinations(range(len(plan.links)), 2):
        if parents.get(b) == a:
            continue
        apart = np.any(boxes[a, 0] > boxes[b, 1] + TOUCHING_DISTANCE_M) or np.any(
            boxes[b, 0] > boxes[a, 1] + TOUCHING_DISTANCE_M
        )
        if apart:
            continue
        points = world.call(
            "getClosestPoints", body_id, body_id, TOUCHING_DISTANCE_M, a - 1, b - 1
        )
        if points:
            world.call("setCollisionFilterPair", body_id, body_id, a - 1, b - 1, 0)
            pairs.append((a, b))
    return tuple(pairs)


def _set_up_motors(
    world: World, body_id: int, plan: BodyPlan, passive: tuple[int, ...], position_gain: float
) -> None:
    pb = world.pybullet
    for joint in plan.active_joints:
        world.call(
            "setJointMotorControl2",
            body_id,
            joint.child_link - 1,
            pb.POSITION_CONTROL,
            targetPosition=0.0,
            force=float(joint.max_torque_nm),
            maxVelocity=float(joint.max_speed_rad_s),
            positionGain=position_gain,
            velocityGain=1.0,
        )
    for index in passive:
        world.call(
            "setJointMotorControl2", body_id, index, pb.VELOCITY_CONTROL,
            targetVelocity=0.0, force=0.0,
        )


def _com_frame_point(link: Link, point_m: np.ndarray) -> list[float]:
    """``point_m`` (world, development pose) in the link's centre-of-mass frame."""
    rot = quat_to_matrix(link.inertia_orientation_xyzw)
    return (rot.T @ (point_m - np.asarray(link.com_m, dtype=float))).tolist()


def _create_loop_constraints(world: World, body_id: int, plan: BodyPlan) -> tuple[int, ...]:
    pb = world.pybullet
    ids = []
    for constraint in plan.constraints:
        point = np.asarray(constraint.point_m, dtype=float)
        link_a, link_b = plan.links[constraint.link_a], plan.links[constraint.link_b]
        cid = world.call(
            "createConstraint",
            parentBodyUniqueId=body_id,
            parentLinkIndex=constraint.link_a - 1,
            childBodyUniqueId=body_id,
            childLinkIndex=constraint.link_b - 1,
            jointType=pb.JOINT_POINT2POINT,
            jointAxis=[0.0, 0.0, 0.0],
            parentFramePosition=_com_frame_point(link_a, point),
            childFramePosition=_com_frame_point(link_b, point),
        )
        world.call("changeConstraint", cid, maxForce=float(constraint.max_force_n))
        ids.append(int(cid))
    return tuple(ids)


__all__ = [
    "DEFAULT_POSITION_GAIN",
    "TOUCHING_DISTANCE_M",
    "BuiltBody",
    "build_body",
    "check_buildable",
    "lowest_point_z",
    "shape_lowest_z",
]
