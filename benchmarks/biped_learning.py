"""Paper 003 in simulation: the surrogate framework against hill climbing on the biped.

    nice -n 10 python benchmarks/biped_learning.py [--seeds 5] [--budget 200]

Writes ``benchmarks/results/biped_learning.json`` (every curve, the summaries, Table II) and
``benchmarks/results/biped_learning.png`` (best fitness so far against evaluations: the
surrogate's single deterministic curve, hill climbing's median and interquartile range per
start). A hill-climbing run stops once it is past 50 evaluations and has reached the
surrogate's 30-evaluation fitness; its best-so-far curve is held flat from there in the plot.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from ecosystem.studies.biped.experiments import LearningBudget, compare_learners

RESULTS = Path(__file__).resolve().parent / "results"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--budget", type=int, default=200)
    args = parser.parse_args()
    started = time.perf_counter()
    result = compare_learners(LearningBudget(seeds=args.seeds, hillclimb_evaluations=args.budget))
    result["wall_s"] = time.perf_counter() - started
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "biped_learning.json").write_text(json.dumps(result, indent=1))
    plot(result, RESULTS / "biped_learning.png")
    print(json.dumps({k: result[k] for k in ("target_fitness", "table_ii", "wall_s")}, indent=1))
    for start, climb in result["hillclimb"].items():
        print(start, json.dumps(climb["summary"]))


def _held(track: list[float], length: int) -> np.ndarray:
    values = np.asarray(track, dtype=float)
    return np.concatenate([values, np.full(length - len(values), values[-1])])


def plot(result: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    budget = result["budget"]["hillclimb_evaluations"]
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    surrogate = result["surrogate"]["best_so_far"]
    ax.plot(np.arange(1, len(surrogate) + 1), surrogate, color="k", lw=2,
            label="surrogate (deterministic)")
    colors = ("tab:red", "tab:blue")
    for (start, climb), color in zip(result["hillclimb"].items(), colors, strict=True):
        tracks = np.array([_held(run["best_so_far"], budget) for run in climb["runs"]])
        q1, median, q3 = np.percentile(tracks, [25, 50, 75], axis=0)
        x = np.arange(1, budget + 1)
        ax.plot(x, median, color=color, label=f"hill climbing from {start} (median, IQR)")
        ax.fill_between(x, q1, q3, color=color, alpha=0.2)
    ax.axhline(result["target_fitness"], color="grey", ls=":", lw=1,
               label="surrogate after 30 evaluations")
    ax.axvline(30, color="grey", ls="--", lw=0.8)
    ax.axvline(50, color="grey", ls="--", lw=0.8)
    ax.set_xlabel("evaluations (10 s each)")
    ax.set_ylabel("best walk fitness so far")
    ax.set_title(f"Biped walking pattern learning (paper 003), {result['budget']['seeds']} seeds")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
