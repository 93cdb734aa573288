"""The LocoKit quadruped in PyBullet: loops hold, failed actuators stop, online learning,
recording and the ``tol locokit`` command (paper 000)."""

from __future__ import annotations

import contextlib
import io
import json
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from bodies.locokit import quadruped_plan
from bodies.locokit_leg import LegFitnessWeights
from bodies.plan import BodyPlan
from ecosystem.cli.main import main
from ecosystem.studies.locokit.experiments import (
    GaitBudget,
    failure_trial,
    fixed_gait_velocity,
    gait_trial,
    learning_experiment,
)
from ecosystem.studies.locokit.legs import LegSpsaSettings, find_leg_extremes
from ecosystem.studies.locokit.recording import LifeRecording
from ecosystem.studies.locokit.robot import (
    DIAGONAL_TROT,
    HIND_LEG_JOINTS,
    ZERO_GAIT,
    GaitSettings,
    OnlineRobot,
    learn_online,
    spsa_for,
)
from tests.ecosystem.rrd_reading import view_origins

PLAN = quadruped_plan()


def knee_gaps_mm(plan: BodyPlan, motions: np.ndarray) -> np.ndarray:
    """(constraints, samples) distance between the two links' copies of each knee point."""
    gaps = []
    for constraint in plan.constraints:
        point = np.asarray(constraint.point_m)
        ends = [
            Rotation.from_quat(motions[:, link, 3:]).apply(point) + motions[:, link, :3]
            for link in (constraint.link_a, constraint.link_b)
        ]
        gaps.append(np.linalg.norm(ends[0] - ends[1], axis=1))
    return 1000.0 * np.array(gaps)


def test_loops_hold_over_10_s_of_rotation_while_walking() -> None:
    recording = LifeRecording()
    with OnlineRobot(PLAN, initial_phases=DIAGONAL_TROT, recorder=recording) as robot:
        robot.simulation.run(robot.controller, 10.0, recorder=recording)
    outcome, motions = recording.combined()
    turns = np.ptp(outcome.joint_angles_rad, axis=0) / (2 * math.pi)
    assert np.all(turns > 6.0)  # 10 s at 0.7 Hz: every crank turned about 7 times
    gaps = knee_gaps_mm(PLAN, motions)
    assert gaps.max() < 8.0, f"a knee opened by {gaps.max():.1f} mm"
    assert gaps.mean() < 2.0


def test_a_stopped_actuator_does_not_move_while_the_others_do() -> None:
    recording = LifeRecording()
    with OnlineRobot(PLAN, initial_phases=DIAGONAL_TROT, recorder=recording) as robot:
        robot.fail(HIND_LEG_JOINTS)
        robot.simulation.run(robot.controller, 5.0, recorder=recording)
    angles = recording.combined()[0].joint_angles_rad
    travel = np.ptp(angles, axis=0)
    stopped = list(HIND_LEG_JOINTS)
    running = [i for i in range(8) if i not in stopped]
    assert np.all(travel[stopped] < 0.1), travel[stopped]  # holding servo: a few degrees of give
    assert np.all(travel[running] > 2 * math.pi), travel[running]


def test_reward_window_is_five_gait_steps() -> None:
    settings = GaitSettings()
    assert settings.window_s == pytest.approx(5 / 0.7)
    with OnlineRobot(PLAN, settings) as robot:
        assert robot.spec.n_parameters == 8
        assert robot.spec.mode == "rotate" and robot.spec.omega_hz == 0.7
        velocity = robot.window(np.asarray(DIAGONAL_TROT))
        assert robot.simulation.time_s == pytest.approx(1.0 + settings.window_s, abs=0.02)
        assert velocity > 0.0 and robot.windows[-1].reason == "ok"


def test_online_learning_is_deterministic_and_records_the_life(tmp_path) -> None:
    lives = []
    for _ in range(2):
        recording = LifeRecording()
        with OnlineRobot(PLAN, recorder=recording) as robot:
            learner = spsa_for(robot, np.asarray(ZERO_GAIT), np.random.default_rng(5))
            trace = learn_online(robot, learner, 1)
            path = tmp_path / "life.rrd"
            recording.write(str(path), robot)
        lives.append(trace)
        outcome, motions = recording.combined()
        assert len(trace.rewards_cm_s) == 2 and len(trace.thetas) == 1
        assert np.all(np.diff(outcome.times_s) > 0)
        assert motions.shape == (len(outcome.times_s), len(PLAN.links), 7)
        assert path.stat().st_size > 10_000
        origins = view_origins(path)
        assert {("3D", "life/world"), ("TimeSeries", "learning/reward_cm_s"),
                ("TimeSeries", "learning/phase")} <= origins
    assert lives[0] == lives[1]
    assert not np.allclose(lives[0].final_theta, 0.0)  # SPSA moved the phase shifts


def run_json(argv: list[str]) -> dict:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    result: dict = json.loads(out.getvalue())  # stdout is pure JSON
    return result


def test_tol_locokit_leg_extremes_json() -> None:
    result = run_json(["locokit", "leg-extremes", "--leg-iterations", "1", "--json"])
    assert set(result) == {"experiment", "area_max_mm2", "step_max_mm", "length_min_mm"}
    assert result["area_max_mm2"] > 0 and result["length_min_mm"] > 0


