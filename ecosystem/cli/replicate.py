"""``tol replicate``: one experiment over many seeds and a grid of settings (a sweep).

    tol replicate CONFIG --seeds 1-30 --out DIR [--set KEY=VALUE ...] [--grid KEY=V1,V2,...]
                  [--workers K] [--executor local|dask] [--scheduler ADDR] [--concurrent N]
                  [--json]
    tol replicate --out DIR        # continue the sweep in DIR as it was started

CONFIG is an evolution experiment (as ``tol evolve`` reads) or an arena experiment (as ``tol
arena`` reads; recognized by an ``[arena]``, ``[central]`` or ``[autonomous]`` table). Every
``--grid`` axis multiplies the groups (``--grid experiment.inheritance=lamarckian,baldwinian``:
two); every group runs every seed, each run in ``DIR/<group>/seed-<S>``, a normal run directory
that ``tol report``, ``tol replay`` and ``tol evolve --resume`` read. Starting the same command
again continues a killed sweep where it stopped (finished runs are skipped, partial ones
resumed); more ``--seeds`` may be given to extend it. ``tol report DIR`` then gives the median
and IQR per group and the U tests. Layout and parallelism: :mod:`ecosystem.runs.sweep`.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from ecosystem.cli.arguments import positive_int, worker_count
from ecosystem.cli.errors import UserError


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
    parser.add_argument("config", metavar="CONFIG", nargs="?", type=Path, default=None,
                        help="experiment TOML file (evolution or arena); omit to continue the "
                        "sweep in --out")
    parser.add_argument("--seeds", default=None, metavar="SEEDS",
                        help="seeds of every group, e.g. 1-30 or 1,2,5-7")
    parser.add_argument("--out", type=Path, required=True, metavar="DIR",
                        help="sweep directory (one run directory per group and seed)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a config key in every run (repeatable)")
    parser.add_argument("--grid", action="append", default=[], metavar="KEY=V1,V2,...",
                        help="vary a config key over these values (repeatable: the groups are "
                        "all combinations), e.g. experiment.inheritance=lamarckian,baldwinian")
    parser.add_argument("--workers", type=worker_count, default=None,
                        help="worker processes (default: execution.workers of CONFIG, or the "
                        "CPU cores for an arena sweep)")
    parser.add_argument("--executor", choices=("local", "dask"), default=None,
                        help="where the work runs (default: execution.executor of CONFIG)")
    parser.add_argument("--scheduler", default=None, metavar="ADDR",
                        help="Dask scheduler address tcp://HOST:PORT (implies --executor dask)")
    parser.add_argument("--concurrent", type=positive_int, default=None, metavar="N",
                        help="evolution runs driven at a time (default: twice the workers, 8 "
                        "with a scheduler)")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object with every run's outcome at the end")


def run(args: argparse.Namespace) -> int:
    from ecosystem.runs.executors import open_executor
    from ecosystem.runs.sweep import prepare_sweep, run_sweep, write_plan

    requested = requested_plan(args)
    plan = prepare_sweep(args.out, requested)
    kind, workers, scheduler = _execution(args, plan)
    concurrent = args.concurrent or (8 if scheduler else 2 * (workers or 1))
    total = len(plan.runs())
    print(f"sweep {args.out}: {plan.kind}, {len(plan.groups())} group(s) x {len(plan.seeds)} "
          f"seed(s) = {total} runs", file=sys.stderr, flush=True)
    outcomes: list[Any] = []

    def finished(outcome: Any) -> None:
        outcomes.append(outcome)
        print(_outcome_line(len(outcomes), total, outcome, plan.kind), file=sys.stderr,
              flush=True)

    with open_executor(kind, workers=None if scheduler else workers,
                       scheduler=scheduler) as executor:
        write_plan(args.out, plan)  # once the executor is up: a bad one leaves nothing behind
        run_sweep(plan, args.out, executor=executor, concurrent=concurrent, on_run=finished)
    skipped = sum(o.state == "done" for o in outcomes)
    if args.json:
        print(json.dumps({"sweep": str(args.out), "runs": [_outcome_entry(o) for o in outcomes]}))
    else:
        print(f"sweep {args.out}: {total} runs finished ({skipped} were already done)")
        print(f"report: tol report {args.out}")
    return 0


def requested_plan(args: argparse.Namespace) -> Any:
    """The plan the command line asks for; without CONFIG, the one stored in ``--out``."""
    from ecosystem.runs.sweep import read_plan
    from ecosystem.runs.sweep_plan import SweepPlan, check_grid, parse_grid_axis, parse_seeds

    if args.config is None:
        if args.seeds or args.set or args.grid:
            raise UserError("--seeds, --set and --grid need CONFIG (without it the sweep in "
                            "--out continues as it was started)")
        return read_plan(args.out)
    if args.seeds is None:
        raise UserError("give the seeds, e.g. --seeds 1-30")
    grid = tuple(parse_grid_axis(text) for text in args.grid)
    check_grid(grid)
    kind, config_toml = base_config(args.config, args.set)
    return SweepPlan(kind=kind, config_toml=config_toml, seeds=parse_seeds(args.seeds),
                     grid=grid)


def base_config(path: Path, assignments: list[str]) -> tuple[Any, str]:
    """The kind of the experiment file at ``path`` and its TOML text with ``--set`` applied
    (every key written out, so that a sweep compares configs, not files)."""
    from ecosystem.experiment.arena_config import (
        arena_config_to_toml,
        parse_arena_config,
        with_arena_overrides,
    )
    from ecosystem.experiment.config import config_to_toml, parse_config, with_overrides
    from ecosystem.experiment.typed_toml import parse_assignment, read_config_text
    from ecosystem.runs.sweep_plan import config_kind

    text = read_config_text(path)
    kind = config_kind(text, str(path))
    overrides = dict(parse_assignment(item) for item in assignments)
    if "experiment.seed" in overrides:
        raise UserError("--set experiment.seed: the seeds are given by --seeds")
    if kind == "arena":
        arena = with_arena_overrides(parse_arena_config(text, str(path)), overrides)
        return kind, arena_config_to_toml(arena)
    return kind, config_to_toml(with_overrides(parse_config(text, str(path)), overrides))


def _execution(args: argparse.Namespace, plan: Any) -> tuple[str, int | None, str | None]:
    """Executor kind, workers and scheduler: the command line's, else the base config's
    ``[execution]`` (evolution), else a local pool on every core."""
    from ecosystem.experiment.config import parse_config
    from ecosystem.runs.executors import default_workers

    if plan.kind == "evolve":
        execution = parse_config(plan.config_toml, source=str(args.out)).execution
        kind, workers, scheduler = execution.executor, execution.workers, execution.scheduler
    else:
        kind, workers, scheduler = "local", default_workers(), ""
    address: str | None = args.scheduler or scheduler or None
    if args.executor is not None:
        kind = args.executor
    elif args.scheduler is not None:
        kind = "dask"
    return kind, args.workers or workers, address


def _outcome_line(count: int, total: int, outcome: Any, kind: str) -> str:
    group = f"{outcome.run.group} " if outcome.run.group else ""
    best = "-" if math.isnan(outcome.best) else f"{outcome.best:.3f}"
    state = {"new": "run", "partial": "resumed", "done": "already done"}[outcome.state]
    size = "births" if kind == "arena" else "individuals"
    return (f"[{count}/{total}] {group}seed {outcome.run.seed}: {outcome.size} {size}, "
            f"best {best} ({state}, {outcome.wall_s:.0f} s)")


def _outcome_entry(outcome: Any) -> dict[str, Any]:
    return {"group": outcome.run.group, "seed": outcome.run.seed,
            "directory": str(outcome.run.directory), "state": outcome.state,
            "best": None if math.isnan(outcome.best) else outcome.best, "size": outcome.size,
            "wall_s": outcome.wall_s}


__all__ = ["add_arguments", "base_config", "requested_plan", "run"]
