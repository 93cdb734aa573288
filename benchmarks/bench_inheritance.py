"""Lamarckian against Baldwinian inheritance (paper 001 sec. 2.6): the children's infancy in a
sweep of both modes.

Paper 001 claims that with CPPN-CPG brains learned by HyperNEAT, Lamarckian inheritance (children
inherit the learned CPPN) "clearly has an advantage in the earlier stages of the learning process".
The whole-run comparison (best speed so far against the run's evaluations, U tests at fixed
evaluation counts) is ``tol report`` of the sweep. This script adds the paper's Fig. 6 view, read
from the same sweep: per run, the mean over its children (generation >= 1) of the best speed after
k evaluations of their own infancy (k = 1 is the brain they are born with); per mode the median and
interquartile range of that over the runs, and per k the two-sided Mann-Whitney U test and
Vargha-Delaney A (lamarckian against baldwinian).

Usage (from the repository root), after the sweep::

    tol replicate experiments/lamarck_vs_baldwin.toml --seeds 1-30 \\
        --grid experiment.inheritance=lamarckian,baldwinian --set population.generations=9 \\
        --out runs/lamarck-vs-baldwin
    python benchmarks/bench_inheritance.py runs/lamarck-vs-baldwin \\
        --json benchmarks/results/lamarck_vs_baldwin_infancy.json
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script from a checkout without `pip install .`
    sys.path.insert(0, str(ROOT))

from ecosystem.experiment.store import open_run  # noqa: E402
from ecosystem.runs.replicate_report import find_run_directories, grouped, run_series  # noqa: E402
from ecosystem.runs.replicate_statistics import compare, spread  # noqa: E402

MODES = ("inheritance=lamarckian", "inheritance=baldwinian")


def children_infancy(run: Path) -> np.ndarray:
    """Mean over the run's children (generation >= 1) with a whole infancy of the best speed
    after k = 1..budget evaluations (cm/s)."""
    with open_run(run) as store:
        rows = store.individuals()
    budget = max(len(row.curve) for row in rows)
    curves = [np.maximum.accumulate(np.asarray(row.curve, dtype=float))
              for row in rows if row.generation >= 1 and len(row.curve) == budget]
    return np.mean(curves, axis=0) if curves else np.full(budget, np.nan)


def infancy_report(sweep: Path) -> dict[str, Any]:
    """Per mode and k the spread over runs, and per k the U test between the modes."""
    series = [run_series(d, axis="evaluation", statistic="best", window=1)
              for d in find_run_directories([sweep])]
    groups = dict(grouped(series))
    if sorted(groups) != sorted(MODES):
        raise SystemExit(f"{sweep}: expected the groups {', '.join(MODES)}, got "
                         f"{', '.join(groups)}")
    tables = {mode: np.array([children_infancy(s.directory) for s in groups[mode]])
              for mode in MODES}
    budget = min(table.shape[1] for table in tables.values())
    rows = []
    for k in range(budget):
        samples = {mode: [v for v in tables[mode][:, k] if np.isfinite(v)] for mode in MODES}
        result = compare(samples[MODES[0]], samples[MODES[1]])
        rows.append({
            "k": k + 1,
            **{mode: vars(spread(samples[mode])) for mode in MODES},
            "u": result.u, "p": result.p, "vargha_delaney_a": result.a,
        })
    return {"sweep": str(sweep), "runs": {mode: len(groups[mode]) for mode in MODES},
            "rows": rows}


def markdown(report: dict[str, Any]) -> str:
    head = ["k (infancy evaluations)", *(f"{m.split('=')[1]}: median [IQR] (n)" for m in MODES),
            "U, p, A (lamarckian vs baldwinian)"]
    lines = ["| " + " | ".join(head) + " |", "|" + " ---: |" * len(head)]
    for row in report["rows"]:
        cells = [f"{row['k']}" + (" (born)" if row["k"] == 1 else "")]
        for mode in MODES:
            s = row[mode]
            cells.append(f"{s['median']:.2f} [{s['q1']:.2f}, {s['q3']:.2f}] ({s['n']})")
        cells.append(f"U {row['u']:g}, p {row['p']:.3g}, A {row['vargha_delaney_a']:.2f}")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep", type=Path, help="sweep directory of tol replicate")
    parser.add_argument("--json", type=Path, default=None, help="write the numbers here")
    args = parser.parse_args()
    report = infancy_report(args.sweep)
    print("children (generation >= 1): per run the mean best speed [cm/s] after k evaluations "
          "of their infancy; median [IQR] over runs\n")
    print(markdown(report))
    if args.json is not None:
        args.json.write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
