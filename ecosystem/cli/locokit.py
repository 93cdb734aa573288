"""``tol locokit``: the LocoKit quadruped experiments of paper 000.

    tol locokit learn   [--trials 5] [--iterations 100] [--playback-windows 6] [--seed 0]
                        [--boom] [--spsa-a A] [--workers K] [--rrd OUT] [--json]
    tol locokit failure [--which hind-leg|knees|both] [--trials 5] [--iterations 100]
                        [--failure-iterations 50] [--seed 0] [--boom] [--spsa-a A]
                        [--workers K] [--rrd OUT] [--json]
    tol locokit legs    [--narrow] [--leg-iterations 200] [--iterations 100] [--seed 0]
                        [--boom] [--spsa-a A] [--workers K] [--rrd OUT] [--json]
    tol locokit leg-extremes [--leg-iterations 100] [--seed 0] [--json]

``learn``: online gait learning against the fixed gaits (Table 1): velocities in cm/s of the
all-zero start, the paper's trot vector, our diagonal trot, and per trial the learning and
playback velocity. ``failure``: velocity before a failure, after it without and with learning
(sec. 6.2). ``legs``: SPSA on the six stick lengths (eq. 8 before/after) and the optimized
legs walking in PyBullet (sec. 6.3-6.4). ``leg-extremes``: A_max, S_max, L_min of eq. 8 by
separate optimizations. ``--boom`` mounts the robot on paper 000's boom (sec. 5.1: 665 g of lift,
no sideways motion or yaw, no falls; reward = distance along the circle); ``--spsa-a`` sets
SPSA's gain a (0.0006). ``--rrd OUT`` writes a Rerun recording of the (first) robot's life while
it learns. ``--json`` prints one JSON object instead of the table.

The robot lives of an experiment (fixed gaits, learning trials, failure lives) are independent,
each with its own seed: ``--workers K`` runs them on K worker processes (default: all cores;
1 runs them in this process) with the same results for any K. A progress bar on stderr counts
the reward windows (and leg-optimization iterations) as they are simulated.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from ecosystem.cli.arguments import positive_float, positive_int, seed, worker_count
from ecosystem.cli.outputs import writable_output
from ecosystem.cli.progress import StderrProgress
from ecosystem.cli.workload import announce_work


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
    from ecosystem.studies.locokit.experiments import EXTREMES_SPSA, TRIALS, GaitBudget
    from ecosystem.studies.locokit.legs import DEFAULT_LEG_SPSA
    from ecosystem.studies.locokit.robot import DEFAULT_GAIT_SETTINGS

    budget, spsa_a = GaitBudget(), DEFAULT_GAIT_SETTINGS.spsa_a
    sub = parser.add_subparsers(dest="experiment", required=True, metavar="EXPERIMENT")
    learn = sub.add_parser("learn", help="online gait learning vs the trot (Table 1)")
    learn.add_argument("--trials", type=positive_int, default=TRIALS,
                       help=f"learning trials ({TRIALS})")
    failure = sub.add_parser("failure", help="actuator failures (sec. 6.2)")
    failure.add_argument("--trials", type=positive_int, default=TRIALS,
                         help=f"robot lives per failure ({TRIALS})")
    failure.add_argument("--which", choices=("hind-leg", "knees", "both"), default="both",
                         help="which actuators stop (both: one run each)")
    failure.add_argument("--failure-iterations", type=positive_int,
                         default=budget.failure_iterations,
                         help=f"SPSA iterations after the failure ({budget.failure_iterations})")
    legs = sub.add_parser("legs", help="leg-design optimization (sec. 6.3)")
    legs.add_argument("--narrow", action="store_true",
                      help="add sec. 6.4's narrow legal reachable space to the constraints")
    extremes = sub.add_parser("leg-extremes", help="A_max, S_max, L_min of eq. 8")
    for name, p in (("learn", learn), ("failure", failure), ("legs", legs)):
        p.add_argument("--iterations", type=positive_int, default=budget.iterations,
                       help=f"SPSA iterations of online learning ({budget.iterations}, two "
                       f"{DEFAULT_GAIT_SETTINGS.window_s:.2f} s windows each)")
        p.add_argument("--playback-windows", type=positive_int, default=budget.playback_windows,
                       help=f"reward windows of a playback ({budget.playback_windows})")
        p.add_argument("--rrd", default=None, metavar="OUT",
                       help=f"write a Rerun recording of the robot's life ({name})")
        p.add_argument("--workers", metavar="K", type=worker_count, default=None,
                       help="worker processes for the independent robot lives (all cores)")
        p.add_argument("--boom", action="store_true",
                       help="mount the robot on the paper's boom (665 g lift, no sideways "
                            "motion or yaw, radius 1.5 m)")
        p.add_argument("--spsa-a", type=positive_float, default=spsa_a, metavar="A",
                       help=f"SPSA gain a in unit-box coordinates ({spsa_a:g}; the paper's "
                       "0.0015)")
    for p in (legs, extremes):
        p.add_argument("--leg-iterations", type=positive_int, default=None,
                       help="SPSA iterations on the leg lengths (legs "
                       f"{DEFAULT_LEG_SPSA.iterations}, extremes {EXTREMES_SPSA.iterations})")
    for p in (learn, failure, legs, extremes):
        p.add_argument("--seed", type=seed, default=0, help="random seed (0)")
        p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    from ecosystem.studies.locokit.robot import DEFAULT_GAIT_SETTINGS

    if getattr(args, "rrd", None):
        writable_output(Path(args.rrd), "--rrd")
    announce_work("locokit", episodes=_windows(args), episode_s=DEFAULT_GAIT_SETTINGS.window_s,
                  settle_s=0.0)
    result = _experiment(args)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(format_table(result))
    return 0


class _StepsBar(StderrProgress):
    """Reward windows (and leg iterations) simulated, of all the experiment's lives."""

    def __init__(self, experiment: str) -> None:
        super().__init__(1, head=f"locokit {experiment}", count_label="steps")

    def update(self, done: int, total: int) -> None:
        self.progress.update(self.task, completed=done, total=total)


