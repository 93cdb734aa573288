"""``tol hexapod``: the hexapod experiments of paper 002 (Barfoot, Earon, D'Eleuterio 2006).

    tol hexapod automaton [--seed 0] [--generations 150] [--start random|phase-locking]
                          [--shaping stepping|none] [--json]
    tol hexapod tripod    [--json]
    tol hexapod ga        [--seed 0] [--generations 23] [--population 50] [--workers K]
                          [--rrd OUT] [--json]
    tol hexapod coop-q    [--seed 0] [--episodes 300] [--rrd OUT] [--json]

``automaton``: the pure automaton experiment (sec. 4): the GA (P 50, K 15, pm 0.005) on the
fraction of the 4096 initial configurations that reach the tripod within 50 steps
(``tripod_fitness``, eq. 1; ties broken by the stepping credit, ``--shaping none``: eq. 1
alone, see :mod:`ecosystem.studies.hexapod.automaton`), from random tables or from the
hand-designed phase-locking table (``--start phase-locking``). ``tripod``:
the hand-designed tripod's forward travel in a 30-step trial. ``ga``: the GA on the simulated
hexapod (sec. 5; P 50, K 15, pm 0.05, 30-step trials; ``--workers K`` runs each generation's
trials on K worker processes, default all cores, 1 in this process, with the same result for
any K; a progress bar on stderr counts the trials). ``coop-q``: cooperative Q-learning on it
(sec. 7; 300 episodes of 10 steps). ``--json``: the numbers, ``curve`` (the GA's best
distance per generation; coop-Q's odometer per learning step, m) and ``best_table`` (the best
or the learned table, a list usable as ``tol simulate hexapod --brain ca --params``).
``--rrd OUT`` records the best (learned) table's trial with its gait diagram.
``tol learn hexapod --brain ca --learner ga|coop-q`` runs the last two.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ecosystem.cli.arguments import positive_int, seed, worker_count
from ecosystem.cli.outputs import writable_output
from ecosystem.cli.progress import StderrProgress
from ecosystem.cli.workload import announce_work

if TYPE_CHECKING:
    from ecosystem.studies.hexapod.walking import WalkingGaProgress


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="experiment", required=True, metavar="EXPERIMENT")
    automaton = sub.add_parser("automaton", help="pure automaton experiment (sec. 4)")
    automaton.add_argument("--generations", type=positive_int, default=150,
                           help="GA generations (150)")
    automaton.add_argument("--start", choices=("random", "phase-locking"), default="random",
                           help="first generation: random tables (the paper) or the "
                                "phase-locking table and its mutants")
    automaton.add_argument("--shaping", choices=("stepping", "none"), default="stepping",
                           help="ties in eq. 1 broken by the stepping credit (default) or not")
    tripod = sub.add_parser("tripod", help="the hand-designed tripod's trial")
    ga = sub.add_parser("ga", help="GA on the simulated hexapod (sec. 5)")
    ga.add_argument("--generations", type=positive_int, default=23, help="generations (23)")
    ga.add_argument("--population", type=positive_int, default=50, help="population (50)")
    ga.add_argument("--workers", metavar="K", type=worker_count, default=None,
                    help="worker processes for a generation's trials (all cores)")
    ga.set_defaults(executor="local", scheduler=None)  # tol learn --learner ga sets them
    coop = sub.add_parser("coop-q", help="cooperative Q-learning on the hexapod (sec. 7)")
    coop.add_argument("--episodes", type=positive_int, default=300, help="episodes (300)")
    for p in (automaton, ga, coop):
        p.add_argument("--seed", type=seed, default=0, help="random seed (0)")
    for p in (ga, coop):
        p.add_argument("--rrd", type=Path, default=None, metavar="OUT",
                       help="record the best table's trial with its gait diagram")
    for p in (automaton, tripod, ga, coop):
        p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    if getattr(args, "rrd", None) is not None:
        writable_output(args.rrd, "--rrd")
    experiment = {"automaton": automaton, "tripod": tripod, "ga": walking_ga,
                  "coop-q": coop_q}[args.experiment]
    report = experiment(args)
    if args.json:
        print(json.dumps(report))
    else:
        for key, value in report.items():
            if not isinstance(value, list):
                print(f"{key:<22} {value}")
    return 0


def automaton(args: argparse.Namespace) -> dict[str, Any]:
    from brains.ca_tables import phase_locking_table
    from ecosystem.studies.hexapod.automaton import AutomatonSettings, evolve_tripod

    start = tuple(int(v) for v in phase_locking_table()) if args.start != "random" else ()
    settings = AutomatonSettings(generations=args.generations, start_table=start,
                                 shaping=args.shaping)
    with StderrProgress(settings.generations, head="automaton GA") as bar:
        result = evolve_tripod(settings, args.seed,
                               progress=lambda g, best: bar.show(g, best=f"{best:.4f}"))
    return {"experiment": "automaton", "seed": args.seed, "start": args.start,
            "shaping": args.shaping, "tripod_fitness": result.best_fitness,
            "generation_reached": result.generation_reached,
            "first_tripod_generation": result.first_tripod_generation,
            "evaluations": result.evaluations,
            "wall_s": round(result.wall_s, 3), "best_per_generation": result.best_per_generation,
            "mean_per_generation": result.mean_per_generation,
            "best_table": [int(v) for v in result.best_table]}


def tripod(args: argparse.Namespace) -> dict[str, Any]:
    from bodies.library import reference_plan
    from brains.ca_tables import always_advance_table
    from ecosystem.studies.hexapod.walking import HexapodTrialSettings, trial_distance

    settings = HexapodTrialSettings()
    distance = trial_distance(reference_plan("hexapod"), always_advance_table(), settings)
    return {"experiment": "tripod", "distance_m": distance, "steps": settings.steps,
            "per_step_m": distance / settings.steps,
            "automaton_period_s": settings.automaton_period_s}


class _TrialsBar(StderrProgress):
    """The walking GA's trials simulated, and the longest travel so far."""

    def __init__(self) -> None:
        super().__init__(1, head="hexapod GA", count_label="trials")

    def update(self, event: WalkingGaProgress) -> None:
        self.progress.update(self.task, completed=event.trials_done, total=event.trials_total,
                             best=f"{event.best_m:.3f} m")


