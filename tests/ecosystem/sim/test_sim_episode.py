"""Episodes: timing, sampling, determinism (fresh and reused worlds), rest, gaits, invalid
episodes, locked joints, continued simulations."""

from __future__ import annotations

import dataclasses
import json
import pickle

import numpy as np
import pytest

from bodies.kinematics import trajectory_link_motions
from bodies.library import reference_plan
from bodies.plan import BodyPlan
from brains.base import Sensors
from ecosystem.sim.episode import EpisodeSettings, Outcome, Simulation, run_episode
from ecosystem.sim.errors import SimError
from ecosystem.sim.world import World
from tests.ecosystem import toy_plans


class Wave:
    """Targets amplitude * sin(2 pi f t - lag * joint): a travelling wave along the joints."""

    def __init__(self, n_joints: int, amplitude: float = 0.5, hz: float = 1.0, lag: float = 1.0):
        self.t = 0.0
        self.amplitude, self.omega = amplitude, 2 * np.pi * hz
        self.lags = lag * np.arange(n_joints)
        self.seen: list[Sensors] = []

    def control(self, dt_s: float, sensors: Sensors) -> np.ndarray:
        self.seen.append(sensors)
        self.t += dt_s
        return self.amplitude * np.sin(self.omega * self.t - self.lags)


class Constant:
    def __init__(self, targets: np.ndarray):
        self.targets = np.asarray(targets, dtype=float)

    def control(self, dt_s: float, sensors: Sensors) -> np.ndarray:
        return self.targets


def zero(plan: BodyPlan) -> Constant:
    return Constant(np.zeros(len(plan.active_joints)))


def same(a: Outcome, b: Outcome) -> bool:
    arrays = ("times_s", "base_positions_m", "base_orientations_xyzw", "joint_angles_rad",
              "joint_targets_rad")
    return (a.fitness == b.fitness and a.terms == b.terms and a.reason == b.reason
            and all(np.array_equal(getattr(a, n), getattr(b, n)) for n in arrays))


@pytest.fixture(scope="module")
def gecko() -> BodyPlan:
    return reference_plan("gecko")


def test_samples_follow_the_documented_rates(gecko: BodyPlan) -> None:
    settings = EpisodeSettings(seconds=2.0, sample_hz=20.0)
    controller = Wave(6)
    outcome = run_episode(gecko, controller, settings)
    assert settings.control_period_s == pytest.approx(1 / 60)
    assert outcome.reason == "ok" and outcome.seconds_simulated == pytest.approx(2.0)
    assert outcome.times_s.shape == (41,)
    assert np.allclose(np.diff(outcome.times_s), 1 / 20)
    assert outcome.base_positions_m.shape == (41, 3)
    assert outcome.base_orientations_xyzw.shape == (41, 4)
    assert outcome.joint_angles_rad.shape == outcome.joint_targets_rad.shape == (41, 6)
    assert outcome.joint_names == tuple(j.name for j in gecko.active_joints)
    assert len(controller.seen) == 120  # 2 s at 60 Hz
    assert [s.time_s for s in controller.seen[:3]] == pytest.approx([0.0, 1 / 60, 2 / 60])
    # the targets sampled are what the controller returned at that control step
    replay = Wave(6)
    expected = [replay.control(1 / 60, s) for s in controller.seen][::3]
    assert np.array_equal(outcome.joint_targets_rad[:40], np.array(expected))
    # the start is the settled pose at the development orientation
    assert np.allclose(outcome.base_orientations_xyzw[0], [0, 0, 0, 1], atol=1e-3)
    summary = outcome.summary()
    json.dumps(summary)
    assert summary["terms"]["speed_cm_s"] == pytest.approx(
        100 * np.hypot(*(outcome.base_positions_m[-1, :2] - outcome.base_positions_m[0, :2])) / 2.0
    )


def test_bad_settings_are_clear_errors(gecko: BodyPlan) -> None:
    with pytest.raises(SimError, match="sample_hz"):
        EpisodeSettings(sample_hz=7.0)
    with pytest.raises(SimError, match="fitness"):
        EpisodeSettings(fitness="beauty")
    with pytest.raises(SimError, match="locked_joints"):
        Simulation(gecko, EpisodeSettings(locked_joints=(6,)))


def test_episodes_are_bit_identical_in_fresh_and_reused_worlds(gecko: BodyPlan) -> None:
    settings = EpisodeSettings(seconds=3.0)
    fresh = run_episode(gecko, Wave(6), settings)
    with World() as world:
        other = run_episode(toy_plans.quadruped_plan(), Wave(6), settings, world=world)
        reused = [run_episode(gecko, Wave(6), settings, world=world) for _ in range(2)]
        assert world.is_open
    assert other.fitness != fresh.fitness
    assert all(same(fresh, outcome) for outcome in reused)
    assert fresh.fitness > 0.0


def test_outcome_pickles(gecko: BodyPlan) -> None:
    outcome = run_episode(gecko, Wave(6), EpisodeSettings(seconds=0.5))
    assert same(pickle.loads(pickle.dumps(outcome)), outcome)


