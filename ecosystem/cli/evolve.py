"""``tol evolve``: a population run (the Triangle of Life), by :func:`ecosystem.run_evolution`.

    tol evolve [CONFIG] [--run DIR] [--resume] [--inheritance darwinian|baldwinian|lamarckian]
               [--workers K] [--executor local|dask] [--scheduler ADDR] [--seed S]
               [--set KEY=VALUE ...] [--connect [URL] | --serve [--grpc-port P] [--web-port P]]

Without CONFIG it runs the built-in default experiment, which is exactly
``experiments/default.toml``. The run directory defaults to ``runs/<experiment name>-<seed>``.
A progress bar (generation, births, best fitness, ETA) goes to stderr. ``--resume`` continues a
run that was interrupted (even by kill -9) with the config stored in it; giving a CONFIG or
options that change the experiment is an error (``--workers``, ``--executor`` and
``--scheduler`` may change: they do not change results).

The run recording ``RUN/run.rrd`` grows as each generation is stored (valid after a kill at any
moment; a resumed run appends what follows, :mod:`ecosystem.runs.run_recording`). ``--connect
[URL]`` streams it to a running Rerun viewer as well, ``--serve`` serves a viewer from the run
and prints the address to open (:mod:`ecosystem.cli.viewer`). ``tol replay`` and ``tol report``
read the run (:mod:`ecosystem.cli.replay`, :mod:`ecosystem.cli.report`).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ecosystem.cli.arguments import seed, worker_count
from ecosystem.cli.progress import FirstEventProgress, StderrProgress
from ecosystem.cli.viewer import (
    add_viewer_arguments,
    check_viewer_recording,
    print_served_address,
    requested_viewer,
)
from ecosystem.cli.workload import announce_work
from ecosystem.experiment.inheritance_modes import INHERITANCE_MODES
from ecosystem.runs.evolution import RunReporter

if TYPE_CHECKING:
    from ecosystem.experiment.config import EvolveConfig
    from ecosystem.life.population import RunProgress
    from ecosystem.runs.evolution import EvolutionRun
    from ecosystem.runs.viewer import Viewer, ViewerRequest


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
    parser.add_argument("config", metavar="CONFIG", nargs="?", type=Path, default=None,
                        help="experiment TOML file (default: the built-in default experiment, "
                        "= experiments/default.toml)")
    parser.add_argument("--run", type=Path, default=None, metavar="DIR",
                        help="run directory (default runs/<experiment name>-<seed>)")
    parser.add_argument("--resume", action="store_true", help="continue the run in DIR")
    parser.add_argument("--inheritance", choices=INHERITANCE_MODES, default=None,
                        help="override experiment.inheritance")
    parser.add_argument("--seed", type=seed, default=None, help="override experiment.seed")
    parser.add_argument("--workers", type=worker_count, default=None,
                        help="override execution.workers (worker processes)")
    parser.add_argument("--executor", choices=("local", "dask"), default=None,
                        help="override execution.executor")
    parser.add_argument("--scheduler", default=None, metavar="ADDR",
                        help="Dask scheduler address tcp://HOST:PORT (implies --executor dask)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override any config key, e.g. population.mu=8 (repeatable)")
    add_viewer_arguments(parser, "RUN/run.rrd")


def run(args: argparse.Namespace) -> int:
    """Check the viewer options, then run (or resume) the run with the command line's config;
    the run checks everything before it creates or opens anything (:func:`run_evolution`)."""
    from ecosystem import run_evolution
    from ecosystem.experiment.config import EvolveConfig
    from ecosystem.runs.evolution import requested_config

    viewer = requested_viewer(args)
    overrides = cli_overrides(args)
    source = _config_source(args, overrides)
    base = args.config if args.config is not None else EvolveConfig()
    requested = requested_config(base, overrides, source)
    directory = args.run if args.run is not None else default_run_directory(requested)
    with _RunProgressBar() as bar:
        finished = run_evolution(
            args.config if args.resume else requested, directory,
            overrides=overrides if args.resume else None, resume=args.resume,
            progress=bar.update, viewer=viewer, reporter=_EvolveReporter(viewer), source=source,
        )
    _print_outcome(directory, finished)
    return 0


def cli_overrides(args: argparse.Namespace) -> dict[str, Any]:
    """The config keys the command line sets."""
    from ecosystem.experiment.typed_toml import parse_assignment

    overrides: dict[str, Any] = dict(parse_assignment(text) for text in args.set)
    if args.inheritance is not None:
        overrides["experiment.inheritance"] = args.inheritance
    if args.seed is not None:
        overrides["experiment.seed"] = args.seed
    if args.workers is not None:
        overrides["execution.workers"] = args.workers
    if args.scheduler is not None:
        overrides["execution.scheduler"] = args.scheduler
        overrides.setdefault("execution.executor", "dask")
    if args.executor is not None:
        overrides["execution.executor"] = args.executor
    return overrides


def default_run_directory(config: EvolveConfig) -> Path:
    return Path("runs") / f"{config.experiment.name}-{config.experiment.seed}"


def _config_source(args: argparse.Namespace, overrides: dict[str, Any]) -> str:
    """What an error in the requested config names: the file (or the default) and the CLI."""
    source = str(args.config) if args.config is not None else "default experiment"
    return f"{source} + command line" if overrides else source


class _EvolveReporter(RunReporter):
    """The run's start on the terminal: the work note and the viewer's address on stderr, the
    run directory on stdout."""

    def __init__(self, viewer: ViewerRequest | None) -> None:
        self.viewer = viewer

    def checked(self, config: EvolveConfig) -> None:
        from ecosystem.life.population import total_births

        births = total_births(config)
        darwinian = config.experiment.inheritance == "darwinian"
        announce_work("evolve", episodes=births * (1 if darwinian else config.infancy.evaluations),
                      episode_s=config.episode.seconds, settle_s=config.episode.settle_s)
        check_viewer_recording(self.viewer, config.recording.rrd)

    def viewer_opened(self, viewer: Viewer) -> None:
        print_served_address(viewer)

    def opened(self, directory: Path) -> None:
        print(f"run directory: {directory}", flush=True)


def _print_outcome(directory: Path, finished: EvolutionRun) -> None:
    best = finished.best
    print(f"final population: {len(finished.final_population)} individuals; best id {best.id}, "
          f"fitness {best.fitness:.3f}")
    print(f"database: {directory / 'run.sqlite'}")
    if finished.recording is not None:
        print(f"recording: {finished.recording}")
    print(f"report: tol report {directory}")


class _RunProgressBar(FirstEventProgress):
    """Generation, births, best fitness and ETA of a run."""

    def update(self, event: RunProgress) -> None:
        bar = self.bar(lambda: StderrProgress(
            event.births_total, head="generation {task.fields[generation]}",
            count_label="births", generation=0))
        best = "-" if event.best_fitness == float("-inf") else f"{event.best_fitness:.3f}"
        if event.births_done == event.resumed and event.resumed:
            # births found in the store: start the bar there, out of the speed estimate (ETA)
            bar.progress.reset(bar.task, total=event.births_total, completed=event.resumed)
        bar.show(event.births_done, generation=event.generation, best=best)


__all__ = ["add_arguments", "cli_overrides", "default_run_directory", "run"]
