"""``tol report``: one run as before, or several runs and sweeps with statistics across them.

    tol report RUN [--png OUT] [--json]
    tol report DIR... [--x evaluation|generation|birth] [--statistic best|median|mean]
               [--at X1,X2,...] [--window N] [--png OUT] [--pdf] [--json]

One run directory gives that run's report (table, plot, JSON; arena runs their own). Anything
else (several runs, a sweep directory of ``tol replicate``, a directory holding runs) gives the
report across runs (:mod:`ecosystem.runs.replicate_report`): per group the median and IQR of the
curve as a figure (default ``DIR/replicates.png`` for one directory, else
``replicates.png`` in the deepest directory the runs share; ``--pdf`` adds a vector PDF beside
it), and a Markdown table of the values at the end and at ``--at`` x values with the two-sided
Mann-Whitney U test and Vargha-Delaney A between groups; ``--json`` prints all of it as JSON
instead of the table.
"""

from __future__ import annotations

import argparse
import json
import math
import os
from pathlib import Path
from typing import Any

from ecosystem.cli.arguments import positive_int
from ecosystem.cli.errors import UserError
from ecosystem.cli.outputs import writable_output


def add_arguments(command: str, parser: argparse.ArgumentParser) -> None:
    parser.add_argument("run", metavar="DIR", type=Path, nargs="+",
                        help="a run directory, or several runs and sweep directories")
    parser.add_argument("--png", type=Path, default=None,
                        help="plot to write (one run: default RUN/fitness.png; several: "
                        "replicates.png, see the command's doc)")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object instead of the table")
    parser.add_argument("--x", dest="axis", choices=("evaluation", "generation", "birth"),
                        default=None, help="x axis across runs (default: evaluation; arena "
                        "runs: birth)")
    parser.add_argument("--statistic", choices=("best", "median", "mean"), default=None,
                        help="per generation: the population's best (default), median or mean")
    parser.add_argument("--at", type=_points, default=(), metavar="X1,X2,...",
                        help="x values for the table besides the end, e.g. 40,100,200")
    parser.add_argument("--window", type=positive_int, default=10,
                        help="births per window of an arena run's curve (default 10)")
    parser.add_argument("--pdf", action="store_true",
                        help="also write the plot as vector PDF beside the PNG")


def _points(text: str) -> tuple[float, ...]:
    try:
        points = tuple(float(item) for item in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected numbers like 40,100,200, got {text!r}") \
            from None
    if any(p != p or p in (float("inf"), float("-inf")) for p in points):
        raise argparse.ArgumentTypeError(f"expected finite numbers, got {text!r}")
    return points


def run(args: argparse.Namespace) -> int:
    if len(args.run) == 1 and _is_one_run(args.run[0]):
        if args.axis or args.statistic or args.at or args.pdf:
            raise UserError("--x, --statistic, --at and --pdf are for reports across runs; "
                            "give several runs or a sweep directory")
        return run_report(args.run[0], png=args.png, as_json=args.json)
    return run_replicates(args)


def _is_one_run(path: Path) -> bool:
    from ecosystem.experiment.arena_store import is_arena_run
    from ecosystem.experiment.run_directory import DB_NAME

    return (path / DB_NAME).is_file() or is_arena_run(path)


def run_report(run: Path, *, png: Path | None, as_json: bool) -> int:
    """The report of one run (``png``: the plot to write, default ``RUN/fitness.png`` unless
    ``as_json``); StoreError (exit 2) after it when parts of the database were damaged."""
    from ecosystem.experiment.arena_store import is_arena_run
    from ecosystem.experiment.store import open_run
    from ecosystem.runs.report import plot_fitness, print_table, run_summary

    if is_arena_run(run):
        return run_arena_report(run, png=png, as_json=as_json)
    with open_run(run) as store:
        summary = run_summary(store)
    if png is None and not as_json:
        png = run / "fitness.png"  # the table comes with a plot; JSON only when asked
    if png is not None:
        plot_fitness(summary, writable_output(png))
    if as_json:
        print(json.dumps(summary), flush=True)
    else:
        from rich.console import Console

        print_table(summary, Console())
        if png is not None:
            print(f"plot: {png}", flush=True)
    _refuse_damage(run, summary)
    return 0


def _refuse_damage(run: Path, summary: dict[str, Any]) -> None:
    """After the report of what could be read: StoreError (exit 2) naming what was skipped."""
    from ecosystem.experiment.store_error import StoreError

    damaged = summary.get("damaged", [])
    if damaged:
        more = f" (and {len(damaged) - 1} more)" if len(damaged) > 1 else ""
        raise StoreError(
            f"{run}: the report skipped {len(damaged)} damaged part(s) of the database: "
            f"{damaged[0]}{more}"
        )


def run_arena_report(run: Path, *, png: Path | None, as_json: bool) -> int:
    """The report of an arena run: fitness over births (paper 001 Fig. 4), the population over
    time, and with ``as_json`` the individuals and events."""
    from ecosystem.runs.arena_report import arena_report, plot_arena, report_json

    report = arena_report(run)
    if png is None and not as_json:
        png = run / "fitness.png"
    if png is not None:
        plot_arena(report, writable_output(png))
    if as_json:
        print(report_json(report))
        return 0
    counts = report["counts"]
    print(f"arena run {run} ({report['scheme']}): {counts['births']} births, "
          f"deaths {counts['deaths']}, matings {counts['matings']}, "
          f"miscarriages {counts['miscarriages']}, reseeds {counts['reseeds']}")
    for window in report["windows"]:
        median = "-" if window["median"] is None else f"{window['median']:.2f}"
        print(f"  births {window['first']:>4}-{window['last']:<4} "
              f"median speed {median} cm/s ({window['samples']} samples)")
    if png is not None:
        print(f"plot: {png}")
    return 0


def run_replicates(args: argparse.Namespace) -> int:
    from ecosystem.runs.replicate_plot import plot_replicates
    from ecosystem.runs.replicate_report import markdown_table, replicate_report

    report = replicate_report(args.run, axis=args.axis, statistic=args.statistic,
                              at=args.at, window=args.window)
    png = writable_output(args.png or _default_png(args.run), "--png")
    written = plot_replicates(report, png, pdf=args.pdf)
    if args.json:
        print(json.dumps(_strict(report), allow_nan=False))
        return 0
    runs = sum(len(g["runs"]) for g in report["groups"])
    print(f"{runs} runs in {len(report['groups'])} group(s); {report['y_label']} against "
          f"{report['x_label']}\n")
    print(markdown_table(report))
    print(f"\nplot: {', '.join(str(p) for p in written)}")
    return 0


def _default_png(paths: list[Path]) -> Path:
    if len(paths) == 1:
        return paths[0] / "replicates.png"
    common = Path(os.path.commonpath([p.resolve() for p in paths]))
    return common / "replicates.png"


def _strict(value: Any) -> Any:
    """``value`` with NaN and infinite floats as None, at any depth (strict JSON)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {key: _strict(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_strict(item) for item in value]
    return value


__all__ = ["add_arguments", "run", "run_arena_report", "run_replicates", "run_report"]