REST_BODIES = ("gecko", "spider", "snake", "yamor-i", "yamor-t", "yamor-h", "locokit-quadruped")


@pytest.mark.parametrize("name", REST_BODIES)
def test_reference_body_with_joints_at_zero_rests(name: str) -> None:
    plan = reference_plan(name)
    outcome = run_episode(plan, zero(plan), EpisodeSettings(seconds=5.0, sample_hz=60.0))
    assert_rests(outcome)


@pytest.mark.parametrize(
    "plan", [toy_plans.brick_plan(), toy_plans.chain_plan(4), toy_plans.quadruped_plan()],
    ids=lambda plan: plan.name,
)
def test_hand_made_body_with_joints_at_zero_rests(plan: BodyPlan) -> None:
    outcome = run_episode(plan, zero(plan), EpisodeSettings(seconds=5.0, sample_hz=60.0))
    assert_rests(outcome)


def assert_rests(outcome: Outcome, max_joint_angle_rad: float = 0.05) -> None:
    assert outcome.reason == "ok"
    assert outcome.terms["displacement_m"] < 0.01
    travel = np.linalg.norm(outcome.base_positions_m - outcome.base_positions_m[0], axis=1)
    assert travel.max() < 0.01
    step = np.linalg.norm(np.diff(outcome.base_positions_m, axis=0), axis=1)
    assert step.max() < 1e-4  # no jitter: under 0.1 mm per 1/60 s
    assert np.abs(outcome.joint_angles_rad).max(initial=0.0) < max_joint_angle_rad


def test_travelling_wave_moves_the_snake() -> None:
    """Documented: 0.5 rad, 1 Hz, 1 rad lag per hinge moves the snake > 0.3 m in 10 s."""
    outcome = run_episode(reference_plan("snake"), Wave(8), EpisodeSettings(seconds=10.0))
    assert outcome.reason == "ok"
    assert outcome.terms["displacement_m"] > 0.3
    assert outcome.fitness == pytest.approx(outcome.terms["speed_cm_s"])


def test_nan_targets_end_the_episode_with_zero_fitness(gecko: BodyPlan) -> None:
    class GoesNan(Wave):
        def control(self, dt_s: float, sensors: Sensors) -> np.ndarray:
            targets = super().control(dt_s, sensors)
            return targets * np.nan if sensors.time_s >= 1.0 else targets

    outcome = run_episode(gecko, GoesNan(6), EpisodeSettings(seconds=3.0))
    assert outcome.reason == "nan" and outcome.fitness == 0.0
    assert outcome.seconds_simulated == pytest.approx(1.0)
    assert np.all(np.isfinite(outcome.base_positions_m))
    assert np.all(np.isfinite(outcome.joint_targets_rad))
    json.dumps(outcome.summary())


@pytest.mark.parametrize(
    ("limits", "reason"),
    [({"flung_speed_m_s": 0.01}, "flung"), ({"exploding_joint_speed_rad_s": 1.0}, "exploding")],
)
def test_implausible_motion_ends_the_episode(gecko: BodyPlan, limits: dict, reason: str) -> None:
    outcomes = [
        run_episode(gecko, Wave(6, amplitude=1.0, hz=2.0),
                    EpisodeSettings(seconds=3.0, sample_hz=hz, **limits))
        for hz in (10.0, 60.0)
    ]
    for outcome in outcomes:
        assert outcome.reason == reason and outcome.fitness == 0.0
        assert outcome.seconds_simulated < 3.0
    assert len(outcomes[0].times_s) < 31
    # where an episode ends does not depend on how often it is sampled
    assert outcomes[0].seconds_simulated == outcomes[1].seconds_simulated


def test_locked_joints_hold_their_angle(gecko: BodyPlan) -> None:
    free = run_episode(gecko, Wave(6), EpisodeSettings(seconds=2.0))
    locked = run_episode(gecko, Wave(6), EpisodeSettings(seconds=2.0, locked_joints=(0, 3)))
    for outcome, still in ((locked, True), (free, False)):
        spread = np.ptp(outcome.joint_angles_rad[:, [0, 3]], axis=0)
        assert bool(np.all(spread < 0.02)) is still, spread
    assert np.all(locked.joint_targets_rad[:, [0, 3]] == locked.joint_targets_rad[0, [0, 3]])
    assert np.ptp(locked.joint_angles_rad[:, 1]) > 0.3


def test_simulation_continues_from_where_it_stopped(gecko: BodyPlan) -> None:
    settings = EpisodeSettings(seconds=1.0)
    with Simulation(gecko, settings) as simulation:
        first = simulation.run(Wave(6))
        second = simulation.run(Wave(6, amplitude=0.3), 2.0)
        assert simulation.time_s == pytest.approx(settings.settle_s + 3.0)
    assert np.array_equal(first.base_positions_m[-1], second.base_positions_m[0])
    assert second.seconds_simulated == pytest.approx(2.0)
    with Simulation(gecko, settings) as simulation:
        again = simulation.run(Wave(6))
    assert same(first, again)


