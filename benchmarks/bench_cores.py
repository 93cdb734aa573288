"""Benchmark: how much faster 2 processes step PyBullet than 1 on this machine (its own limit).

    python benchmarks/bench_cores.py [--processes 1 2] [--episodes 6] [--seconds 30] [--rounds 3]
                                     [--json OUT]

The ceiling for any parallel speed-up of the project's evaluations is how well the machine runs
that many physics loops at once. Each of ``k`` processes (started and warmed up before the clock
starts, then released together by a barrier) runs ``--episodes`` raw gecko episodes: the body
built and settled, then stepped with precomputed joint targets through
``setJointMotorControlArray`` and nothing else in Python (``bench_episode.py``'s ``raw``: the
physics does an episode's work, no brain, no project code in the loop). Throughput is
``k x episodes / wall``; the speed-up is throughput over the 1-process throughput of the same
round (settings alternate within each round). On a machine whose cores are independent the
2-process speed-up is close to 2; virtual CPUs that share a physical core or its caches give less,
and nothing the project does can beat that number.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import statistics
import sys
import time
from multiprocessing.synchronize import Barrier
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from anywhere, no install


def _targets(seconds: float) -> tuple[Any, list[list[float]], Any]:
    """The gecko plan, its CPG targets for ``seconds`` (one row per control step), settings."""
    from bench_episode import controller_targets

    from bodies.library import reference_plan
    from brains import make_brain
    from ecosystem.sim.episode import EpisodeSettings

    plan = reference_plan("gecko")
    settings = EpisodeSettings(seconds=seconds)
    brain = make_brain("cpg", plan)
    parameters = brain.initial_parameters(np.random.default_rng(1))
    targets = controller_targets(plan, lambda: brain.controller(parameters), settings)
    return plan, targets.tolist(), settings


def _process(barrier: Barrier, episodes: int, seconds: float, out: Any) -> None:
    """One process: warm up (imports, targets, one episode), wait for the others, run, report."""
    os.environ["OPENBLAS_NUM_THREADS"] = "1"
    from bench_episode import time_raw

    plan, targets, settings = _targets(seconds)
    time_raw(plan, targets, settings)
    barrier.wait()
    started = time.perf_counter()
    for _ in range(episodes):
        time_raw(plan, targets, settings)
    out.put(time.perf_counter() - started)


def run_round(processes: int, episodes: int, seconds: float) -> float:
    """Episodes per second of ``processes`` processes stepping at once."""
    context = multiprocessing.get_context("spawn")
    barrier = context.Barrier(processes)
    out = context.Queue()
    workers = [context.Process(target=_process, args=(barrier, episodes, seconds, out))
               for _ in range(processes)]
    for worker in workers:
        worker.start()
    walls = [out.get() for _ in workers]
    for worker in workers:
        worker.join()
    return processes * episodes / max(walls)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--processes", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--episodes", type=int, default=6)
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    rates: dict[int, list[float]] = {k: [] for k in args.processes}
    speedups: dict[int, list[float]] = {k: [] for k in args.processes}
    for _ in range(args.rounds):
        round_rates = {k: run_round(k, args.episodes, args.seconds) for k in args.processes}
        for k, rate in round_rates.items():
            rates[k].append(rate)
            speedups[k].append(rate / round_rates[args.processes[0]])
    rows = [{"processes": k, "episodes_per_s": statistics.median(rates[k]),
             "speedup": statistics.median(speedups[k]),
             "speedup_range": [min(speedups[k]), max(speedups[k])]} for k in args.processes]
    load = os.getloadavg()[0]
    print(f"(raw {args.seconds:g}-s gecko episodes, {args.episodes} per process, "
          f"{args.rounds} rounds, load average at the end {load:.1f})")
    for row in rows:
        low, high = row["speedup_range"]
        print(f"  {row['processes']} process(es): {row['episodes_per_s']:.2f} episodes/s, "
              f"x{row['speedup']:.2f} ({low:.2f}-{high:.2f})")
    if args.json is not None:
        args.json.write_text(json.dumps({"rows": rows, "load_average_1min": load,
                                         "episodes": args.episodes, "seconds": args.seconds,
                                         "rounds": args.rounds}, indent=2) + "\n")


if __name__ == "__main__":
    main()
