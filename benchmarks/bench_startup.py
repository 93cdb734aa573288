"""Benchmark: what a ``tol`` command costs outside its work (start-up and exit).

    python benchmarks/bench_startup.py [--rounds 10] [--workers 1 2] [--json OUT]

Every command pays the interpreter's start, its imports and its exit, whatever its work; with
several workers that time is not shared out, so it bounds the whole command's speed-up
(``bench_parallel.py``). Each round runs, as fresh processes in turn:

* ``python``: ``python -c pass``, the interpreter alone;
* ``imports``: the modules ``tol learn`` with the CPG brain and CMA-ES needs (the simulator,
  the learning loop, cma as ``tol`` imports it: :mod:`ecosystem.runs.lean_cma`), then ``os._exit``,
  so no shutdown: the floor of any learn command in Python;
* ``learn, W workers``: ``tol learn gecko --brain cpg --learner cmaes --evaluations 2 --seconds
  0.05 --json --workers W`` as installed (:func:`ecosystem.cli.main.entry`), and the same
  through :func:`ecosystem.cli.main.main` without freezing the collector before the
  interpreter's shutdown (``collector not frozen``). Its *outside* time is the whole command
  less the learning run that its JSON reports (``wall_s``), until the process exits.

Each command is timed until its process exits and until its stdout closes (what a pipe waits
for). Times are medians (and minima) over rounds, in seconds; the settings alternate within each
round, so a drift of the machine's speed enters them all alike.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
LEARN = ["learn", "gecko", "--brain", "cpg", "--learner", "cmaes", "--evaluations", "2",
         "--seconds", "0.05", "--json"]
LEARN_IMPORTS = ("import os, ecosystem.life.infancy, ecosystem.life.learner_setup, "
                 "ecosystem.sim.episode, ecosystem.runs.executors; "
                 "from ecosystem.runs.lean_cma import keep_cma_import_lean; "
                 "keep_cma_import_lean(); import cma; os._exit(0)")
WITHOUT_FREEZE = "import sys; from ecosystem.cli.main import main; sys.exit(main())"


def settings(workers: list[int]) -> dict[str, list[str]]:
    """Setting name -> command line."""
    python = [sys.executable]
    found = {"python": [*python, "-c", "pass"], "imports": [*python, "-c", LEARN_IMPORTS]}
    for count in workers:
        chosen = [*LEARN, "--workers", str(count)]
        found[f"learn, {count} worker(s)"] = [*python, "-m", "ecosystem.cli.main", *chosen]
        found[f"learn, {count} worker(s), collector not frozen"] = [
            *python, "-c", WITHOUT_FREEZE, *chosen]
    return found


def run_once(command: list[str]) -> tuple[float, float, float | None]:
    """(s until ``command``'s process exits, s until its stdout closes, the learning run's
    ``wall_s`` from its JSON or None). A pipe or ``$(...)`` waits for the second: the output
    closes when the last process holding it ends, a fork server included."""
    started = time.perf_counter()
    environment = {**os.environ, "PYTHONPATH": str(ROOT)}
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, env=environment)
    process.wait()  # the output of these commands is a few kB: it fits the pipe
    exited = time.perf_counter() - started
    stdout = process.stdout.read() if process.stdout is not None else b""
    closed = time.perf_counter() - started
    if process.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} exited with {process.returncode}")
    run_s = json.loads(stdout)["wall_s"] if stdout.strip() else None
    return exited, closed, run_s


def measure(commands: dict[str, list[str]], rounds: int) -> dict[str, dict[str, Any]]:
    """Per setting: every round's times (exit, output closed, outside the run), medians, minima."""
    rows: dict[str, dict[str, list[float]]] = {
        name: {"exit_s": [], "output_closed_s": [], "outside_s": []} for name in commands}
    for round_ in range(rounds):
        for name, command in commands.items():
            exited, closed, run_s = run_once(command)
            rows[name]["exit_s"].append(exited)
            rows[name]["output_closed_s"].append(closed)
            rows[name]["outside_s"].append(exited - (run_s or 0.0))
        print(f"round {round_ + 1}/{rounds} done", file=sys.stderr)
    return {name: {**times, **{f"{key}_median": statistics.median(values)
                               for key, values in times.items()},
                   **{f"{key}_min": min(values) for key, values in times.items()}}
            for name, times in rows.items()}


def table(results: dict[str, dict[str, Any]]) -> str:
    """The results as a Markdown table: medians, minima in brackets, seconds."""
    keys = ("exit_s", "output_closed_s", "outside_s")
    lines = ["| setting | process exit s | output closed s | outside the run s |",
             "| --- | ---: | ---: | ---: |"]
    for name, row in results.items():
        cells = " | ".join(f"{row[key + '_median']:.2f} ({row[key + '_min']:.2f})"
                           for key in keys)
        lines.append(f"| {name} | {cells} |")
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=10)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--json", type=Path, default=None, help="write the results here")
    args = parser.parse_args()
    results = measure(settings(args.workers), args.rounds)
    print(table(results))
    if args.json is not None:
        args.json.write_text(json.dumps({"rounds": args.rounds, "results": results}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
