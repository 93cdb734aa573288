"""The experiments of paper 000 on the LocoKit quadruped: Table 1 (online learning against fixed
gaits), sec. 6.2 (actuator failures) and sec. 6.3-6.4 (optimized legs walking in PyBullet).

Each returns a JSON-able dict (velocities in cm/s) that ``tol locokit`` prints.
"""

from __future__ import annotations

import math
from concurrent.futures import Executor
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from bodies.locokit import QuadrupedDesign, quadruped_plan
from bodies.locokit_leg import LegEvaluation, LegLimits, evaluate_leg, narrow_limits
from bodies.plan import BodyPlan
from ecosystem.experiment.typed_toml import ConfigError
from ecosystem.runs.replicate_statistics import spread_json
from ecosystem.studies.locokit.legs import (
    DEFAULT_LEG_LIMITS,
    DEFAULT_LEG_SPSA,
    LegOptimization,
    LegSpsaSettings,
    find_leg_extremes,
    optimize_leg,
)
from ecosystem.studies.locokit.lives import Job, Progress, StepCallback, run_jobs
from ecosystem.studies.locokit.recording import LifeRecording
from ecosystem.studies.locokit.robot import (
    DEFAULT_GAIT_SETTINGS,
    DIAGONAL_TROT,
    HIND_LEG_JOINTS,
    KNEE_JOINTS,
    PAPER_TROT,
    ZERO_GAIT,
    GaitSettings,
    OnlineRobot,
    learn_online,
    spsa_for,
)

TRIALS = 5
"""Robot lives (seeds) of a learning or failure experiment."""


@dataclass(frozen=True, kw_only=True)
class GaitBudget:
    """Lengths of the gait experiments (SPSA iterations are two reward windows each)."""

    iterations: int = 100
    """Learning iterations per trial: 100 x 2 x 7.14 s = 23.8 simulated minutes (sec. 6.1: the
    robot learned "for a minimum of 20 minutes until the gait velocity has stabilized")."""
    playback_windows: int = 6
    """Reward windows of a playback (42.9 s), after one window of transition."""
    failure_iterations: int = 50
    """Learning iterations after an actuator failure (11.9 simulated minutes)."""


def fixed_gait_velocity(
    plan: BodyPlan, phases: tuple[float, ...], *, windows: int,
    settings: GaitSettings = DEFAULT_GAIT_SETTINGS, on_step: StepCallback | None = None,
) -> float:
    """Mean velocity (cm/s) of a fixed gait on a fresh robot, after one window of start-up.

    The robot has no randomness: a fixed gait gives one number, not a sample."""
    with OnlineRobot(plan, settings, initial_phases=phases, on_window=on_step) as robot:
        robot.window(np.asarray(phases))
        return robot.velocity(np.asarray(phases), windows)


def gait_trial(
    plan: BodyPlan, *, seed: int, budget: GaitBudget = GaitBudget(),
    settings: GaitSettings = DEFAULT_GAIT_SETTINGS, rrd_path: str | None = None,
    on_step: StepCallback | None = None,
) -> dict[str, Any]:
    """One learning trial from all zeros: learning velocity, then playback of SPSA's theta.

    With ``rrd_path`` the whole life (learning and playback) is written there (Rerun).
    """
    rng = np.random.default_rng(seed)
    recording = LifeRecording() if rrd_path else None
    with OnlineRobot(plan, settings, recorder=recording, on_window=on_step) as robot:
        learner = spsa_for(robot, np.asarray(ZERO_GAIT), rng)
        trace = learn_online(robot, learner, budget.iterations)
        theta = trace.final_theta
        robot.window(theta)  # transition into playback
        playback = robot.velocity(theta, budget.playback_windows)
        if recording is not None and rrd_path:
            recording.write(rrd_path, robot, description=(
                f"LocoKit quadruped learning online (SPSA on 8 phase shifts, seed {seed}): "
                f"{budget.iterations} iterations, then playback of the learned gait."))
        return {
            "seed": seed,
            "learning_cm_s": trace.learning_velocity(),
            "playback_cm_s": playback,
            "learned_phases_rad": [float(v) for v in theta],
            "rewards_cm_s": list(trace.rewards_cm_s),
            "broken": robot.broken,
            "falls": robot.falls,
        }


def settings_json(settings: GaitSettings) -> dict[str, Any]:
    """The gait settings a result depends on beyond the defaults' names: SPSA's gains and the
    boom (None: the robot walks free)."""
    boom = settings.boom
    return {"spsa_a": settings.spsa_a, "spsa_c": settings.spsa_c,
            "boom": asdict(boom) if boom is not None else None}


