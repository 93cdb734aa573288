"""Lamarckian against Baldwinian inheritance on small runs (paper 001 sec. 2.6).

Paper 001 claims that with CPPN-CPG brains learned by HyperNEAT, Lamarckian inheritance (children
inherit the learned CPPN) "clearly has an advantage in the earlier stages of the learning process"
while both reach similar speeds at the end. This script runs the same experiment
(``experiments/lamarck_vs_baldwin.toml`` by default) in both modes over several seeds and reports,
averaged over seeds:

1. **best speed so far against the number of evaluations** of the whole run (evaluations in birth
   order; the initial population is the same in both modes, so the curves only part after it);
2. **children's infancy**: the mean born speed (evaluation 1 of an infancy) and mean best speed
   after k evaluations of the children (generation >= 1): the paper's Fig. 6 view.

Usage (from the repository root)::

    python benchmarks/bench_inheritance.py --seeds 1 2 3 --workers 2 [--config FILE] [--json OUT]

Runs go to a temporary directory (``--keep DIR`` keeps them).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ecosystem.experiment.config import (  # noqa: E402
    EvolveConfig,
    check_components,
    config_to_toml,
    load_config,
    with_overrides,
)
from ecosystem.experiment.store import IndividualRow, RunStore  # noqa: E402
from ecosystem.life.individual import live  # noqa: E402
from ecosystem.life.population import evolve  # noqa: E402
from ecosystem.life.reproduction import Breeder  # noqa: E402
from ecosystem.runs.executors import make_executor  # noqa: E402

MODES = ("lamarckian", "baldwinian")


def run_once(config: EvolveConfig, directory: Path, executor: Any) -> list[IndividualRow]:
    with RunStore.create(directory, config_toml=config_to_toml(config)) as store:
        evolve(config, store, conceiver=Breeder(config=config), live=live, executor=executor)
        return store.individuals()


def best_so_far(rows: list[IndividualRow]) -> np.ndarray:
    """Running maximum of every evaluation's fitness, evaluations in birth order."""
    curve = np.concatenate([np.asarray(r.curve, dtype=float) for r in rows if r.curve])
    return np.maximum.accumulate(curve)


def infancy_table(rows: list[IndividualRow], budget: int) -> np.ndarray:
    """Mean over children (generation >= 1) of the best speed after k = 1..budget evaluations."""
    curves = [np.maximum.accumulate(np.asarray(r.curve, dtype=float))
              for r in rows if r.generation >= 1 and len(r.curve) == budget]
    return np.mean(curves, axis=0) if curves else np.full(budget, np.nan)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--config", type=Path, default=ROOT / "experiments" /
                        "lamarck_vs_baldwin.toml")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", type=Path, default=None, help="write the numbers here")
    parser.add_argument("--keep", type=Path, default=None, help="keep the runs in this directory")
    args = parser.parse_args()

    base = load_config(args.config)
    check_components(base, str(args.config))
    budget = base.infancy.evaluations
    root = args.keep or Path(tempfile.mkdtemp(prefix="bench-inheritance-"))
    started = time.perf_counter()
    results: dict[str, dict[str, Any]] = {mode: {"best": [], "infancy": []} for mode in MODES}
    with make_executor("local", workers=args.workers) as executor:
        for seed in args.seeds:
            for mode in MODES:
                config = with_overrides(base, {"experiment.seed": seed,
                                               "experiment.inheritance": mode})
                t0 = time.perf_counter()
                rows = run_once(config, root / f"{mode}-{seed}", executor)
                results[mode]["best"].append(best_so_far(rows))
                results[mode]["infancy"].append(infancy_table(rows, budget))
                print(f"seed {seed} {mode:10s}: {len(rows)} individuals, best "
                      f"{max(r.fitness for r in rows):.3f} cm/s, {time.perf_counter() - t0:.0f} s",
                      file=sys.stderr, flush=True)
    report = summarize(results, base, args.seeds, time.perf_counter() - started)
    print_report(report)
    if args.json is not None:
        args.json.write_text(json.dumps(report, indent=2))
    return 0


def summarize(results: dict[str, dict[str, Any]], base: EvolveConfig, seeds: list[int],
              wall_s: float) -> dict[str, Any]:
    n = min(len(curve) for mode in MODES for curve in results[mode]["best"])
    mu, budget = base.population.mu, base.infancy.evaluations
    checkpoints = sorted({mu * budget, *np.linspace(mu * budget, n, 5).astype(int).tolist()})
    best = {mode: np.mean([c[:n] for c in results[mode]["best"]], axis=0) for mode in MODES}
    infancy = {mode: np.nanmean(results[mode]["infancy"], axis=0) for mode in MODES}
    return {
        "config": str(base.experiment.name),
        "brain": base.brain.name,
        "learner": base.infancy.learner,
        "seeds": seeds,
        "evaluations_per_run": n,
        "wall_s": wall_s,
        "best_so_far": {
            "evaluations": checkpoints,
            **{mode: [float(best[mode][k - 1]) for k in checkpoints] for mode in MODES},
        },
        "children_infancy": {
            "evaluation": list(range(1, budget + 1)),
            **{mode: [float(v) for v in infancy[mode]] for mode in MODES},
        },
    }


def print_report(report: dict[str, Any]) -> None:
    print(f"\n{report['config']}: brain {report['brain']}, learner {report['learner']}, "
          f"seeds {report['seeds']}, {report['wall_s']:.0f} s")
    print("\nmean best speed so far [cm/s] against evaluations (whole run, birth order)")
    print("| evaluations | lamarckian | baldwinian |")
    print("|---:|---:|---:|")
    table = report["best_so_far"]
    for i, k in enumerate(table["evaluations"]):
        print(f"| {k} | {table['lamarckian'][i]:.3f} | {table['baldwinian'][i]:.3f} |")
    print("\nchildren (generation >= 1): mean best speed [cm/s] after k infancy evaluations")
    print("| k | lamarckian | baldwinian |")
    print("|---:|---:|---:|")
    infancy = report["children_infancy"]
    for i, k in enumerate(infancy["evaluation"]):
        print(f"| {k} | {infancy['lamarckian'][i]:.3f} | {infancy['baldwinian'][i]:.3f} |")


if __name__ == "__main__":
    sys.exit(main())
