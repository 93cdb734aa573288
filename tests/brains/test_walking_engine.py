"""The walking engine of paper 003: its factors, its trajectories, and the bodies it takes."""

from __future__ import annotations

import numpy as np
import pytest

from bodies.library import reference_plan
from brains import BrainError, Sensors, make_brain
from brains.walking_engine import FACTORS, HAND_TUNED, WalkingEngineSpec

PLAN = reference_plan("biped")
SENSORS = Sensors(time_s=0.0, joint_angles_rad=np.zeros(13), joint_velocities_rad_s=np.zeros(13))


def engine(**options: float) -> WalkingEngineSpec:
    brain = make_brain("walking-engine", PLAN, **options)
    assert isinstance(brain, WalkingEngineSpec)
    return brain


def test_the_four_factors_with_the_paper_ranges_and_the_hand_tuned_default() -> None:
    brain = engine()
    assert brain.parameter_names() == FACTORS
    low, high = brain.bounds()
    np.testing.assert_allclose(low, [20, 0.27, 0.02, 0.02])
    np.testing.assert_allclose(high, [100, 0.32, 0.06, 0.08])
    np.testing.assert_allclose(brain.initial_parameters(), HAND_TUNED)
    random = brain.initial_parameters(np.random.default_rng(0))
    assert np.all((random >= low) & (random <= high))


def test_only_the_biped_is_driven() -> None:
    with pytest.raises(BrainError, match="biped"):
        make_brain("walking-engine", reference_plan("gecko"))
    with pytest.raises(BrainError, match="step_length_m"):
        make_brain("walking-engine", PLAN, step_length_m=-1.0)


def test_trajectories_follow_the_pattern() -> None:
    pattern = np.array([40.0, 0.30, 0.05, 0.04])
    controller = engine().controller(pattern)
    assert controller.step_s == pytest.approx(40 / 60)
    times = np.arange(0.6, 6.0, 1 / 600)
    plans = [controller.stance(t) for t in times]
    feet = np.array([p.feet_m for p in plans])
    lift = feet[:, :, 2] - feet[:, :, 2].min()
    assert lift.max() == pytest.approx(0.05, abs=1e-4)
    late = np.array([p.step >= 3 for p in plans])
    width = feet[late, 0, 1] - feet[late, 1, 1]
    assert width.min() == pytest.approx(0.04 + 0.06)  # gap + one foot width, centre to centre
    pelvis = np.array([p.pelvis_m for p in plans])
    assert np.all(np.diff(pelvis[:, 0]) >= -1e-12)  # the body only moves forward
    assert np.abs(pelvis[:, 1]).max() < 0.05  # the sway stays between the feet
    support = np.array([p.support for p in plans])
    for side in (0, 1):
        assert np.ptp(lift[support == side, side]) == 0.0  # the support foot stays down


def test_each_sub_action_holds_its_targets() -> None:
    brain = engine(sub_action_s=1 / 30)
    controller = brain.controller(brain.initial_parameters())
    targets = [controller.control(1 / 60, SENSORS) for _ in range(120)]
    for a, b in zip(targets[1::2], targets[2::2], strict=False):
        np.testing.assert_array_equal(a, b)  # two control periods per sub-action


def test_n_step_ph_is_rounded_to_whole_sub_actions() -> None:
    controller = engine().controller(np.array([57.6, 0.285, 0.032, 0.038]))
    assert controller.pattern.n_step_ph == 58