@pytest.mark.slow
def test_tol_locokit_learn_json() -> None:
    result = run_json(["locokit", "learn", "--trials", "1", "--iterations", "1",
                       "--playback-windows", "1", "--json"])
    assert result["experiment"] == "learn" and len(result["trials"]) == 1
    assert result["paper_trot_cm_s"] >= 0.0


@pytest.mark.slow
def test_tol_locokit_learn_on_the_boom_json() -> None:
    result = run_json(["locokit", "learn", "--trials", "1", "--iterations", "1",
                       "--playback-windows", "1", "--boom", "--spsa-a", "0.0015", "--json"])
    assert result["boom"]["lift_kg"] == 0.665 and result["boom"]["radius_m"] == 1.5
    assert result["spsa_a"] == 0.0015
    assert result["diagonal_trot_cm_s"] > 8.0
    free = run_json(["locokit", "learn", "--trials", "1", "--iterations", "1",
                     "--playback-windows", "1", "--json"])
    assert free["boom"] is None and free["spsa_a"] == 0.0006
    assert free["diagonal_trot_cm_s"] != result["diagonal_trot_cm_s"]


def test_tol_locokit_rejects_a_bad_budget(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["locokit", "failure", "--iterations", "0"]) == 2
    assert "argument --iterations: must be an integer in [1, 1,000,000]" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["learn", "--seed", "-1"], "--seed"),
        (["learn", "--trials", "0"], "--trials"),
        (["learn", "--iterations", "-3"], "--iterations"),
        (["learn", "--playback-windows", "0"], "--playback-windows"),
        (["leg-extremes", "--seed", "-1"], "--seed"),
        (["leg-extremes", "--leg-iterations", "0"], "--leg-iterations"),
    ],
)
def test_tol_locokit_names_a_bad_number_in_one_line_before_any_work(
    argv: list[str], option: str, capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def no_work(*args: object, **kwargs: object) -> None:
        raise AssertionError("an experiment started despite a bad option")

    monkeypatch.setattr("ecosystem.studies.locokit.legs.find_leg_extremes", no_work)
    monkeypatch.setattr("ecosystem.studies.locokit.experiments.learning_experiment", no_work)
    assert main(["locokit", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and option in err and "Traceback" not in err


@pytest.mark.slow
def test_leg_fitness_extremes_are_what_leg_extremes_finds() -> None:
    """The eq. 8 normalizers in LegFitnessWeights are ``tol locokit leg-extremes --seed 0``."""
    found = find_leg_extremes(rng=np.random.default_rng(0),
                              settings=LegSpsaSettings(iterations=100))
    weights = LegFitnessWeights()
    assert round(found["area_max_mm2"]) == weights.area_max_mm2
    assert round(found["step_max_mm"], 1) == weights.step_max_mm
    assert round(found["length_min_mm"], 1) == weights.length_min_mm


def test_short_learning_run_beats_the_all_zero_start() -> None:
    """Reduced version of the learning trial: 6 SPSA iterations (86 s of robot life)."""
    zero = fixed_gait_velocity(PLAN, ZERO_GAIT, windows=1)
    trial = gait_trial(PLAN, seed=3, budget=GaitBudget(iterations=6, playback_windows=1))
    assert trial["broken"] == ""
    assert trial["playback_cm_s"] > zero + 1.0


@pytest.mark.slow
def test_learned_playback_beats_the_zero_start_in_every_trial() -> None:
    """The learning experiment of Table 1 (paper 000), shortened to 3 trials of 30 iterations."""
    result = learning_experiment(PLAN, trials=3, budget=GaitBudget(iterations=30,
                                                                   playback_windows=3))
    assert result["playback_beats_zero_start_in_every_trial"]
    assert result["paper_trot_cm_s"] == pytest.approx(result["zero_start_cm_s"], abs=0.5)


def test_a_failure_life_starts_with_the_learning_trial_of_the_same_seed() -> None:
    """``tol locokit failure`` lives begin with exactly ``tol locokit learn``'s trials."""
    budget = GaitBudget(iterations=2, playback_windows=1, failure_iterations=1)
    trial = gait_trial(PLAN, seed=2, budget=budget)
    life = failure_trial(PLAN, "hind-leg", seed=2, budget=budget)
    assert life["learning_cm_s"] == trial["learning_cm_s"]
    assert life["before_cm_s"] == trial["playback_cm_s"]


@pytest.mark.slow
def test_tol_locokit_failure_is_the_same_on_one_or_two_workers_and_shows_progress(
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["locokit", "failure", "--which", "hind-leg", "--trials", "2", "--iterations", "1",
            "--failure-iterations", "1", "--playback-windows", "1", "--json"]
    results = []
    for workers in ("1", "2"):
        assert main([*argv, "--workers", workers]) == 0
        captured = capsys.readouterr()
        results.append(json.loads(captured.out))
        assert "locokit failure" in captured.err and "20/20" in captured.err
    assert results[0] == results[1]
    run = results[0]["runs"][0]
    assert [t["seed"] for t in run["trials"]] == [0, 1]
    assert run["before_cm_s"]["n"] == 2 and 0 <= run["recovered"] <= 2