def gait_windows(budget: GaitBudget, *, failure: bool = False) -> int:
    """Reward windows of one learning trial (``failure``: of one failure life)."""
    learning = 2 * budget.iterations + 1 + budget.playback_windows
    if not failure:
        return learning
    return learning + 2 * budget.failure_iterations + 2 * (1 + budget.playback_windows)


def spread(values: list[float]) -> dict[str, float]:
    """Median, quartiles, count and mean of per-trial values (cm/s), for tables of replicate
    trials."""
    return {**spread_json(values), "mean": float(np.mean(values))}


FIXED_GAITS: dict[str, tuple[float, ...]] = {
    "zero_start_cm_s": ZERO_GAIT, "paper_trot_cm_s": PAPER_TROT,
    "diagonal_trot_cm_s": DIAGONAL_TROT,
}
"""The fixed gaits of Table 1: all-zero start, the paper's trot vector, our diagonal trot."""


def learning_experiment(
    plan: BodyPlan, *, trials: int = TRIALS, seed: int = 0, budget: GaitBudget = GaitBudget(),
    settings: GaitSettings = DEFAULT_GAIT_SETTINGS, rrd_path: str | None = None,
    executor: Executor | None = None, progress: Progress | None = None,
) -> dict[str, Any]:
    """Sec. 6.1 / Table 1: the fixed gaits (:data:`FIXED_GAITS`) and ``trials`` learning trials
    (seeds ``seed .. seed + trials - 1``), each an independent robot life (a job of
    :func:`~ecosystem.studies.locokit.lives.run_jobs`: same results on any ``executor``).

    ``learning_cost`` is 1 - mean learning velocity / mean playback velocity (paper: 11.6 %);
    ``learning`` and ``playback`` give median and quartiles over the trials; ``rrd_path``
    records the first trial's life.
    """
    windows = budget.playback_windows
    fixed_jobs = [
        Job(function=fixed_gait_velocity,
            kwargs={"plan": plan, "phases": phases, "windows": windows, "settings": settings},
            steps=1 + windows)
        for phases in FIXED_GAITS.values()
    ]
    trial_jobs = [
        Job(function=gait_trial,
            kwargs={"plan": plan, "seed": seed + k, "budget": budget, "settings": settings,
                    "rrd_path": rrd_path if k == 0 else None},
            steps=gait_windows(budget))
        for k in range(trials)
    ]
    done = run_jobs(fixed_jobs + trial_jobs, executor=executor, progress=progress)
    fixed = dict(zip(FIXED_GAITS, done[: len(fixed_jobs)], strict=True))
    results: list[dict[str, Any]] = done[len(fixed_jobs):]
    learning = [r["learning_cm_s"] for r in results]
    playback = [r["playback_cm_s"] for r in results]
    trot = fixed["diagonal_trot_cm_s"]
    return {
        "experiment": "learn",
        **settings_json(settings),
        "window_s": settings.window_s,
        "iterations": budget.iterations,
        **fixed,
        "trials": results,
        "learning": spread(learning),
        "playback": spread(playback),
        "mean_learning_cm_s": float(np.mean(learning)),
        "mean_playback_cm_s": float(np.mean(playback)),
        "learning_cost": 1.0 - float(np.mean(learning) / np.mean(playback))
        if np.mean(playback) > 0 else math.nan,
        "playback_over_trot": float(np.median(playback)) / trot if trot > 0 else math.nan,
        "playback_beats_zero_start_in_every_trial": all(
            r["playback_cm_s"] > fixed["zero_start_cm_s"] for r in results),
    }


FAILURES: dict[str, tuple[int, ...]] = {"hind-leg": HIND_LEG_JOINTS, "knees": KNEE_JOINTS}
"""The two failures of sec. 6.2 (active-joint indices that stop)."""


