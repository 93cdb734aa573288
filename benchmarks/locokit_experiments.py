"""All LocoKit experiments of paper 000 in one run (the numbers of docs/results.md).

    python benchmarks/locokit_experiments.py [--out locokit_results.json] [--rrd life.rrd]
                                             [--iterations 100] [--trials 5] [--workers K]

Runs ``tol locokit learn``, ``failure`` (both failures, ``--trials`` lives each) and ``legs``
with the same budgets, prints their tables and the wall time of each, and writes all results as
one JSON file.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from concurrent.futures import Executor
from pathlib import Path
from typing import Any

from bodies.locokit import quadruped_plan
from ecosystem.cli.locokit import format_table
from ecosystem.runs.executors import open_executor
from ecosystem.studies.locokit import experiments as lk


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("locokit_results.json"))
    parser.add_argument("--rrd", default=None, help="Rerun recording of the first learning life")
    defaults = lk.GaitBudget()
    parser.add_argument("--iterations", type=int, default=defaults.iterations)
    parser.add_argument("--failure-iterations", type=int, default=defaults.failure_iterations)
    parser.add_argument("--trials", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=None, help="worker processes (all cores)")
    args = parser.parse_args()
    budget = lk.GaitBudget(iterations=args.iterations,
                           failure_iterations=args.failure_iterations)
    plan = quadruped_plan()
    results: dict[str, object] = {}
    steps: dict[str, Callable[[Executor | None], dict[str, Any]]] = {
        "learn": lambda executor: lk.learning_experiment(
            plan, trials=args.trials, seed=args.seed, budget=budget, rrd_path=args.rrd,
            executor=executor),
        "failure": lambda executor: lk.failure_experiment(
            plan, trials=args.trials, seed=args.seed, budget=budget, executor=executor),
        "legs": lambda executor: lk.legs_experiment(seed=args.seed, gait_budget=budget,
                                                    executor=executor),
    }
    for name, step in steps.items():
        started = time.perf_counter()
        with open_executor("local", workers=args.workers) as executor:
            result = step(executor)
        wall = time.perf_counter() - started
        results[name] = {**result, "wall_s": wall}
        print(f"== {name} ({wall:.0f} s)\n{format_table(result)}\n", flush=True)
    args.out.write_text(json.dumps(results, indent=2))
    print(f"results written to {args.out}")


if __name__ == "__main__":
    main()