def walking_ga(args: argparse.Namespace, **options: Any) -> dict[str, Any]:
    from bodies.library import reference_plan
    from ecosystem.runs.executors import open_executor
    from ecosystem.studies.hexapod.walking import (
        HexapodTrialSettings,
        evolve_walking,
        is_tripod_table,
        walking_ga_learner,
        walking_ga_trials,
    )

    plan, settings = reference_plan("hexapod"), HexapodTrialSettings()
    walking_ga_learner(args.seed, population=args.population, **options)  # bad options: exit now
    keep = int(options.get("keep", 15))
    announce_work("hexapod ga", episodes=walking_ga_trials(args.generations, args.population, keep),
                  episode_s=settings.steps * settings.automaton_period_s,
                  settle_s=settings.settle_s)
    executor_context = open_executor(args.executor, workers=args.workers,
                                     scheduler=args.scheduler)
    with executor_context as executor, _TrialsBar() as bar:
        result = evolve_walking(plan, settings, args.seed, generations=args.generations,
                                population=args.population, executor=executor,
                                progress=bar.update, **options)
    if args.rrd is not None:
        _record(args.rrd, result.best_table, {"best_m": result.best_per_generation,
                                              "mean_m": result.mean_per_generation})
    return {"experiment": "ga", "seed": args.seed, "best_distance_m": result.best_distance_m,
            "best_is_tripod": is_tripod_table(result.best_table, settings),
            "evaluations": result.evaluations, "simulated_s": result.simulated_s,
            "wall_s": round(result.wall_s, 3), "curve": result.best_per_generation,
            "best_per_generation": result.best_per_generation,
            "mean_per_generation": result.mean_per_generation,
            "best_table": [int(v) for v in result.best_table]}


