"""Forward kinematics of a body plan (no physics): where every link is for given joint angles.

A *link motion* is the rigid transform that carries a point ``x`` of the link at the plan's
development pose to ``R @ x + t``. :func:`link_motions` walks the plan's joint tree once per pose
(product of exponentials over the joint axes and anchors at the development pose, base fixed);
:func:`trajectory_link_motions` gives them for a recorded base trajectory, vectorized over its
samples with scipy's rotations, which is what a recording made after the fact uses. Passive and
fixed joints stay at angle 0.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from bodies.plan import BodyPlan
from bodies.rotations import axis_angle_matrix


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
    and the active joint angles (n, n_active; rad). Vectorized over the samples."""
    positions = np.asarray(base_positions_m, dtype=float).reshape(-1, 3)
    n = len(positions)
    angles = np.asarray(joint_angles_rad, dtype=float).reshape(n, -1)
    motions = np.empty((n, len(plan.links), 7))
    if n == 0:
        return motions
    active_column = {j.child_link: k for k, j in enumerate(plan.active_joints)}
    base_rotation = Rotation.from_quat(np.asarray(base_orientations_xyzw).reshape(n, 4))
    rotations: list[Rotation] = [base_rotation]
    translations = [positions - rotations[0].apply(np.asarray(plan.links[0].com_m, dtype=float))]
    for joint in plan.joints:
        column = active_column.get(joint.child_link)
        theta = angles[:, column] if column is not None and joint.kind != "fixed" else np.zeros(n)
        axis = np.asarray(joint.axis, dtype=float)
        local = Rotation.from_rotvec(theta[:, None] * axis[None, :])
        center = np.asarray(joint.position_m, dtype=float)
        parent_rotation = rotations[joint.parent_link]
        parent_translation = translations[joint.parent_link]
        rotations.append(parent_rotation * local)
        offset = parent_rotation.apply(center - local.apply(center))
        translations.append(offset + parent_translation)
    for index, (rotation, translation) in enumerate(zip(rotations, translations, strict=True)):
        motions[:, index, :3] = translation
        motions[:, index, 3:] = rotation.as_quat()
    return motions


__all__ = ["centre_of_mass_in_pose", "link_motions", "trajectory_link_motions"]
