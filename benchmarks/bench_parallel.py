"""Benchmark: evaluations per second with 1 and 2 local workers and 4 Dask workers, side by side.

    python benchmarks/bench_parallel.py [--rounds 2] [--workloads learn evolve] [--json OUT]

Two workloads, each run exactly as a user runs it (a fresh ``tol`` process per measurement):

* ``learn``: ``tol learn gecko --brain cpg --learner cmaes --evaluations 100 --seconds 30 --json``
  (CMA-ES asks batches of about 16 candidates: the batch evaluator spreads each batch);
* ``evolve``: ``tol evolve --run DIR --set recording.rrd=false`` (the default experiment: 36
  lives of 12 RL PoWER episodes of 4 s; a generation's 6 lives spread over the workers; the
  recording, written after the run by one process, is left out).

Each with ``--workers 1``, ``--workers 2`` and ``--executor dask --workers 4`` (a Dask
``LocalCluster`` of 4 single-threaded workers: on a 2-core machine it shows the Dask path and
over-subscription, not 4 cores). The three settings alternate within every round, so a change of
the machine's load hits them alike; ratios measured that way are fairer than the wall times
themselves when other processes load the machine. Reported per setting: the median over rounds
of the wall time of the whole command (start to exit: imports, pool start, work), the
evaluations it made, evaluations per second, and the speed-up over 1 worker; for ``learn`` also
the learning loop's own wall time (``wall_s`` of its JSON), and the CPU seconds per evaluation of
the command and all its processes (read from ``/proc`` every 0.1 s while it runs: what the
parallel settings add in work, whatever the load). Results do not depend on the settings
(checked: same curve / same stored individuals).
"""

from __future__ import annotations

import argparse
import json
import os
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
TOL = [sys.executable, "-m", "ecosystem.cli.main"]
SETTINGS: dict[str, list[str]] = {
    "1 local worker": ["--workers", "1"],
    "2 local workers": ["--workers", "2"],
    "4 Dask workers (LocalCluster)": ["--executor", "dask", "--workers", "4"],
}
LEARN = ["learn", "gecko", "--brain", "cpg", "--learner", "cmaes", "--evaluations", "100",
         "--seconds", "30", "--json"]


@dataclass(frozen=True, kw_only=True)
class Measurement:
    """One command: its wall time (s), evaluations, and what must not depend on the setting."""

    workload: str
    setting: str
    wall_s: float
    evaluations: int
    inner_wall_s: float | None
    cpu_s: float
    fingerprint: str


TICK_S = 1.0 / os.sysconf("SC_CLK_TCK")


def _process_tree(pid: int) -> list[int]:
    """``pid`` and every process below it, from /proc (children of every thread: Dask starts
    its workers from its event-loop thread)."""
    found, queue = [pid], [pid]
    while queue:
        parent = queue.pop()
        children: list[int] = []
        for listing in Path(f"/proc/{parent}/task").glob("*/children"):
            try:
                children += [int(c) for c in listing.read_text().split()]
            except OSError:
                continue
        found.extend(children)
        queue.extend(children)
    return found


