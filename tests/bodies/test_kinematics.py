"""Forward kinematics: the trajectory motions are the per-pose motions placed on the base."""

from __future__ import annotations

import numpy as np

from bodies.kinematics import link_motions, trajectory_link_motions
from bodies.library import reference_plan
from bodies.rotations import quat_rotate, quat_to_matrix, yaw_quat


def test_trajectory_motions_place_the_pose_motions_on_the_base() -> None:
    plan = reference_plan("gecko")
    angles = np.random.default_rng(0).uniform(-0.8, 0.8, size=len(plan.active_joints))
    chain = link_motions(plan, angles)
    base_com = np.asarray(plan.links[0].com_m)
    turn = np.array(yaw_quat(0.7))
    yawed = quat_to_matrix(yaw_quat(0.7))
    position = np.array([1.0, -2.0, 0.3])
    motions = trajectory_link_motions(plan, position[None], turn[None], angles[None])[0]
    for (r, t), motion in zip(chain, motions, strict=True):
        expected_t = quat_rotate(turn, t - base_com) + position
        np.testing.assert_allclose(motion[:3], expected_t, atol=1e-12)
        np.testing.assert_allclose(quat_to_matrix(tuple(motion[3:])), yawed @ r, atol=1e-11)
    base_at_rest = trajectory_link_motions(plan, base_com[None], np.array([[0, 0, 0, 1.0]]),
                                           np.zeros((1, len(plan.active_joints))))[0]
    np.testing.assert_allclose(base_at_rest[:, :3], 0.0, atol=1e-12)
    np.testing.assert_allclose(base_at_rest[:, 3:], [[0, 0, 0, 1.0]] * len(plan.links), atol=1e-12)
