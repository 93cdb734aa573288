"""``tol learn``: let one body learn to walk (infancy) with one brain and one learner.

    tol learn BODY --brain B --learner L --evaluations N --seconds T --seed S
              [--workers K] [--executor local|dask] [--scheduler ADDR]
              [--x0 FILE] [--option KEY=VALUE ...] [--fitness speed|walk] [--rrd OUT] [--json]

BODY is a reference body name (``tol bodies``) or a body genome JSON file. A progress bar
(evaluations, best fitness, ETA) goes to stderr; stdout gets a summary, or with ``--json`` one
JSON object: body, brain, learner, seed, evaluations, seconds, initial_fitness, best_fitness, curve
(every evaluation's fitness in order), wall_s, best_parameters and the best episode's summary.
``--rrd OUT`` writes a Rerun recording of the learning curve and the best individual's episode
(re-simulated deterministically). ``--x0 FILE`` is a JSON list of initial parameters (or the
output of ``tol learn --json``: its ``best_parameters``); ``--option`` passes a learner option
(the value is read as JSON when it parses, else as a string).

With ``--brain ca`` (the hexapod's lookup tables, paper 002) the learner is ``ga`` or
``coop-q`` and the run is ``tol hexapod ga`` / ``tol hexapod coop-q`` (``--option`` sets
generations, population, mutation_rate, keep; episodes, episode_steps, gamma, explore_start,
explore_end); ``--evaluations`` and ``--seconds`` do not apply (trials are 30 automaton steps).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ecosystem.cli.arguments import (
    add_fitness_argument,
    episode_seconds,
    positive_int,
    seed,
    worker_count,
)
from ecosystem.cli.bodies import resolve_body
from ecosystem.cli.errors import UserError
from ecosystem.cli.outputs import writable_output
from ecosystem.cli.parameters import check_json_depth, check_within_bounds, read_parameter_vector
from ecosystem.cli.progress import StderrProgress
from ecosystem.cli.workload import announce_work

if TYPE_CHECKING:
    from bodies.plan import BodyPlan
    from brains.base import Brain
    from ecosystem.life.batch_evaluator import LearningProgress
    from ecosystem.life.learner_setup import InfancySetup
    from ecosystem.life.learning import LearningResult
    from ecosystem.sim.episode import EpisodeSettings
    from ecosystem.studies.hexapod.experiments import WalkingGaSettings

DEFAULT_BRAIN = "cpg"
DEFAULT_LEARNER = "cmaes"


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
    parser.add_argument("body", metavar="BODY", help="reference body name or body genome JSON file")
    parser.add_argument(
        "--brain", metavar="B", default=DEFAULT_BRAIN, help=f"brain ({DEFAULT_BRAIN})"
    )
    parser.add_argument(
        "--learner", metavar="L", default=DEFAULT_LEARNER, help=f"learner ({DEFAULT_LEARNER})"
    )
    parser.add_argument(
        "--evaluations", metavar="N", type=positive_int, default=100, help="episode budget (100)"
    )
    parser.add_argument(
        "--seconds", metavar="T", type=episode_seconds, default=30.0,
        help="episode length in s, (0, 3600] (30)"
    )
    parser.add_argument("--seed", metavar="S", type=seed, default=0, help="root random seed (0)")
    parser.add_argument(
        "--workers", metavar="K", type=worker_count, default=None,
        help="worker processes (all cores)",
    )
    parser.add_argument(
        "--executor", metavar="KIND", default="local", help="local (default) or dask"
    )
    parser.add_argument(
        "--scheduler", metavar="ADDR", default=None, help="Dask scheduler address (tcp://...)"
    )
    parser.add_argument(
        "--x0", metavar="FILE", type=Path, default=None, help="JSON file of initial parameters"
    )
    parser.add_argument(
        "--option",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="learner option (repeatable); VALUE is JSON or a string",
    )
    add_fitness_argument(parser)
    parser.add_argument(
        "--rrd", metavar="OUT", type=Path, default=None, help="write a Rerun recording here"
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")


def run(args: argparse.Namespace) -> int:
    from ecosystem.life.infancy import learn
    from ecosystem.life.learning import check_budget
    from ecosystem.runs.executors import open_executor

    if args.brain == "ca":  # the hexapod's automata learn by their own study's loops
        return _learn_hexapod_table(args, parse_options(args.option))
    check_budget(args.evaluations)
    if args.rrd is not None:
        writable_output(args.rrd, "--rrd")
    announce_work("learn", episodes=args.evaluations, episode_s=args.seconds)
    plan, setup, episode = _learning_setup(args)  # bad input fails before any executor exists
    executor_context = open_executor(args.executor, workers=args.workers, scheduler=args.scheduler)
    with executor_context as executor, _ProgressBar(args.evaluations) as bar:
        result = learn(
            plan,
            setup.brain,
            setup.learner,
            evaluations=args.evaluations,
            episode=episode,
            executor=executor,
            progress=bar.update,
            initial=setup.initial,
        )
    report = learning_report(args, result, setup.brain)
    if args.json:
        print(json.dumps(report), flush=True)
    else:
        _print_summary(report)
    if args.rrd is not None:  # after the result is out: a failing recording never loses it
        try:
            _record(args.rrd, plan, setup.brain, result, episode)
        except (OSError, RuntimeError) as error:
            raise UserError(f"--rrd {args.rrd}: cannot write the recording ({error})") from None
    return 0


def _learn_hexapod_table(args: argparse.Namespace, options: dict[str, Any]) -> int:
    """``--brain ca``: the walking GA or cooperative Q-learning of paper 002
    (:mod:`ecosystem.studies.hexapod.experiments`), with the learner options of ``--option``."""
    from ecosystem.cli.hexapod import coop_q, print_report, walking_ga
    from ecosystem.studies.hexapod.experiments import COOP_Q_EPISODES

    if args.body != "hexapod":
        raise UserError(f"brain 'ca' drives the hexapod, not {args.body!r}")
    if args.learner not in ("ga", "coop-q"):
        raise UserError(f"brain 'ca' learns with ga or coop-q, not {args.learner!r}")
    if args.rrd is not None:
        writable_output(args.rrd, "--rrd")
    if args.learner == "ga":
        report = walking_ga(args.seed, walking_ga_settings(options), workers=args.workers,
                            executor_kind=args.executor, scheduler=args.scheduler,
                            rrd=args.rrd)
    else:
        episodes = int(options.pop("episodes", COOP_Q_EPISODES))
        report = coop_q(args.seed, episodes=episodes, learner_options=options, rrd=args.rrd)
    print_report(report, as_json=args.json)
    return 0


def walking_ga_settings(options: dict[str, Any]) -> WalkingGaSettings:
    """The walking GA's settings from ``--option`` values (the study's defaults for the others);
    UserError naming an option it does not take."""
    from dataclasses import fields

    from ecosystem.studies.hexapod.experiments import WalkingGaSettings

    names = [field.name for field in fields(WalkingGaSettings)]
    unknown = sorted(set(options) - set(names))
    if unknown:
        raise UserError(f"--option {unknown[0]}: brain 'ca' with ga takes {', '.join(names)}")
    defaults = WalkingGaSettings()
    return WalkingGaSettings(
        generations=int(options.get("generations", defaults.generations)),
        population=int(options.get("population", defaults.population)),
        keep=options.get("keep", defaults.keep),
        mutation_rate=options.get("mutation_rate", defaults.mutation_rate),
    )


def _learning_setup(args: argparse.Namespace) -> tuple[BodyPlan, InfancySetup, EpisodeSettings]:
    """The body, the brain and learner (checked), and the episodes of ``args``."""
    from ecosystem.life.learner_setup import prepare_infancy
    from ecosystem.sim.episode import EpisodeSettings

    plan = resolve_body(args.body)
    brain = make_named_brain(args.brain, plan)
    x0 = read_x0(args.x0, tuple(brain.parameter_names())) if args.x0 is not None else None
    if x0 is not None:
        check_within_bounds(brain, x0, f"--x0 {args.x0}")
    setup = prepare_infancy(
        args.learner,
        brain,
        seed=args.seed,
        x0=x0,
        options=parse_options(args.option),
        evaluations=args.evaluations,
    )
    return plan, setup, EpisodeSettings(seconds=args.seconds, fitness=args.fitness)


def make_named_brain(name: str, plan: BodyPlan) -> Brain:
    from brains import make_brain

    return make_brain(name, plan)


def read_x0(path: Path, names: tuple[str, ...] | None = None) -> np.ndarray:
    """Initial parameters from a JSON list, an object with ``best_parameters``/``parameters``,
    or an object of named values (``names``, e.g. a walking pattern)."""
    return read_parameter_vector(path, "--x0", names)


def parse_options(pairs: list[str]) -> dict[str, Any]:
    """``KEY=VALUE`` strings as a dict; VALUE parsed as JSON if it parses, else kept a string."""
    options: dict[str, Any] = {}
    for pair in pairs:
        key, sep, text = pair.partition("=")
        if not sep or not key:
            raise UserError(f"--option {pair!r}: expected KEY=VALUE")
        check_json_depth(text, f"--option {key}")
        try:
            options[key] = json.loads(text)
        except json.JSONDecodeError:
            options[key] = text
    return options


class _ProgressBar(StderrProgress):
    """Evaluations, best fitness and ETA of an infancy."""

    def __init__(self, total: int) -> None:
        super().__init__(total, head="learning")

    def update(self, event: LearningProgress) -> None:
        self.show(event.evaluations_done, best=f"{event.best_fitness:.4g}")


def learning_report(
    args: argparse.Namespace, result: LearningResult, brain: Brain
) -> dict[str, Any]:
    """The JSON object of ``tol learn --json``."""
    from ecosystem.life.infancy_json import candidate_to_json, result_summary

    report: dict[str, Any] = {
        "body": args.body,
        "brain": args.brain,
        "learner": args.learner,
        "seed": args.seed,
        "seconds": args.seconds,
        **result_summary(result),
        "curve": list(result.curve),
        "best_parameters": candidate_to_json(result.best_parameters),
    }
    if result.best_outcome is not None:
        report["best_outcome"] = result.best_outcome.summary()
    return report


def _print_summary(report: dict[str, Any]) -> None:
    lines = [
        f"body {report['body']}, brain {report['brain']}, learner {report['learner']}, "
        f"seed {report['seed']}",
        f"evaluations     {report['evaluations']} x {report['seconds']:g} s",
        f"initial fitness {report['initial_fitness']:.6g}",
        f"best fitness    {report['best_fitness']:.6g}",
        f"wall time       {report['wall_s']:.1f} s",
    ]
    print("\n".join(lines))


def _record(
    path: Path, plan: BodyPlan, brain: Brain, result: LearningResult, episode: EpisodeSettings
) -> None:
    """Write the learning curve and the best individual's episode (re-simulated) to ``path``.

    Layout: ``learning/fitness`` (every evaluation, ``evaluation`` timeline),
    ``learning/best_so_far``, ``learning/summary`` (text) and the best episode under ``best/``
    (see :mod:`ecosystem.runs.recorder`).
    """
    from ecosystem.life.infancy_json import candidate_to_json
    from ecosystem.runs.blueprints import learning_blueprint
    from ecosystem.runs.recorder import RerunRecorder, joint_names
    from ecosystem.sim.episode import recording_settings, run_episode

    curve = np.asarray(result.curve, dtype=float)
    with RerunRecorder(path, prefix="best", episode_layout=False) as recorder:
        recorder.log_series("learning/fitness", curve, name="fitness")
        recorder.log_series("learning/best_so_far", np.maximum.accumulate(curve), name="best")
        recorder.log_text("learning/summary", _summary_markdown(result))
        controller = brain.controller_for(result.best_parameters)
        outcome = run_episode(plan, controller, recording_settings(episode), recorder=recorder)
        recorder.send_blueprint(learning_blueprint("best", joint_names(outcome)))
        recorder.log_text(
            "best/parameters",
            json.dumps(candidate_to_json(result.best_parameters)),
            media_type="text/plain",
        )


def _summary_markdown(result: LearningResult) -> str:
    return "\n".join(
        [
            f"# Infancy with {result.learner}",
            "",
            f"* evaluations: {result.evaluations}",
            f"* initial fitness: {result.initial_fitness:.6g}",
            f"* best fitness: {result.best_fitness:.6g}",
            f"* wall time: {result.wall_s:.1f} s",
        ]
    )