def _cpu_s(pid: int) -> float | None:
    """User + system CPU seconds of process ``pid`` so far (None once it is gone)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None
    return (int(fields[11]) + int(fields[12])) * TICK_S


def run_timed(command: list[str]) -> tuple[float, float, str]:
    """(wall s, CPU s of the process tree, stdout) of ``command``, polling /proc every 0.1 s."""
    started = time.perf_counter()
    with tempfile.TemporaryFile("w+") as out:
        process = subprocess.Popen(command, cwd=ROOT, stdout=out, stderr=subprocess.DEVNULL,
                                   env=_environment())
        cpu: dict[int, float] = {}
        while process.poll() is None:
            for pid in _process_tree(process.pid):
                seen = _cpu_s(pid)
                if seen is not None:
                    cpu[pid] = max(cpu.get(pid, 0.0), seen)
            time.sleep(0.1)
        wall = time.perf_counter() - started
        if process.returncode != 0:
            raise RuntimeError(f"{' '.join(command)} exited with {process.returncode}")
        out.seek(0)
        return wall, sum(cpu.values()), out.read()


def run_learn(setting: list[str], scratch: Path) -> Measurement:
    del scratch
    wall, cpu, stdout = run_timed([*TOL, *LEARN, *setting])
    report = json.loads(stdout)
    return Measurement(workload="learn", setting="", wall_s=wall,
                       evaluations=int(report["evaluations"]), inner_wall_s=float(report["wall_s"]),
                       cpu_s=cpu, fingerprint=json.dumps(report["curve"]))


def run_evolve(setting: list[str], scratch: Path) -> Measurement:
    directory = scratch / f"run-{time.monotonic_ns()}"
    wall, cpu, _ = run_timed([*TOL, "evolve", "--run", str(directory), "--set",
                              "recording.rrd=false", *setting])
    connection = sqlite3.connect(directory / "run.sqlite")
    try:
        rows = connection.execute(
            "SELECT id, evaluations, fitness, curve FROM individuals ORDER BY id").fetchall()
    finally:
        connection.close()
    return Measurement(workload="evolve", setting="", wall_s=wall,
                       evaluations=sum(int(r[1]) for r in rows), inner_wall_s=None, cpu_s=cpu,
                       fingerprint=json.dumps([[r[0], r[2], r[3]] for r in rows]))


RUNNERS = {"learn": run_learn, "evolve": run_evolve}


def _environment() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def measure(workloads: list[str], rounds: int) -> list[Measurement]:
    """Every workload x setting, the settings alternating within each round."""
    results: list[Measurement] = []
    with tempfile.TemporaryDirectory(prefix="bench-parallel-") as scratch:
        for _ in range(rounds):
            for workload in workloads:
                for name, setting in SETTINGS.items():
                    one = RUNNERS[workload](setting, Path(scratch))
                    results.append(Measurement(**{**asdict(one), "setting": name}))
                    print(f"  {workload:6s} {name:30s} {one.wall_s:7.1f} s wall "
                          f"{one.cpu_s:7.1f} s cpu", file=sys.stderr)
    return results


def summarize(results: list[Measurement]) -> list[dict[str, Any]]:
    """Median wall time per workload and setting, evaluations per second, speed-up over 1."""
    rows: list[dict[str, Any]] = []
    for workload in dict.fromkeys(r.workload for r in results):
        mine = [r for r in results if r.workload == workload]
        same = len({r.fingerprint for r in mine}) == 1
        base: float | None = None
        for setting in SETTINGS:
            runs = [r for r in mine if r.setting == setting]
            wall = statistics.median(r.wall_s for r in runs)
            rate = runs[0].evaluations / wall
            base = rate if base is None else base
            inner = [r.inner_wall_s for r in runs if r.inner_wall_s is not None]
            rows.append({
                "workload": workload, "setting": setting, "rounds": len(runs),
                "wall_s": wall, "wall_s_range": [min(r.wall_s for r in runs),
                                                 max(r.wall_s for r in runs)],
                "evaluations": runs[0].evaluations, "evaluations_per_s": rate,
                "speedup_over_1": rate / base,
                "inner_wall_s": statistics.median(inner) if inner else None,
                "cpu_s_per_evaluation": statistics.median(r.cpu_s for r in runs)
                / runs[0].evaluations,
                "same_results_in_every_setting": same,
            })
    return rows


def markdown(rows: list[dict[str, Any]], load: float) -> str:
    lines = [f"(load average at the end {load:.1f})", "",
             "| workload | setting | wall s (range) | evaluations | evaluations/s | x 1 worker "
             "| CPU s/evaluation |",
             "| --- | --- | ---: | ---: | ---: | ---: | ---: |"]
    for r in rows:
        low, high = r["wall_s_range"]
        lines.append(f"| {r['workload']} | {r['setting']} | {r['wall_s']:.1f} "
                     f"({low:.1f}-{high:.1f}) | {r['evaluations']} | "
                     f"{r['evaluations_per_s']:.2f} | {r['speedup_over_1']:.2f} | "
                     f"{r['cpu_s_per_evaluation']:.3f} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--workloads", nargs="+", choices=tuple(RUNNERS), default=list(RUNNERS))
    parser.add_argument("--json", type=Path, default=None, help="write the results here")
    args = parser.parse_args()
    results = measure(args.workloads, args.rounds)
    rows = summarize(results)
    load = os.getloadavg()[0]
    print(markdown(rows, load))
    if args.json is not None:
        args.json.write_text(json.dumps({"rows": rows, "runs": [asdict(r) for r in results],
                                         "load_average_1min": load}, indent=2) + "\n")


if __name__ == "__main__":
    main()
