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
alone, see :mod:`ecosystem.studies.hexapod.automaton`; the reports and their defaults are
:mod:`ecosystem.studies.hexapod.experiments`), from random tables or from the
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

from ecosystem.cli.arguments import positive_int, seed, worker_count
from ecosystem.cli.outputs import writable_output
from ecosystem.cli.progress import StderrProgress
from ecosystem.cli.workload import announce_work
from ecosystem.studies.hexapod.automaton import SHAPINGS, AutomatonSettings
from ecosystem.studies.hexapod.experiments import (
    AUTOMATON_STARTS,
    COOP_Q_EPISODES,
    WalkingGaSettings,
)

if TYPE_CHECKING:
    from ecosystem.studies.hexapod.walking import WalkingGaProgress


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
    automaton_generations, ga = AutomatonSettings().generations, WalkingGaSettings()
    sub = parser.add_subparsers(dest="experiment", required=True, metavar="EXPERIMENT")
    automaton = sub.add_parser("automaton", help="pure automaton experiment (sec. 4)")
    automaton.add_argument("--generations", type=positive_int, default=automaton_generations,
                           help=f"GA generations ({automaton_generations})")
    automaton.add_argument("--start", choices=AUTOMATON_STARTS, default=AUTOMATON_STARTS[0],
                           help="first generation: random tables (the paper) or the "
                                "phase-locking table and its mutants")
    automaton.add_argument("--shaping", choices=SHAPINGS, default=SHAPINGS[0],
                           help="ties in eq. 1 broken by the stepping credit (default) or not")
    tripod = sub.add_parser("tripod", help="the hand-designed tripod's trial")
    walking = sub.add_parser("ga", help="GA on the simulated hexapod (sec. 5)")
    walking.add_argument("--generations", type=positive_int, default=ga.generations,
                         help=f"generations ({ga.generations})")
    walking.add_argument("--population", type=positive_int, default=ga.population,
                         help=f"population ({ga.population})")
    walking.add_argument("--workers", metavar="K", type=worker_count, default=None,
                         help="worker processes for a generation's trials (all cores)")
    coop = sub.add_parser("coop-q", help="cooperative Q-learning on the hexapod (sec. 7)")
    coop.add_argument("--episodes", type=positive_int, default=COOP_Q_EPISODES,
                      help=f"episodes ({COOP_Q_EPISODES})")
    for p in (automaton, walking, coop):
        p.add_argument("--seed", type=seed, default=0, help="random seed (0)")
    for p in (walking, coop):
        p.add_argument("--rrd", type=Path, default=None, metavar="OUT",
                       help="record the best table's trial with its gait diagram")
    for p in (automaton, tripod, walking, coop):
        p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    from ecosystem.studies.hexapod.experiments import tripod_experiment

    rrd: Path | None = getattr(args, "rrd", None)
    if rrd is not None:
        writable_output(rrd, "--rrd")
    if args.experiment == "automaton":
        report = automaton(args.seed, generations=args.generations, start=args.start,
                           shaping=args.shaping)
    elif args.experiment == "tripod":
        report = tripod_experiment()
    elif args.experiment == "ga":
        settings = WalkingGaSettings(generations=args.generations, population=args.population)
        report = walking_ga(args.seed, settings, workers=args.workers, rrd=rrd)
    else:
        report = coop_q(args.seed, episodes=args.episodes, rrd=rrd)
    print_report(report, as_json=args.json)
    return 0


def print_report(report: dict[str, Any], *, as_json: bool) -> None:
    """One JSON object, or a line per number of the report (its lists left out)."""
    if as_json:
        print(json.dumps(report))
        return
    for key, value in report.items():
        if not isinstance(value, list):
            print(f"{key:<22} {value}")


def automaton(seed: int, *, generations: int, start: str, shaping: str) -> dict[str, Any]:
    """The automaton GA with a progress bar of its generations."""
    from ecosystem.studies.hexapod.experiments import automaton_experiment

    with StderrProgress(generations, head="automaton GA") as bar:
        return automaton_experiment(seed, generations=generations, start=start, shaping=shaping,
                                    progress=lambda g, best: bar.show(g, best=f"{best:.4f}"))


class _TrialsBar(StderrProgress):
    """The walking GA's trials simulated, and the longest travel so far."""

    def __init__(self) -> None:
        super().__init__(1, head="hexapod GA", count_label="trials")

    def update(self, event: WalkingGaProgress) -> None:
        self.progress.update(self.task, completed=event.trials_done, total=event.trials_total,
                             best=f"{event.best_m:.3f} m")


def walking_ga(seed: int, settings: WalkingGaSettings, *, workers: int | None,
               executor_kind: str = "local", scheduler: str | None = None,
               rrd: Path | None = None) -> dict[str, Any]:
    """The walking GA on the executor asked for (``executor_kind``, ``workers``, ``scheduler``, as
    :func:`~ecosystem.runs.executors.open_executor` takes them), with the work note and a
    progress bar of its trials; bad settings fail before any executor starts."""
    from ecosystem.runs.executors import open_executor
    from ecosystem.studies.hexapod.experiments import walking_ga_experiment
    from ecosystem.studies.hexapod.walking import (
        HexapodTrialSettings,
        walking_ga_learner,
        walking_ga_trials,
    )

    walking_ga_learner(seed, population=settings.population, keep=settings.keep,
                       mutation_rate=settings.mutation_rate)  # bad settings: exit now
    walk = HexapodTrialSettings()
    announce_work("hexapod ga", episodes=walking_ga_trials(settings.generations,
                                                           settings.population, settings.keep),
                  episode_s=walk.steps * walk.automaton_period_s, settle_s=walk.settle_s)
    with open_executor(executor_kind, workers=workers, scheduler=scheduler) as opened, \
            _TrialsBar() as bar:
        return walking_ga_experiment(seed, settings, executor=opened, progress=bar.update,
                                     rrd_path=rrd)


def coop_q(seed: int, *, episodes: int, learner_options: dict[str, Any] | None = None,
           rrd: Path | None = None) -> dict[str, Any]:
    """Cooperative Q-learning with a progress bar of its windows."""
    from ecosystem.studies.hexapod.experiments import coop_q_experiment

    options = learner_options or {}
    total = episodes * (int(options.get("episode_steps", 10)) + 1)
    with StderrProgress(total, head="coop-q") as bar:
        return coop_q_experiment(seed, episodes=episodes, learner_options=options,
                                 on_window=lambda w: bar.show(w.index + 1), rrd_path=rrd)


__all__ = ["add_arguments", "automaton", "coop_q", "print_report", "run", "walking_ga"]
