"""All LocoKit experiments of paper 000 in one run (the numbers of the README).

    python benchmarks/locokit_experiments.py [--out locokit_results.json] [--rrd life.rrd]
                                             [--iterations 50] [--trials 5]

Runs ``tol locokit learn``, ``failure`` (both failures) and ``legs`` with the same budgets,
prints their tables and the wall time of each, and writes all results as one JSON file.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from bodies.locokit import quadruped_plan
from ecosystem.cli.locokit import format_table
from ecosystem.studies.locokit import experiments as lk


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("locokit_results.json"))
    parser.add_argument("--rrd", default=None, help="Rerun recording of the first learning life")
    parser.add_argument("--iterations", type=int, default=50)
    parser.add_argument("--failure-iterations", type=int, default=40)
    parser.add_argument("--trials", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    budget = lk.GaitBudget(iterations=args.iterations,
                           failure_iterations=args.failure_iterations)
    plan = quadruped_plan()
    results: dict[str, object] = {}
    steps = {
        "learn": lambda: lk.learning_experiment(plan, trials=args.trials, seed=args.seed,
                                                budget=budget, rrd_path=args.rrd),
        "failure": lambda: {"experiment": "failure", "runs": [
            lk.failure_experiment(plan, failure, seed=args.seed, budget=budget)
            for failure in lk.FAILURES]},
        "legs": lambda: lk.legs_experiment(seed=args.seed, gait_budget=budget),
    }
    for name, step in steps.items():
        started = time.perf_counter()
        result = step()
        wall = time.perf_counter() - started
        results[name] = {**result, "wall_s": wall}
        print(f"== {name} ({wall:.0f} s)\n{format_table(result)}\n", flush=True)
    args.out.write_text(json.dumps(results, indent=2))
    print(f"results written to {args.out}")


if __name__ == "__main__":
    main()