def _experiment(args: argparse.Namespace) -> dict[str, Any]:
    from bodies.locokit import quadruped_plan
    from ecosystem.runs.executors import open_executor
    from ecosystem.studies.locokit import experiments as lk
    from ecosystem.studies.locokit.legs import DEFAULT_LEG_SPSA, LegSpsaSettings
    from ecosystem.studies.locokit.robot import GaitSettings, on_boom

    with _StepsBar(args.experiment) as bar:
        if args.experiment == "leg-extremes":
            settings = LegSpsaSettings(iterations=args.leg_iterations
                                       or lk.EXTREMES_SPSA.iterations)
            return lk.leg_extremes_experiment(seed=args.seed, settings=settings,
                                              progress=bar.update)
        budget = lk.GaitBudget(
            iterations=args.iterations, playback_windows=args.playback_windows,
            failure_iterations=getattr(args, "failure_iterations",
                                       lk.GaitBudget().failure_iterations),
        )
        gait = GaitSettings(spsa_a=args.spsa_a)
        if args.boom:
            gait = on_boom(gait)
        with open_executor("local", workers=args.workers) as executor:
            if args.experiment == "learn":
                return lk.learning_experiment(
                    quadruped_plan(), trials=args.trials, seed=args.seed, budget=budget,
                    settings=gait, rrd_path=args.rrd, executor=executor, progress=bar.update)
            if args.experiment == "failure":
                which = tuple(lk.FAILURES) if args.which == "both" else (args.which,)
                return lk.failure_experiment(
                    quadruped_plan(), which, trials=args.trials, seed=args.seed, budget=budget,
                    settings=gait, rrd_path=args.rrd, executor=executor, progress=bar.update)
            legs = LegSpsaSettings(iterations=args.leg_iterations or DEFAULT_LEG_SPSA.iterations)
            return lk.legs_experiment(seed=args.seed, settings=legs, gait_budget=budget,
                                      gait=gait, rrd_path=args.rrd, narrow=args.narrow,
                                      executor=executor, progress=bar.update)


