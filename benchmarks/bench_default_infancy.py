"""The default experiment with each infancy learner: which one serves ``tol evolve`` best.

For every learner and seed this runs exactly what a user runs,

    tol evolve [CONFIG] --run DIR --seed S --set infancy.learner=L --workers W

(the default experiment when no CONFIG is given; each learner with its tuned options for the
brain, ``ecosystem.life.learner_setup.TUNED_OPTIONS``), one run at a time, timing its wall clock,
then reads ``tol report DIR --json``. It prints a Markdown table: per learner, the best and the
median speed of the population after each generation, as the mean over the seeds with the
range (min-max) in brackets, and the wall time of one run; then each seed's final best. A learner
given as ``NAME:KEY=VALUE,...`` also sets ``--set infancy.options={KEY = VALUE, ...}`` (values
as TOML), overriding the tuned options of those keys.

Usage (from the repository root)::

    python benchmarks/bench_default_infancy.py --learners power spsa es --seeds 1 2 3 4 5 \\
        [--workers 2] [--config FILE] [--json OUT] [--keep DIR]

Runs go to a temporary directory (``--keep DIR`` keeps them).
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

TOL = [sys.executable, "-m", "ecosystem.cli.main"]


@dataclass(frozen=True, kw_only=True)
class RunResult:
    """One run of the default experiment: per-generation statistics and its wall time."""

    learner: str
    seed: int
    wall_s: float
    evaluations: int
    best: list[float]
    median: list[float]


def learner_overrides(learner: str) -> list[str]:
    """``--set`` arguments of ``NAME`` or ``NAME:KEY=VALUE,...``."""
    name, _, options = learner.partition(":")
    sets = ["--set", f"infancy.learner={name}"]
    if options:
        table = ", ".join(f"{k.strip()} = {v.strip()}" for k, _, v in
                          (pair.partition("=") for pair in options.split(",")))
        sets += ["--set", f"infancy.options={{{table}}}"]
    return sets


def run_once(learner: str, seed: int, directory: Path, args: argparse.Namespace) -> RunResult:
    """``tol evolve`` of one learner and seed in ``directory``, then its report."""
    config = [] if args.config is None else [str(args.config)]
    command = [*TOL, "evolve", *config, "--run", str(directory), "--seed", str(seed),
               *learner_overrides(learner), "--workers", str(args.workers)]
    started = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall_s = time.perf_counter() - started
    report = subprocess.run([*TOL, "report", str(directory), "--json"], check=True,
                            capture_output=True, text=True)
    generations = json.loads(report.stdout)["generations"]
    return RunResult(
        learner=learner, seed=seed, wall_s=wall_s,
        evaluations=int(generations[-1]["evaluations"]),
        best=[float(g["best"]) for g in generations],
        median=[float(g["median"]) for g in generations],
    )


def spread(values: Sequence[float], digits: int = 2) -> str:
    """``mean (min-max)``."""
    a = np.asarray(values, dtype=float)
    return f"{a.mean():.{digits}f} ({a.min():.{digits}f}-{a.max():.{digits}f})"


def table(results: Sequence[RunResult], learners: Sequence[str]) -> str:
    """Rows learner x (best, median), columns the generations and the wall time of a run."""
    generations = min(len(r.best) for r in results)
    head = ["learner", "speed (cm/s)", *(f"gen {g}" for g in range(generations)), "wall s/run"]
    lines = ["| " + " | ".join(head) + " |",
             "| " + " | ".join(["---", "---", *["---:"] * (generations + 1)]) + " |"]
    for learner in learners:
        runs = [r for r in results if r.learner == learner]
        for statistic in ("best", "median"):
            cells = [spread([getattr(r, statistic)[g] for r in runs]) for g in range(generations)]
            wall = spread([r.wall_s for r in runs], digits=0) if statistic == "best" else ""
            lines.append("| " + " | ".join([learner, statistic, *cells, wall]) + " |")
    return "\n".join(lines)


def finals(results: Sequence[RunResult], learners: Sequence[str]) -> str:
    """Each learner's final best per seed, and its episodes per run."""
    lines = []
    for learner in learners:
        runs = [r for r in results if r.learner == learner]
        per_seed = ", ".join(f"{r.seed}: {r.best[-1]:.2f}" for r in runs)
        episodes = spread([r.evaluations for r in runs], digits=0)
        lines.append(f"{learner}: final best by seed {per_seed}; episodes per run {episodes}")
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--learners", nargs="+", default=["power", "spsa", "es"])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--config", type=Path, default=None,
                        help="experiment file (default: the built-in default experiment)")
    parser.add_argument("--json", type=Path, default=None, help="write the numbers here")
    parser.add_argument("--keep", type=Path, default=None, help="keep the runs in this directory")
    args = parser.parse_args()
    root = args.keep if args.keep is not None else Path(tempfile.mkdtemp(prefix="tol-infancy-"))
    started = time.perf_counter()
    results = []
    try:
        for learner in args.learners:
            for seed in args.seeds:
                directory = root / f"{learner.replace(':', '_')}-{seed}"
                results.append(run_once(learner, seed, directory, args))
                print(f"{learner} seed {seed}: best {results[-1].best[-1]:.2f} cm/s, "
                      f"{results[-1].wall_s:.0f} s", file=sys.stderr, flush=True)
    finally:
        if args.keep is None:
            shutil.rmtree(root, ignore_errors=True)
    print(table(results, args.learners))
    print()
    print(finals(results, args.learners))
    print(f"\n{len(results)} runs, {time.perf_counter() - started:.0f} s")
    if args.json is not None:
        args.json.write_text(json.dumps([asdict(r) for r in results], indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
