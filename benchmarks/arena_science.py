"""The arena's scientific claims over several seeds: the arena figures of docs/results.md.

    python benchmarks/arena_science.py central [--seeds 1 2 3 4 5] [--workers 2] [--out DIR]
    python benchmarks/arena_science.py autonomous [--seeds 1] [--workers 2] [--out DIR]

``central`` runs ``experiments/arena_central.toml`` (paper 001 sec. 2.4: a child every 15 s,
4-tournament, placed within 2 m, 100 births) once per seed and reports, per window of 10 births,
the population's median speed (paper 001 Fig. 4: "each point represents a median value of an
entire population within a birth time frame"), as the median and interquartile range over the
seeds, and whether the last window beats the first in every seed.

``autonomous`` runs ``experiments/arena_autonomous.toml`` (paper 001 sec. 2.2) and reports the
births, reseedings, deaths by cause and the population over time: the arena sustains itself when
births keep outnumbering reseedings.

Runs go to ``--out`` (default ``runs/science``; an existing run is resumed if unfinished and
reused if finished). Results: ``benchmarks/results/arena_<scheme>.json`` and ``.png``.
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # run from anywhere, no install

from ecosystem.experiment.arena_config import load_arena_config, with_arena_overrides  # noqa: E402
from ecosystem.experiment.arena_store import ArenaStore, is_arena_run  # noqa: E402
from ecosystem.runs.arena_report import arena_report  # noqa: E402
from ecosystem.runs.arena_run import run_arena  # noqa: E402

CONFIGS = {"central": "experiments/arena_central.toml",
           "autonomous": "experiments/arena_autonomous.toml"}


def run_one(scheme: str, seed: int, out: Path) -> str:
    """Run (or finish, or reuse) one seed; the run directory."""
    config = with_arena_overrides(load_arena_config(ROOT / CONFIGS[scheme]),
                                  {"experiment.seed": seed, "recording.rrd": seed == 1})
    run_dir = out / f"{scheme}-{seed}"
    if not is_arena_run(run_dir):
        run_arena(config, run_dir)
    else:
        with ArenaStore.open(run_dir) as store:
            finished = "finished_s" in store.meta()
        if not finished:
            run_arena(None, run_dir, resume=True)
    return str(run_dir)


def central_summary(reports: list[dict[str, Any]]) -> dict[str, Any]:
    """Per birth window: median and IQR over seeds of the per-seed population medians."""
    n_windows = min(len(r["windows"]) for r in reports)
    rows = []
    for w in range(n_windows):
        medians = np.array([np.nan if r["windows"][w]["median"] is None
                            else r["windows"][w]["median"] for r in reports], dtype=float)
        q1, median, q3 = np.nanpercentile(medians, [25, 50, 75])
        first = reports[0]["windows"][w]
        rows.append({"births": f"{first['first']}-{first['last']}", "median": float(median),
                     "q1": float(q1), "q3": float(q3),
                     "per_seed": [round(float(v), 4) for v in medians]})
    first = np.array(rows[0]["per_seed"])
    last = np.array(rows[-1]["per_seed"])
    return {"seeds": len(reports), "windows": rows,
            "last_beats_first": int(np.sum(last > first)),
            "deaths": [r["counts"]["deaths"] for r in reports],
            "births": [r["counts"]["births"] for r in reports]}


def autonomous_summary(reports: list[dict[str, Any]]) -> dict[str, Any]:
    rows = []
    for r in reports:
        census = r["census"]
        rows.append({"run": r["run"], "time_s": census[-1]["time_s"] if census else 0.0,
                     "births": r["counts"]["births"], "reseeds": r["counts"]["reseeds"],
                     "matings": r["counts"]["matings"],
                     "miscarriages": r["counts"]["miscarriages"],
                     "deaths": r["counts"]["deaths"],
                     "population_min": min(c["population"] for c in census),
                     "population_max": max(c["population"] for c in census),
                     "population_mean": float(np.mean([c["population"] for c in census])),
                     "births_per_100s": _per_window(r, "birth"),
                     "reseeds_per_100s": _per_window(r, "reseed")})
    return {"seeds": len(reports), "runs": rows}


def _per_window(report: dict[str, Any], kind: str, window_s: float = 100.0) -> list[int]:
    """Events of ``kind`` per ``window_s`` of simulated time (births of robots born of a
    mating; reseeds)."""
    end = report["census"][-1]["time_s"] if report["census"] else 0.0
    counts = [0] * max(1, int(np.ceil(end / window_s)))
    for event in report["events"]:
        origin_ok = kind != "birth" or event["detail"].get("origin") == "birth"
        if event["kind"] == kind and origin_ok and event["time_s"] > 0.0:
            counts[min(int(event["time_s"] // window_s), len(counts) - 1)] += 1
    return counts


def plot(scheme: str, summary: dict[str, Any], reports: list[dict[str, Any]], png: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if scheme == "central":
        figure, axes = plt.subplots(figsize=(6.0, 3.8))
        windows = summary["windows"]
        x = np.arange(1, len(windows) + 1) * 10
        for w, row in enumerate(windows):
            axes.scatter([x[w]] * len(row["per_seed"]), row["per_seed"], s=8, color="0.6")
        axes.plot(x, [r["median"] for r in windows], "o-", label="median over seeds")
        axes.fill_between(x, [r["q1"] for r in windows], [r["q3"] for r in windows],
                          alpha=0.25, label="interquartile range")
        axes.set_xlabel("births (end of a window of 10)")
        axes.set_ylabel("population median speed (cm/s)")
        axes.set_title(f"Central selection in one arena, {summary['seeds']} seeds")
        axes.legend()
    else:
        figure, (top, bottom) = plt.subplots(2, 1, figsize=(6.0, 5.5), sharex=True)
        for r in reports:
            census = r["census"]
            top.plot([c["time_s"] for c in census], [c["population"] for c in census])
        top.set_ylabel("robots alive")
        top.set_title("Autonomous reproduction in one arena")
        run = summary["runs"][0]
        edges = np.arange(len(run["births_per_100s"])) * 100.0
        bottom.bar(edges + 25, run["births_per_100s"], width=45, label="births (matings)")
        bottom.bar(edges + 75, run["reseeds_per_100s"], width=45, label="reseeded robots")
        bottom.set_xlabel("simulated time (s)")
        bottom.set_ylabel("per 100 s")
        bottom.legend()
    figure.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(png, dpi=120)
    plt.close(figure)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("scheme", choices=sorted(CONFIGS))
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=ROOT / "runs" / "science")
    args = parser.parse_args()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        runs = list(pool.map(run_one, [args.scheme] * len(args.seeds), args.seeds,
                             [args.out] * len(args.seeds)))
    reports = [arena_report(run) for run in runs]
    summary = (central_summary(reports) if args.scheme == "central"
               else autonomous_summary(reports))
    results = ROOT / "benchmarks" / "results"
    results.mkdir(parents=True, exist_ok=True)
    (results / f"arena_{args.scheme}.json").write_text(json.dumps(summary, indent=1) + "\n")
    plot(args.scheme, summary, reports, results / f"arena_{args.scheme}.png")
    print(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
