"""Forward kinematics of a body plan (no physics): where every link is for given joint angles.

A *link motion* is the rigid transform that carries a point ``x`` of the link at the plan's
development pose to ``R @ x + t``. :func:`link_motions` walks the plan's joint tree once per pose
(product of exponentials over the joint axes and anchors at the development pose, base fixed);
:func:`trajectory_link_motions` places those motions on a recorded base trajectory, which is
what a recording made after the fact uses. Passive and fixed joints stay at angle 0.
"""

from __future__ import annotations

import numpy as np

from bodies.plan import BodyPlan
from bodies.rotations import axis_angle_matrix, matrices_to_quats, quat_to_matrix


def link_motions(plan: BodyPlan, angles_rad: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per link the rigid motion ``(R, t)`` from the development pose (base fixed) for the
    joint angles ``angles_rad`` (one per active joint, rad)."""
    by_joint = {j.index: 0.0 for j in plan.joints}
    for joint, angle in zip(plan.active_joints, np.asarray(angles_rad, dtype=float), strict=True):
        by_joint[joint.index] = float(angle)
    motions: list[tuple[np.ndarray, np.ndarray]] = [(np.eye(3), np.zeros(3))]
    for joint in plan.joints:
        parent_r, parent_t = motions[joint.parent_link]
        turn = axis_angle_matrix(np.asarray(joint.axis, dtype=float), by_joint[joint.index])
        anchor = np.asarray(joint.position_m, dtype=float)
        motions.append((parent_r @ turn, parent_r @ (anchor - turn @ anchor) + parent_t))
    return motions


def centre_of_mass_in_pose(plan: BodyPlan, angles_rad: np.ndarray) -> np.ndarray:
    """The whole body's centre of mass (m) for joint angles ``angles_rad``, base fixed."""
    total, weighted = 0.0, np.zeros(3)
    for link, (r, t) in zip(plan.links, link_motions(plan, angles_rad), strict=True):
        weighted += link.mass_kg * (r @ np.asarray(link.com_m, dtype=float) + t)
        total += link.mass_kg
    return weighted / total


def trajectory_link_motions(
    plan: BodyPlan,
    base_positions_m: np.ndarray,
    base_orientations_xyzw: np.ndarray,
    joint_angles_rad: np.ndarray,
) -> np.ndarray:
    """(n, L, 7) link motions (translation m, quaternion xyzw) of n samples of a base
    trajectory: the base link's centre of mass (n, 3; world), its frame's orientation (n, 4)
    and the active joint angles (n, n_active; rad)."""
    positions = np.asarray(base_positions_m, dtype=float).reshape(-1, 3)
    n, n_links = len(positions), len(plan.links)
    angles = np.asarray(joint_angles_rad, dtype=float).reshape(n, -1)
    orientations = np.asarray(base_orientations_xyzw, dtype=float).reshape(n, 4)
    base_com = np.asarray(plan.links[0].com_m, dtype=float)
    rotations = np.empty((n, n_links, 3, 3))
    motions = np.empty((n, n_links, 7))
    for k in range(n):
        chain = link_motions(plan, angles[k])
        base = quat_to_matrix(tuple(orientations[k]))  # type: ignore[arg-type]
        local_r = np.array([r for r, _ in chain])
        local_t = np.array([t for _, t in chain])
        rotations[k] = np.einsum("ij,ljk->lik", base, local_r)
        motions[k, :, :3] = local_t @ base.T + (positions[k] - base @ base_com)
    motions[..., 3:] = matrices_to_quats(rotations.reshape(-1, 3, 3)).reshape(n, n_links, 4)
    return motions


__all__ = ["centre_of_mass_in_pose", "link_motions", "trajectory_link_motions"]