class KeepsLinks:
    def record_episode(self, plan: BodyPlan, outcome: Outcome, *, link_motions=None) -> None:
        self.plan, self.outcome, self.link_motions = plan, outcome, link_motions


def test_recording_changes_nothing_and_link_motions_match_kinematics(gecko: BodyPlan) -> None:
    settings = EpisodeSettings(seconds=2.0, sample_hz=30.0)
    recorder = KeepsLinks()
    recorded = run_episode(gecko, Wave(6, amplitude=0.8), settings, recorder=recorder)
    assert same(recorded, run_episode(gecko, Wave(6, amplitude=0.8), settings))
    assert recorder.link_motions.shape == (61, len(gecko.links), 7)
    rebuilt = trajectory_link_motions(gecko, recorded.base_positions_m,
                                      recorded.base_orientations_xyzw, recorded.joint_angles_rad)
    assert np.abs(rebuilt[..., :3] - recorder.link_motions[..., :3]).max() < 1e-5
    dots = np.abs(np.sum(rebuilt[..., 3:] * recorder.link_motions[..., 3:], axis=-1))
    assert dots.min() > 1 - 1e-6


def random_plans(family: str, count: int, seed: int) -> list[BodyPlan]:
    from bodies.develop import develop
    from genome.body import BodyLimits, random_body

    rng = np.random.default_rng(seed)
    return [develop(random_body(family, rng, BodyLimits(max_modules=20))) for _ in range(count)]


@pytest.mark.parametrize("family", ["robogen", "yamor"])
def test_random_bodies_build_and_rest_once_settled(family: str) -> None:
    """Random bodies may topple from their development pose; after 3 s they rest for 5 s."""
    for plan in random_plans(family, 3, seed=7):
        settings = EpisodeSettings(seconds=5.0, settle_s=3.0, sample_hz=60.0)
        assert_rests(run_episode(plan, zero(plan), settings), max_joint_angle_rad=0.2)


def test_a_controller_with_the_wrong_number_of_targets_is_an_error(gecko: BodyPlan) -> None:
    with pytest.raises(SimError, match="returned 5 targets for 6 active joints"):
        run_episode(gecko, Constant(np.zeros(5)), EpisodeSettings(seconds=0.1))


def test_settling_uses_the_episode_position_gain(gecko: BodyPlan) -> None:
    """The servos hold zero during settling with ``position_gain``: stiffer servos sag less."""
    sags = []
    for gain in (0.1, 0.5):
        with Simulation(gecko, EpisodeSettings(position_gain=gain)) as simulation:
            sags.append(np.abs(simulation.drive.read_joints()[1]).max())
    assert sags[1] < sags[0] / 3


def test_non_finite_durations_are_clear_errors(gecko: BodyPlan) -> None:
    with pytest.raises(SimError, match="seconds must be finite"):
        EpisodeSettings(seconds=float("inf"))
    with pytest.raises(SimError, match="settle_s must be finite"):
        EpisodeSettings(settle_s=float("nan"))
    with Simulation(gecko, EpisodeSettings(settle_s=0.0)) as simulation, pytest.raises(
        SimError, match="episode seconds must be finite"
    ):
        simulation.run(zero(gecko), float("inf"))


def test_the_final_state_is_checked_even_between_two_base_checks(gecko: BodyPlan) -> None:
    """3 control steps (0.05 s) end before the next 10 Hz check: the end state is checked too."""
    settings = EpisodeSettings(seconds=0.05, flung_speed_m_s=1e-3)
    assert settings.control_steps(settings.seconds) % settings.controls_per_check != 0
    outcome = run_episode(gecko, Wave(6, amplitude=1.0, hz=2.0), settings)
    assert outcome.reason == "flung" and outcome.fitness == 0.0
    assert len(outcome.times_s) == 1  # only the start sample was valid
    calm = run_episode(gecko, Wave(6, amplitude=1.0, hz=2.0), EpisodeSettings(seconds=0.05))
    assert calm.reason == "ok" and calm.fitness > 0.0


def test_a_passive_joint_spinning_too_fast_ends_the_episode() -> None:
    arm = toy_plans.chain_plan(1, axes=((0.0, 1.0, 0.0),))
    passive = dataclasses.replace(arm, joints=(dataclasses.replace(arm.joints[0], active=False),))
    settings = EpisodeSettings(seconds=1.0, settle_s=0.0, exploding_joint_speed_rad_s=1.0)
    outcome = run_episode(passive, Constant(np.zeros(0)), settings)  # the arm falls freely
    assert outcome.reason == "exploding" and outcome.fitness == 0.0
    assert outcome.joint_angles_rad.shape[1] == 0  # passive joints are not in the arrays
    relaxed = dataclasses.replace(settings, exploding_joint_speed_rad_s=100.0)
    assert run_episode(passive, Constant(np.zeros(0)), relaxed).reason == "ok"
