"""Reading and writing a built robot's physical state in its world.

* :class:`RobotState`, :func:`read_robot_state`, :func:`write_robot_state`: the whole physical
  state of one robot (base pose and velocity, every joint's angle and velocity) as plain
  picklable values, read from and written back into a world (snapshots and restores).
* :func:`link_frames`: the world pose of every link now, base (its inertial frame, as PyBullet
  reports it) first, for recordings.

The per-control-step reads (joints, base pose) are :class:`~ecosystem.sim.drive.RobotDrive`'s.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ecosystem.sim.build import BuiltBody
from ecosystem.sim.world import World


@dataclass(frozen=True, kw_only=True)
class RobotState:
    """Physical state of one robot: base (inertial frame) pose and velocity, every joint's angle
    and velocity in PyBullet joint order (fixed joints included, as zeros)."""

    base_position_m: tuple[float, float, float]
    base_orientation_xyzw: tuple[float, float, float, float]
    base_linear_velocity_m_s: tuple[float, float, float]
    base_angular_velocity_rad_s: tuple[float, float, float]
    joint_angles_rad: tuple[float, ...]
    joint_velocities_rad_s: tuple[float, ...]


def read_robot_state(world: World, body: BuiltBody) -> RobotState:
    """The physical state of ``body`` now."""
    position, orientation = world.call("getBasePositionAndOrientation", body.body_id)
    linear, angular = world.call("getBaseVelocity", body.body_id)
    n = world.call("getNumJoints", body.body_id)
    states = world.call("getJointStates", body.body_id, list(range(n))) if n else []
    return RobotState(
        base_position_m=tuple(position),
        base_orientation_xyzw=tuple(orientation),
        base_linear_velocity_m_s=tuple(linear),
        base_angular_velocity_rad_s=tuple(angular),
        joint_angles_rad=tuple(float(st[0]) for st in states),
        joint_velocities_rad_s=tuple(float(st[1]) for st in states),
    )


def write_robot_state(world: World, body: BuiltBody, state: RobotState) -> None:
    """Put ``body`` into ``state`` (base pose and velocity, every joint)."""
    world.call("resetBasePositionAndOrientation", body.body_id, list(state.base_position_m),
               list(state.base_orientation_xyzw))
    world.call("resetBaseVelocity", body.body_id, list(state.base_linear_velocity_m_s),
               list(state.base_angular_velocity_rad_s))
    for index, (angle, velocity) in enumerate(
        zip(state.joint_angles_rad, state.joint_velocities_rad_s, strict=True)
    ):
        world.call("resetJointState", body.body_id, index, angle, velocity)


def link_frames(
    world: World, body: BuiltBody, base_pose: tuple[Any, Any] | None = None
) -> np.ndarray:
    """(L, 7) world pose (position m, quaternion xyzw) of every link of ``body``'s plan now:
    the base's centre of mass and inertial frame first (``base_pose`` when the caller has just
    read it), then every other link's frame."""
    n_links = len(body.plan.links)
    frames = np.empty((n_links, 7))
    if base_pose is None:
        base_pose = world.call("getBasePositionAndOrientation", body.body_id)
    position, orientation = base_pose
    frames[0, :3] = position
    frames[0, 3:] = orientation
    if n_links > 1:
        states = world.call(
            "getLinkStates", body.body_id, list(range(n_links - 1)), computeForwardKinematics=True
        )
        frames[1:] = [(*st[4], *st[5]) for st in states]
    return frames


__all__ = ["RobotState", "link_frames", "read_robot_state", "write_robot_state"]
