"""The hexapod in PyBullet: it stands, the hand tripod walks forward, trials repeat, and the
online loop runs cooperative Q-learning and window learning alike."""

from __future__ import annotations

import numpy as np
import pytest

from bodies.library import reference_plan
from brains.ca_tables import always_advance_table
from ecosystem.life.persistent_life import live_windows
from ecosystem.life.windows import WindowLearning
from ecosystem.sim.episode import EpisodeSettings, Simulation, run_episode
from ecosystem.studies.hexapod.walking import (
    HexapodTrialSettings,
    hexapod_coop_q_problem,
    is_tripod_table,
    learn_coop_q,
    trial_distance,
)
from learners import make_learner
from learners.online import OnlineLearner


@pytest.fixture(scope="module")
def plan():
    return reference_plan("hexapod")


def test_the_hexapod_stands_still_when_its_brain_holds_the_stance(plan):
    settings = HexapodTrialSettings()
    brain = settings.brain()
    hold = brain.move_controller(brain.initial, brain.initial)
    outcome = run_episode(plan, hold, EpisodeSettings(seconds=3.0, settle_s=0.5))
    assert outcome.reason == "ok"
    assert abs(outcome.terms["displacement_m"]) < 0.01
    assert np.min(outcome.base_positions_m[:, 2]) > 0.1  # standing on its feet


def test_the_hand_tripod_walks_forward_and_repeats(plan):
    settings = HexapodTrialSettings(steps=12)
    table = always_advance_table()
    first = trial_distance(plan, table, settings)
    assert first > 0.3  # about 4 cm per automaton step
    assert trial_distance(plan, table, settings) == first
    assert is_tripod_table(table, settings)
    assert trial_distance(plan, np.zeros(135, dtype=int), settings) == pytest.approx(0, abs=0.02)


def test_coop_q_runs_online_and_repeats_from_its_seed(plan):
    settings = HexapodTrialSettings()
    runs = [learn_coop_q(plan, settings, 3, episodes=2, episode_steps=4) for _ in range(2)]
    assert runs[0].rewards_m == runs[1].rewards_m
    assert len(runs[0].rewards_m) == 8 and runs[0].windows == 10  # 2 reset windows
    assert runs[0].simulated_s == pytest.approx(settings.settle_s + 10 * 0.5)
    problem = hexapod_coop_q_problem()
    assert problem.n_states == (27, 81, 27)


def test_window_learning_is_an_online_learner_of_the_same_loop(plan):
    brain = HexapodTrialSettings().brain()
    size = brain.n_parameters
    ga = make_learner("ga", x0=np.zeros(size), bounds=brain.bounds(),
                      rng=np.random.default_rng(0), population=3, keep=2)
    learning = WindowLearning(learner=ga, budget=4)
    assert isinstance(learning, OnlineLearner)
    with Simulation(plan, EpisodeSettings(settle_s=0.2)) as simulation:
        windows = live_windows(simulation, learning, window_s=1.0,
                               controller_for=brain.controller_for)
    assert windows == 4 and len(learning.curve) == 4
    assert ga.generation == 2  # 3 random tables, then 1 child (2 kept)


def test_progress_is_measured_along_the_robots_heading():
    from scipy.spatial.transform import Rotation

    from ecosystem.life.persistent_life import forward_progress_m
    from ecosystem.sim.outcome import Outcome

    turned = Rotation.from_euler("z", np.pi / 2).as_quat()  # facing +y
    outcome = Outcome(
        fitness=0.0, terms={"dx_m": 0.0}, reason="ok", seconds_simulated=1.0,
        times_s=np.array([0.0, 1.0]), base_positions_m=np.array([[0, 0, 0.1], [0.01, 0.2, 0.1]]),
        base_orientations_xyzw=np.array([turned, turned]), joint_angles_rad=np.zeros((2, 12)),
        joint_targets_rad=np.zeros((2, 12)), wall_s=0.0, joint_names=(),
    )
    assert forward_progress_m(outcome) == pytest.approx(0.2)
