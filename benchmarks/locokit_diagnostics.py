"""Why the LocoKit quadruped's learned gaits fell short of the trot: the diagnostic experiments.

    python benchmarks/locokit_diagnostics.py [--out benchmarks/results/locokit_diagnostics.json]
    python benchmarks/locokit_diagnostics.py --boom [--out .../locokit_diagnostics_boom.json]

Three small experiments (seeds fixed, deterministic; about 3 CPU minutes):

1. **Hidden servo state.** Learn 50 iterations from all zeros (seed 0) with the earlier set-up
   (unwrapped crank setpoints, phase shifts clipped at +-pi, a = 0.0015), then play SPSA's theta
   back on the robot that learned it and on a fresh robot; report both velocities and every
   crank's mean tracking error (target - angle) on the learning robot. A crank a whole turn
   behind its unwrapped target runs at its torque limit to make the turn up: the gait then
   depends on a state the phase shifts do not describe.
2. **The landscape at the trot.** Four random +-9 degree SPSA pairs around the diagonal trot,
   each measured twice in a row on one robot: the repeat shows how much of ``y+ - y-`` is
   noise and how much is the landscape, and the typical ``|y+ - y-|`` in simulated cm/s (the
   paper set its gain a = 0.0015 for a typical difference of 1 cm/s).
3. **Can SPSA hold the trot?** 60 iterations of SPSA started at the trot with the paper's
   a = 0.0015 and with a = 0.0006 (the paper's 10.8 degrees per *typical* difference, scaled to
   ours): the learning velocity per fifth of the run and the final playback.

``--boom`` runs 2 and 3 with the robot on paper 000's boom (``ecosystem.sim.boom``), whose
lift and guide change the velocity-difference scale that the gain a is set against; 1 concerns
the servo set-up, not the mount, and is skipped. It adds

4. **Does learning keep what it found?** One learning trial from all zeros on the boom (seed 3,
   100 iterations, a = 0.0006): the mean reward per tenth of learning, then the final theta
   played back on the robot that learned it and on a fresh robot.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from bodies.locokit import quadruped_plan
from ecosystem.studies.locokit.robot import (
    DEFAULT_GAIT_SETTINGS,
    DIAGONAL_TROT,
    ZERO_GAIT,
    GaitSettings,
    OnlineRobot,
    learn_online,
    on_boom,
    spsa_for,
)

PLAN = quadruped_plan()
EARLIER = replace(GaitSettings(), setpoint="unwrapped", wrap_phases=False, spsa_a=0.0015)
"""The set-up before the servo and SPSA fixes."""


def hidden_servo_state(iterations: int = 50, seed: int = 0) -> dict[str, Any]:
    with OnlineRobot(PLAN, EARLIER) as robot:
        learner = spsa_for(robot, np.asarray(ZERO_GAIT), np.random.default_rng(seed))
        theta = learn_online(robot, learner, iterations).final_theta
        robot.controller.retune(theta)
        outcome = robot.simulation.run(robot.controller, EARLIER.window_s)
        error = outcome.joint_targets_rad - outcome.joint_angles_rad
        same = [robot.window(theta) for _ in range(3)]
    with OnlineRobot(PLAN, EARLIER, initial_phases=tuple(theta)) as fresh:
        fresh.window(theta)
        new = [fresh.window(theta) for _ in range(3)]
    return {
        "theta_rad": theta.tolist(),
        "learning_robot_playback_cm_s": float(np.mean(same)),
        "fresh_robot_playback_cm_s": float(np.mean(new)),
        "learning_robot_mean_tracking_error_rad": error[10:].mean(axis=0).round(2).tolist(),
    }


def trot_landscape(pairs: int = 4, seed: int = 3,
                   settings: GaitSettings = DEFAULT_GAIT_SETTINGS) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    trot = np.asarray(DIAGONAL_TROT)
    rows = []
    with OnlineRobot(PLAN, settings, initial_phases=DIAGONAL_TROT) as robot:
        robot.window(trot)
        for _ in range(pairs):
            delta = np.radians(9.0) * (rng.integers(0, 2, 8) * 2.0 - 1.0)
            first = [robot.window(trot + delta), robot.window(trot - delta)]
            again = [robot.window(trot + delta), robot.window(trot - delta)]
            rows.append({"first": first, "repeat": again})
    differences = [abs(r["first"][0] - r["first"][1]) for r in rows]
    repeat_gaps = [abs(a - b) for r in rows for a, b in zip(r["first"], r["repeat"],
                                                          strict=True)]
    return {"pairs_cm_s": rows, "median_abs_difference_cm_s": float(np.median(differences)),
            "median_repeat_gap_cm_s": float(np.median(repeat_gaps))}


def spsa_from_trot(a: float, iterations: int = 60, seed: int = 0,
                   base: GaitSettings = DEFAULT_GAIT_SETTINGS) -> dict[str, Any]:
    settings = replace(base, spsa_a=a)
    with OnlineRobot(PLAN, settings, initial_phases=DIAGONAL_TROT) as robot:
        robot.window(np.asarray(DIAGONAL_TROT))
        learner = spsa_for(robot, np.asarray(DIAGONAL_TROT), np.random.default_rng(seed))
        trace = learn_online(robot, learner, iterations)
        theta = trace.final_theta
        robot.window(theta)
        playback = robot.velocity(theta, 3)
    rewards = np.asarray(trace.rewards_cm_s)
    return {"a": a, "learning_by_fifth_cm_s": rewards.reshape(5, -1).mean(axis=1).round(2).tolist(),
            "playback_cm_s": playback, "falls": robot.falls}


def learned_gait_replay(seed: int = 3, iterations: int = 100,
                        settings: GaitSettings = DEFAULT_GAIT_SETTINGS) -> dict[str, Any]:
    with OnlineRobot(PLAN, settings) as robot:
        learner = spsa_for(robot, np.asarray(ZERO_GAIT), np.random.default_rng(seed))
        trace = learn_online(robot, learner, iterations)
        theta = trace.final_theta
        robot.window(theta)
        same = robot.velocity(theta, 6)
    with OnlineRobot(PLAN, settings, initial_phases=tuple(theta)) as fresh:
        fresh.window(theta)
        new = fresh.velocity(theta, 6)
    rewards = np.asarray(trace.rewards_cm_s)
    return {"seed": seed, "a": settings.spsa_a, "theta_rad": theta.round(3).tolist(),
            "learning_by_tenth_cm_s": rewards.reshape(10, -1).mean(axis=1).round(2).tolist(),
            "learning_robot_playback_cm_s": same, "fresh_robot_playback_cm_s": new}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=None,
                        help="JSON file (benchmarks/results/locokit_diagnostics[_boom].json)")
    parser.add_argument("--boom", action="store_true", help="the robot on the paper's boom")
    args = parser.parse_args()
    if args.boom:
        results: dict[str, Any] = {
            "boom": True,
            "trot_landscape": trot_landscape(settings=on_boom()),
            "spsa_from_trot": [spsa_from_trot(a, base=on_boom()) for a in (0.0015, 0.0006)],
            "learned_gait_replay": learned_gait_replay(settings=on_boom()),
        }
    else:
        results = {
            "hidden_servo_state": hidden_servo_state(),
            "trot_landscape": trot_landscape(),
            "spsa_from_trot": [spsa_from_trot(0.0015), spsa_from_trot(0.0006)],
        }
    default = "locokit_diagnostics_boom.json" if args.boom else "locokit_diagnostics.json"
    args.out = args.out or Path("benchmarks/results") / default
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=2))
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
