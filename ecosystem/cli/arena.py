"""``tol arena``: a population living in one arena (paper 001), central or autonomous.

    tol arena [CONFIG] [--run DIR] [--resume] [--seed S] [--set KEY=VALUE ...]
              [--connect [URL] | --serve [--grpc-port P] [--web-port P]] [--no-rrd] [--json]

Without CONFIG it runs the built-in defaults of :mod:`ecosystem.experiment.arena_config`
(central selection with the paper's 15-s insertion, 4-tournament, 2-m circle and 100 births; 12
robots at the start, at most 50; ``experiments/arena_central.toml`` caps the arena at 20). The
run directory defaults to ``runs/<experiment name>-<seed>`` (``runs/arena-1``). ``--resume``
continues a run that was interrupted (even by kill -9) from its last checkpoint, with the config
stored in it. ``--connect [URL]`` streams the recording to a running Rerun viewer (``rerun``
listens at the default URL; ``rerun --serve-grpc`` prints its URL), ``--serve`` serves a viewer
from the run and prints the address to open, the same options as ``tol evolve``
(:mod:`ecosystem.cli.viewer`); the recording is also written to ``RUN/arena.rrd`` unless
``--no-rrd``. A progress bar (simulated time, population, births) goes to stderr.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from ecosystem.cli.arguments import seed
from ecosystem.cli.errors import UserError
from ecosystem.cli.progress import FirstEventProgress, StderrProgress
from ecosystem.cli.viewer import add_viewer_arguments, opened_viewer, requested_viewer
from ecosystem.experiment.arena_config import ArenaConfig


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
    parser.add_argument("config", metavar="CONFIG", nargs="?", type=Path, default=None,
                        help="arena TOML file (default: central selection, paper 001 sec. 2.4)")
    parser.add_argument("--run", type=Path, default=None, metavar="DIR",
                        help="run directory (default runs/<experiment name>-<seed>)")
    parser.add_argument("--resume", action="store_true", help="continue the run in DIR")
    parser.add_argument("--seed", type=seed, default=None, help="override experiment.seed")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override any config key, e.g. central.births=20 (repeatable)")
    add_viewer_arguments(parser, "the recording")
    parser.add_argument("--live", dest="connect", default=None, help=argparse.SUPPRESS)
    parser.add_argument("--no-rrd", action="store_true", help="do not write RUN/arena.rrd")
    parser.add_argument("--json", action="store_true", help="print a JSON summary on stdout")


def requested_config(args: argparse.Namespace) -> ArenaConfig:
    """The config file, the run's stored config (``--resume``) or the built-in default, with the
    command line's overrides."""
    from ecosystem.experiment.arena_config import (
        load_arena_config,
        parse_arena_config,
        with_arena_overrides,
    )
    from ecosystem.experiment.arena_store import ArenaStore
    from ecosystem.experiment.typed_toml import parse_assignment

    if args.resume:
        if args.run is None:
            raise UserError("--resume needs --run DIR")
        if args.config is not None or args.seed is not None:
            raise UserError("--resume takes the config stored in the run; give no CONFIG or --seed")
        with ArenaStore.open(args.run) as store:
            config = parse_arena_config(store.meta()["config_toml"], source=str(args.run))
    else:
        config = load_arena_config(args.config) if args.config is not None else ArenaConfig()
    overrides: dict[str, Any] = dict(parse_assignment(text) for text in args.set)
    if args.seed is not None:
        overrides["experiment.seed"] = args.seed
    if args.no_rrd:
        overrides["recording.rrd"] = False
    return with_arena_overrides(config, overrides)


def run(args: argparse.Namespace) -> int:
    from ecosystem.runs.arena_run import run_arena

    config = requested_config(args)
    run_dir = args.run or Path("runs") / f"{config.experiment.name}-{config.experiment.seed}"
    viewer = requested_viewer(args)
    with opened_viewer(viewer) as opened, _ArenaProgress() as progress:
        summary = run_arena(config, run_dir, resume=args.resume,
                            viewer_url=None if opened is None else opened.url,
                            progress=progress.census)
    if args.json:
        print(json.dumps({k: str(v) if isinstance(v, Path) else v
                          for k, v in vars(summary).items()}))
    else:
        print(f"arena run {summary.run_dir}: {summary.time_s:.1f} s simulated, "
              f"{summary.births} births, {summary.deaths} deaths, {summary.population} alive, "
              f"{summary.events} events stored ({summary.wall_s:.0f} s)")
    return 0


class _ArenaProgress(FirstEventProgress):
    """Simulated time as the bar; population and births as fields."""

    def census(self, row: Any, end_s: float) -> None:
        bar = self.bar(lambda: StderrProgress(
            int(end_s), head="arena t={task.fields[t]} pop {task.fields[pop]} "
            "births {task.fields[births]}", count_label="s", t="0", pop="-", births="0"))
        best = "-" if row.best_fitness != row.best_fitness else f"{row.best_fitness:.2f}"
        bar.show(min(int(row.time_s), int(end_s)), t=f"{row.time_s:.0f}",
                 pop=str(row.population), births=str(row.births), best=best)


__all__ = ["add_arguments", "requested_config", "run"]