def _windows(args: argparse.Namespace) -> int:
    """About how many reward windows the experiment simulates (for the work estimate)."""
    iterations = getattr(args, "iterations", 0) or 0
    per_run = 2 * (iterations + getattr(args, "failure_iterations", 0)) + getattr(
        args, "playback_windows", 0
    )
    legs = getattr(args, "leg_iterations", None) or 0
    return getattr(args, "trials", 1) * per_run + legs


def _spread(values: dict[str, float]) -> str:
    """``median [q1, q3]`` of :func:`ecosystem.studies.locokit.experiments.spread`."""
    return f"{values['median']:5.2f} [{values['q1']:5.2f}, {values['q3']:5.2f}]"


def _mount(result: dict[str, Any]) -> str:
    boom = result.get("boom")
    if boom is None:
        return "free robot"
    return f"on the boom ({boom['lift_kg']:g} kg lift, radius {boom['radius_m']:g} m)"


def format_table(result: dict[str, Any]) -> str:
    kind = result["experiment"]
    if kind == "learn":
        lines = [
            f"reward window T = {result['window_s']:.2f} s, {result['iterations']} SPSA "
            f"iterations per trial, a = {result['spsa_a']:g}, {_mount(result)} "
            "(velocities in cm/s)",
            f"all-zero start     {result['zero_start_cm_s']:6.2f}",
            f"paper trot vector  {result['paper_trot_cm_s']:6.2f}",
            f"diagonal trot      {result['diagonal_trot_cm_s']:6.2f}",
            "trial  seed  learning  playback",
        ]
        for i, trial in enumerate(result["trials"], start=1):
            lines.append(f"{i:5d}  {trial['seed']:4d}  {trial['learning_cm_s']:8.2f}  "
                         f"{trial['playback_cm_s']:8.2f}")
        lines.append(f"mean         {result['mean_learning_cm_s']:8.2f}  "
                     f"{result['mean_playback_cm_s']:8.2f}")
        lines.append(f"median [IQR] learning {_spread(result['learning'])}, "
                     f"playback {_spread(result['playback'])}")
        lines.append(f"learning cost {100 * result['learning_cost']:.1f} %, median playback / "
                     f"diagonal trot {result['playback_over_trot']:.2f}")
        return "\n".join(lines)
    if kind == "failure":
        lines = [f"median [IQR] over the trials (cm/s), a = {result['spsa_a']:g}, "
                 f"{_mount(result)}",
                 "failure   trials  learning           before             after(no learning)"
                 "  after(learning)    after(playback)    recovered"]
        for r in result["runs"]:
            n = r["before_cm_s"]["n"]
            lines.append(f"{r['failure']:8s}  {n:6d}  {_spread(r['learning_cm_s'])}  "
                         f"{_spread(r['before_cm_s'])}  "
                         f"{_spread(r['after_without_learning_cm_s'])}  "
                         f"{_spread(r['after_learning_cm_s'])}  "
                         f"{_spread(r['after_learned_playback_cm_s'])}  {r['recovered']}/{n}")
        return "\n".join(lines)
    if kind == "legs":
        rows = []
        for name in ("manual", "optimized"):
            leg = result[name]
            rows.append(f"{name:9s} fitness {leg['fitness']:.3f}  A {leg['area_mm2']:7.0f} mm2  "
                        f"S {leg['step_mm']:5.1f} mm  L {leg['total_length_mm']:5.1f} mm")
        rows.append(f"trot: manual legs {result['manual_trot_cm_s']:.2f} cm/s, optimized legs "
                    f"{result['optimized_trot_cm_s']:.2f} cm/s")
        rows.append(f"optimized legs learning {result['optimized_learning_cm_s']:.2f} cm/s, "
                    f"playback {result['optimized_playback_cm_s']:.2f} cm/s")
        return "\n".join(rows)
    return "\n".join(f"{key:14s} {value:.1f}" for key, value in result.items()
                     if key != "experiment")
