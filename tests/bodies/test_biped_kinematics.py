"""Analytic leg inverse kinematics of the biped against forward kinematics (round trips)."""

from __future__ import annotations

import numpy as np
import pytest

from bodies.biped import DEFAULT_DESIGN, biped_plan
from bodies.biped_kinematics import LegGeometry, leg_fk, leg_ik
from bodies.kinematics import centre_of_mass_in_pose, link_motions
from bodies.rotations import axis_angle_matrix

LEG = LegGeometry.of()
Z = np.array([0.0, 0.0, 1.0])


def _targets(seed: int, n: int) -> list[tuple[np.ndarray, float]]:
    rng = np.random.default_rng(seed)
    return [
        (np.array([rng.uniform(-0.08, 0.08), rng.uniform(-0.05, 0.05), -rng.uniform(0.18, 0.27)]),
         float(rng.uniform(-0.3, 0.3)))
        for _ in range(n)
    ]


@pytest.mark.parametrize(("target", "yaw"), _targets(1, 25))
def test_ik_then_leg_fk_reaches_the_target_with_a_flat_turned_foot(target, yaw) -> None:
    ankle, foot = leg_fk(LEG, leg_ik(LEG, target, yaw))
    np.testing.assert_allclose(ankle, target, atol=1e-12)
    np.testing.assert_allclose(foot, axis_angle_matrix(Z, yaw), atol=1e-12)


@pytest.mark.parametrize("side", [0, 1])
def test_ik_agrees_with_the_plan_pybullet_builds(side: int) -> None:
    plan = biped_plan()
    prefix = "LR"[side]
    ankle_joint = next(j for j in plan.joints if j.name == f"{prefix}.ankle_pitch")
    foot_link = next(j for j in plan.joints if j.name == f"{prefix}.ankle_roll").child_link
    hip = np.array(next(j for j in plan.joints if j.name == f"{prefix}.hip_pitch").position_m)
    for target, yaw in _targets(2 + side, 20):
        angles = np.zeros(13)
        angles[6 * side: 6 * side + 6] = leg_ik(LEG, target, yaw)
        motions = link_motions(plan, angles)
        r, t = motions[ankle_joint.child_link]
        np.testing.assert_allclose(r @ np.array(ankle_joint.position_m) + t - hip, target,
                                   atol=1e-12)
        np.testing.assert_allclose(motions[foot_link][0], axis_angle_matrix(Z, yaw), atol=1e-12)


def test_angles_of_a_flat_foot_pose_survive_fk_then_ik() -> None:
    rng = np.random.default_rng(4)
    for _ in range(30):
        roll, pitch, knee, yaw = rng.uniform(-0.3, 0.3), rng.uniform(-0.8, 0.2), \
            rng.uniform(0.2, 1.8), rng.uniform(-0.3, 0.3)
        angles = np.array([yaw, roll, pitch, knee, -(pitch + knee), -roll])
        ankle, _ = leg_fk(LEG, angles)
        np.testing.assert_allclose(leg_ik(LEG, ankle, yaw), angles, atol=1e-10)


def test_an_unreachable_ankle_is_pulled_back_along_its_direction() -> None:
    target = np.array([0.0, 0.0, -1.0])
    ankle, _ = leg_fk(LEG, leg_ik(LEG, target))
    np.testing.assert_allclose(ankle, [0.0, 0.0, -LEG.reach_m], atol=1e-12)


def test_crouching_lowers_the_centre_of_mass_less_than_the_hips() -> None:
    plan = biped_plan()
    straight = centre_of_mass_in_pose(plan, np.zeros(13))
    leg = leg_ik(LEG, np.array([0.0, 0.0, -0.25]))
    base_fixed = centre_of_mass_in_pose(plan, np.concatenate([leg, leg, [0.0]]))
    hip_drop = DEFAULT_DESIGN.thigh_m + DEFAULT_DESIGN.shank_m - 0.25
    crouched_z = base_fixed[2] - hip_drop  # feet back on the ground
    assert straight[2] - hip_drop < crouched_z < straight[2]
