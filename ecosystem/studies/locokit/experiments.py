"""The experiments of paper 000 on the LocoKit quadruped: Table 1 (online learning against fixed
gaits), sec. 6.2 (actuator failures) and sec. 6.3-6.4 (optimized legs walking in PyBullet).

Each returns a JSON-able dict (velocities in cm/s) that ``tol locokit`` prints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from bodies.locokit import QuadrupedDesign, quadruped_plan
from bodies.locokit_leg import LegEvaluation, evaluate_leg, narrow_limits
from bodies.plan import BodyPlan
from ecosystem.experiment.config import ConfigError
from ecosystem.studies.locokit.legs import (
    DEFAULT_LEG_LIMITS,
    DEFAULT_LEG_SPSA,
    LegSpsaSettings,
    optimize_leg,
)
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


@dataclass(frozen=True, kw_only=True)
class GaitBudget:
    """Lengths of the gait experiments (SPSA iterations are two reward windows each)."""

    iterations: int = 50
    """Learning iterations per trial: 50 x 2 x 7.14 s = 11.9 simulated minutes (the robot
    learned for 20 minutes, converging in about 8)."""
    playback_windows: int = 6
    """Reward windows of a playback (42.9 s), after one window of transition."""
    failure_iterations: int = 40
    """Learning iterations after an actuator failure."""


def fixed_gait_velocity(
    plan: BodyPlan, phases: tuple[float, ...], *, windows: int,
    settings: GaitSettings = DEFAULT_GAIT_SETTINGS,
) -> float:
    """Mean velocity (cm/s) of a fixed gait on a fresh robot, after one window of start-up."""
    with OnlineRobot(plan, settings, initial_phases=phases) as robot:
        robot.window(np.asarray(phases))
        return robot.velocity(np.asarray(phases), windows)


def gait_trial(
    plan: BodyPlan, *, seed: int, budget: GaitBudget = GaitBudget(),
    settings: GaitSettings = DEFAULT_GAIT_SETTINGS, rrd_path: str | None = None,
) -> dict[str, Any]:
    """One learning trial from all zeros: learning velocity, then playback of SPSA's theta.

    With ``rrd_path`` the whole life (learning and playback) is written there (Rerun).
    """
    rng = np.random.default_rng(seed)
    recording = LifeRecording() if rrd_path else None
    with OnlineRobot(plan, settings, recorder=recording) as robot:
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


def learning_experiment(
    plan: BodyPlan, *, trials: int = 5, seed: int = 0, budget: GaitBudget = GaitBudget(),
    settings: GaitSettings = DEFAULT_GAIT_SETTINGS, rrd_path: str | None = None,
) -> dict[str, Any]:
    """Sec. 6.1 / Table 1: the fixed gaits (all-zero start, paper trot vector, our diagonal
    trot) and ``trials`` learning trials (seeds ``seed .. seed + trials - 1``).

    ``learning_cost`` is 1 - mean learning velocity / mean playback velocity (paper: 11.6 %).
    ``rrd_path`` records the first trial's life.
    """
    windows = budget.playback_windows
    fixed = {
        "zero_start_cm_s": fixed_gait_velocity(plan, ZERO_GAIT, windows=windows,
                                               settings=settings),
        "paper_trot_cm_s": fixed_gait_velocity(plan, PAPER_TROT, windows=windows,
                                               settings=settings),
        "diagonal_trot_cm_s": fixed_gait_velocity(plan, DIAGONAL_TROT, windows=windows,
                                                  settings=settings),
    }
    results = [
        gait_trial(plan, seed=seed + k, budget=budget, settings=settings,
                   rrd_path=rrd_path if k == 0 else None)
        for k in range(trials)
    ]
    learning = float(np.mean([r["learning_cm_s"] for r in results]))
    playback = float(np.mean([r["playback_cm_s"] for r in results]))
    return {
        "experiment": "learn",
        "window_s": settings.window_s,
        "iterations": budget.iterations,
        **fixed,
        "trials": results,
        "mean_learning_cm_s": learning,
        "mean_playback_cm_s": playback,
        "learning_cost": 1.0 - learning / playback if playback > 0 else math.nan,
        "playback_beats_zero_start_in_every_trial": all(
            r["playback_cm_s"] > fixed["zero_start_cm_s"] for r in results),
    }


FAILURES: dict[str, tuple[int, ...]] = {"hind-leg": HIND_LEG_JOINTS, "knees": KNEE_JOINTS}
"""The two failures of sec. 6.2 (active-joint indices that stop)."""


def failure_experiment(
    plan: BodyPlan, failure: str, *, seed: int = 0, budget: GaitBudget = GaitBudget(),
    settings: GaitSettings = DEFAULT_GAIT_SETTINGS, rrd_path: str | None = None,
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
    with OnlineRobot(plan, settings, recorder=recording) as robot:
        learner = spsa_for(robot, np.asarray(ZERO_GAIT), rng)
        before_trace = learn_online(robot, learner, budget.iterations)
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
            "experiment": "failure",
            "failure": failure,
            "locked_joints": [robot.spec.topology.joint_names[i] for i in FAILURES[failure]],
            "seed": seed,
            "before_cm_s": before,
            "after_without_learning_cm_s": after_no_learning,
            "after_learning_cm_s": after_trace.learning_velocity(),
            "after_learned_playback_cm_s": after_playback,
            "broken": robot.broken,
            "falls": robot.falls,
        }


def legs_experiment(
    *, seed: int = 0, settings: LegSpsaSettings = DEFAULT_LEG_SPSA,
    gait_budget: GaitBudget = GaitBudget(), gait: GaitSettings = DEFAULT_GAIT_SETTINGS,
    rrd_path: str | None = None, narrow: bool = False,
) -> dict[str, Any]:
    """Sec. 6.3-6.4: SPSA on the six stick lengths (eq. 8) from the manual leg, then the
    quadruped with the optimized legs in PyBullet: the diagonal trot, and a learning trial
    (``rrd_path`` records it), next to the manual legs' trot. ``narrow`` adds sec. 6.4's narrow
    legal reachable space (:func:`bodies.locokit_leg.narrow_limits`) to the hard constraints."""
    limits = narrow_limits() if narrow else DEFAULT_LEG_LIMITS
    optimization = optimize_leg(rng=np.random.default_rng(seed), settings=settings,
                                limits=limits)
    start = evaluate_leg(optimization.start, limits=limits)
    best = evaluate_leg(optimization.best, limits=limits)
    manual_plan = quadruped_plan()
    optimized_plan = quadruped_plan(QuadrupedDesign(leg=optimization.best))
    windows = gait_budget.playback_windows
    walk = gait_trial(optimized_plan, seed=seed, budget=gait_budget, settings=gait,
                      rrd_path=rrd_path)
    return {
        "experiment": "legs",
        "seed": seed,
        "narrow": narrow,
        "iterations": settings.iterations,
        "manual": {"design_mm": vars(optimization.start), **_leg_terms(start)},
        "optimized": {"design_mm": vars(optimization.best), **_leg_terms(best)},
        "fitness_curve": list(optimization.curve),
        "manual_trot_cm_s": fixed_gait_velocity(manual_plan, DIAGONAL_TROT, windows=windows,
                                                settings=gait),
        "optimized_trot_cm_s": fixed_gait_velocity(optimized_plan, DIAGONAL_TROT,
                                                   windows=windows, settings=gait),
        "optimized_learning_cm_s": walk["learning_cm_s"],
        "optimized_playback_cm_s": walk["playback_cm_s"],
        "optimized_broken": walk["broken"],
        "optimized_falls": walk["falls"],
    }


def _leg_terms(evaluation: LegEvaluation) -> dict[str, float]:
    return {"fitness": evaluation.fitness, "area_mm2": evaluation.area_mm2,
            "step_mm": evaluation.step_mm, "total_length_mm": evaluation.total_length_mm}


__all__ = [
    "FAILURES",
    "GaitBudget",
    "failure_experiment",
    "fixed_gait_velocity",
    "gait_trial",
    "learning_experiment",
    "legs_experiment",
]