def coop_q(args: argparse.Namespace, **options: Any) -> dict[str, Any]:
    from bodies.library import reference_plan
    from ecosystem.studies.hexapod.walking import (
        HexapodTrialSettings,
        is_tripod_table,
        learn_coop_q,
        trial_distance,
    )

    plan, settings = reference_plan("hexapod"), HexapodTrialSettings()
    options = {"episodes": args.episodes, **options}
    total = int(options["episodes"]) * (int(options.get("episode_steps", 10)) + 1)
    with StderrProgress(total, head="coop-q") as bar:
        result = learn_coop_q(plan, settings, args.seed,
                              on_window=lambda w: bar.show(w.index + 1), **options)
    odometer = result.odometer_m
    steps = np.arange(1, len(odometer) + 1)
    slope = _cubic_slope(steps, odometer)
    if args.rrd is not None:
        _record(args.rrd, result.learned_table, {"odometer_m": list(odometer)})
    return {"experiment": "coop-q", "seed": args.seed, "odometer_m": float(odometer[-1]),
            "final_slope_m_per_step": float(slope[-1]),
            "learned_distance_m": trial_distance(plan, result.learned_table, settings),
            "learned_is_tripod": is_tripod_table(result.learned_table, settings),
            "windows": result.windows, "simulated_s": result.simulated_s,
            "wall_s": round(result.wall_s, 3), "curve": [float(v) for v in odometer],
            "slope_m_per_step": [float(v) for v in slope],
            "configurations": result.configurations.tolist(),
            "best_table": [int(v) for v in result.learned_table]}


def _cubic_slope(steps: np.ndarray, odometer: np.ndarray) -> np.ndarray:
    """The derivative of a cubic fitted to the odometer (paper Fig. 6, middle), m per step
    (a lower degree for fewer than 4 steps)."""
    from numpy.polynomial import Polynomial

    fit = Polynomial.fit(steps, odometer, deg=min(3, len(steps) - 1))
    return np.asarray(fit.deriv()(steps), dtype=float)


def _record(path: Path, table: np.ndarray, curves: dict[str, list[float]]) -> None:
    from bodies.library import reference_plan
    from ecosystem.studies.hexapod.recording import record_trial
    from ecosystem.studies.hexapod.walking import HexapodTrialSettings

    record_trial(path, reference_plan("hexapod"), HexapodTrialSettings(), table, curves)


def learn_command(args: argparse.Namespace, options: dict[str, Any]) -> int:
    """``tol learn hexapod --brain ca --learner ga|coop-q``: the walking GA or coop-Q."""
    from ecosystem.cli.errors import UserError

    if args.body != "hexapod":
        raise UserError(f"brain 'ca' drives the hexapod, not {args.body!r}")
    if args.learner not in ("ga", "coop-q"):
        raise UserError(f"brain 'ca' learns with ga or coop-q, not {args.learner!r}")
    if args.rrd is not None:
        writable_output(args.rrd, "--rrd")
    namespace = argparse.Namespace(seed=args.seed, rrd=args.rrd, json=args.json,
                                   workers=args.workers, executor=args.executor,
                                   scheduler=args.scheduler)
    if args.learner == "ga":
        namespace.generations = int(options.pop("generations", 23))
        namespace.population = int(options.pop("population", 50))
        report = walking_ga(namespace, **options)
    else:
        namespace.episodes = int(options.pop("episodes", 300))
        report = coop_q(namespace, **options)
    print(json.dumps(report) if args.json else
          "\n".join(f"{k:<22} {v}" for k, v in report.items() if not isinstance(v, list)))
    return 0


__all__ = ["add_arguments", "learn_command", "run"]