def failure_trial(
    plan: BodyPlan, failure: str, *, seed: int = 0, budget: GaitBudget = GaitBudget(),
    settings: GaitSettings = DEFAULT_GAIT_SETTINGS, rrd_path: str | None = None,
    on_step: StepCallback | None = None,
) -> dict[str, Any]:
    """Sec. 6.2 on one robot life: learn from all zeros, play the gait back (velocity before the
    failure), stop the ``failure``'s actuators where they are, play the same gait back (after,
    without learning), then keep learning (after, with learning: the learning velocity and the
    playback of the readapted gait)."""
    if failure not in FAILURES:
        raise ConfigError(f"unknown failure {failure!r} (known: {', '.join(FAILURES)})")
    rng = np.random.default_rng(seed)
    recording = LifeRecording() if rrd_path else None
    windows = budget.playback_windows
    with OnlineRobot(plan, settings, recorder=recording, on_window=on_step) as robot:
        learner = spsa_for(robot, np.asarray(ZERO_GAIT), rng)
        before_trace = learn_online(robot, learner, budget.iterations)
        learning = before_trace.learning_velocity()
        theta = before_trace.final_theta
        robot.window(theta)
        before = robot.velocity(theta, windows)
        robot.fail(FAILURES[failure])
        robot.window(theta)
        after_no_learning = robot.velocity(theta, windows)
        after_trace = learn_online(robot, learner, budget.failure_iterations)
        readapted = after_trace.final_theta
        robot.window(readapted)
        after_playback = robot.velocity(readapted, windows)
        if recording is not None and rrd_path:
            recording.write(rrd_path, robot, description=f"LocoKit failure {failure}")
        return {
            "failure": failure,
            "locked_joints": [robot.spec.topology.joint_names[i] for i in FAILURES[failure]],
            "seed": seed,
            "learning_cm_s": learning,
            "before_cm_s": before,
            "after_without_learning_cm_s": after_no_learning,
            "after_learning_cm_s": after_trace.learning_velocity(),
            "after_learned_playback_cm_s": after_playback,
            "broken": robot.broken,
            "falls": robot.falls,
        }


FAILURE_COLUMNS: tuple[str, ...] = (
    "learning_cm_s", "before_cm_s", "after_without_learning_cm_s", "after_learning_cm_s",
    "after_learned_playback_cm_s",
)


def failure_experiment(
    plan: BodyPlan, failures: tuple[str, ...] = tuple(FAILURES), *, trials: int = TRIALS,
    seed: int = 0, budget: GaitBudget = GaitBudget(),
    settings: GaitSettings = DEFAULT_GAIT_SETTINGS, rrd_path: str | None = None,
    executor: Executor | None = None, progress: Progress | None = None,
) -> dict[str, Any]:
    """Sec. 6.2 for each of ``failures`` over ``trials`` lives (seeds ``seed ..``): per failure
    the trials and the median and quartiles of every column; ``recovered`` counts the trials
    whose learning after the failure beats the failed gait without learning. ``rrd_path``
    records the first life."""
    for failure in failures:
        if failure not in FAILURES:
            raise ConfigError(f"unknown failure {failure!r} (known: {', '.join(FAILURES)})")
    jobs = [
        Job(function=failure_trial,
            kwargs={"plan": plan, "failure": failure, "seed": seed + k, "budget": budget,
                    "settings": settings,
                    "rrd_path": rrd_path if (i, k) == (0, 0) else None},
            steps=gait_windows(budget, failure=True))
        for i, failure in enumerate(failures) for k in range(trials)
    ]
    done = run_jobs(jobs, executor=executor, progress=progress)
    runs = []
    for i, failure in enumerate(failures):
        lives = done[i * trials:(i + 1) * trials]
        runs.append({
            "failure": failure,
            "locked_joints": lives[0]["locked_joints"],
            "trials": lives,
            **{column: spread([life[column] for life in lives]) for column in FAILURE_COLUMNS},
            "recovered": sum(1 for life in lives if life["after_learning_cm_s"]
                             > life["after_without_learning_cm_s"]),
        })
    return {"experiment": "failure", **settings_json(settings), "iterations": budget.iterations,
            "failure_iterations": budget.failure_iterations, "runs": runs}


def legs_experiment(
    *, seed: int = 0, settings: LegSpsaSettings = DEFAULT_LEG_SPSA,
    gait_budget: GaitBudget = GaitBudget(), gait: GaitSettings = DEFAULT_GAIT_SETTINGS,
    rrd_path: str | None = None, narrow: bool = False,
    executor: Executor | None = None, progress: Progress | None = None,
) -> dict[str, Any]:
    """Sec. 6.3-6.4: SPSA on the six stick lengths (eq. 8) from the manual leg, then the
    quadruped with the optimized legs in PyBullet: the diagonal trot, and a learning trial
    (``rrd_path`` records it), next to the manual legs' trot. ``narrow`` adds sec. 6.4's narrow
    legal reachable space (:func:`bodies.locokit_leg.narrow_limits`) to the hard constraints."""
    limits = narrow_limits() if narrow else DEFAULT_LEG_LIMITS
    optimization = run_jobs(
        [Job(function=optimize_leg_job,
             kwargs={"seed": seed, "settings": settings, "limits": limits},
             steps=settings.iterations)],
        progress=_offset(progress, 0, settings.iterations + _legs_walk_windows(gait_budget)),
    )[0]
    start = evaluate_leg(optimization.start, limits=limits)
    best = evaluate_leg(optimization.best, limits=limits)
    manual_plan = quadruped_plan()
    optimized_plan = quadruped_plan(QuadrupedDesign(leg=optimization.best))
    windows = gait_budget.playback_windows
    trot = {"phases": DIAGONAL_TROT, "windows": windows, "settings": gait}
    walk, manual_trot, optimized_trot = run_jobs(
        [
            Job(function=gait_trial,
                kwargs={"plan": optimized_plan, "seed": seed, "budget": gait_budget,
                        "settings": gait, "rrd_path": rrd_path},
                steps=gait_windows(gait_budget)),
            Job(function=fixed_gait_velocity, kwargs={"plan": manual_plan, **trot},
                steps=1 + windows),
            Job(function=fixed_gait_velocity, kwargs={"plan": optimized_plan, **trot},
                steps=1 + windows),
        ],
        executor=executor,
        progress=_offset(progress, settings.iterations,
                         settings.iterations + _legs_walk_windows(gait_budget)),
    )
    return {
        "experiment": "legs",
        **settings_json(gait),
        "seed": seed,
        "narrow": narrow,
        "iterations": settings.iterations,
        "manual": {"design_mm": vars(optimization.start), **_leg_terms(start)},
        "optimized": {"design_mm": vars(optimization.best), **_leg_terms(best)},
        "fitness_curve": list(optimization.curve),
        "manual_trot_cm_s": manual_trot,
        "optimized_trot_cm_s": optimized_trot,
        "optimized_learning_cm_s": walk["learning_cm_s"],
        "optimized_playback_cm_s": walk["playback_cm_s"],
        "optimized_broken": walk["broken"],
        "optimized_falls": walk["falls"],
    }


def optimize_leg_job(
    *, seed: int, settings: LegSpsaSettings, limits: LegLimits,
    on_step: StepCallback | None = None,
) -> LegOptimization:
    """:func:`~ecosystem.studies.locokit.legs.optimize_leg` from the manual leg with eq. 8."""
    return optimize_leg(rng=np.random.default_rng(seed), settings=settings, limits=limits,
                        on_iteration=on_step)


EXTREMES_SPSA = LegSpsaSettings(iterations=100)
"""The budget of ``tol locokit leg-extremes``: 100 iterations per term."""


def leg_extremes_experiment(
    *, seed: int = 0, settings: LegSpsaSettings = EXTREMES_SPSA,
    progress: Progress | None = None,
) -> dict[str, Any]:
    """A_max, S_max and L_min of eq. 8 (:func:`~ecosystem.studies.locokit.legs.find_leg_extremes`),
    with progress counted in SPSA iterations."""
    extremes = run_jobs(
        [Job(function=_leg_extremes_job, kwargs={"seed": seed, "settings": settings},
             steps=3 * settings.iterations)],
        progress=progress,
    )[0]
    return {"experiment": "leg-extremes", **extremes}


def _leg_extremes_job(
    *, seed: int, settings: LegSpsaSettings, on_step: StepCallback | None = None,
) -> dict[str, float]:
    return find_leg_extremes(rng=np.random.default_rng(seed), settings=settings,
                             on_iteration=on_step)


def _legs_walk_windows(budget: GaitBudget) -> int:
    return gait_windows(budget) + 2 * (1 + budget.playback_windows)


def _offset(progress: Progress | None, before: int, total: int) -> Progress | None:
    """``progress`` for a later part of a job list: ``before`` steps done, ``total`` overall."""
    if progress is None:
        return None
    report = progress

    def shifted(done: int, _: int) -> None:
        report(before + done, total)

    return shifted


def _leg_terms(evaluation: LegEvaluation) -> dict[str, float]:
    return {"fitness": evaluation.fitness, "area_mm2": evaluation.area_mm2,
            "step_mm": evaluation.step_mm, "total_length_mm": evaluation.total_length_mm}


__all__ = [
    "EXTREMES_SPSA",
    "FAILURES",
    "FAILURE_COLUMNS",
    "FIXED_GAITS",
    "TRIALS",
    "GaitBudget",
    "failure_experiment",
    "failure_trial",
    "fixed_gait_velocity",
    "gait_trial",
    "gait_windows",
    "learning_experiment",
    "leg_extremes_experiment",
    "legs_experiment",
    "optimize_leg_job",
    "settings_json",
    "spread",
]
