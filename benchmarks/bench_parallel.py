"""Benchmark: evaluations per second with 1 and 2 local workers and 4 Dask workers, side by side.

    python benchmarks/bench_parallel.py [--rounds 3] [--workloads learn evolve]
                                        [--settings ...] [--json OUT]
    python benchmarks/bench_parallel.py --summarize OUT    (the tables of earlier runs again)

Two workloads, each run exactly as a user runs it (a fresh ``tol`` process per measurement):

* ``learn``: ``tol learn gecko --brain cpg --learner cmaes --evaluations 100 --seconds 30 --json``
  (CMA-ES asks batches of 15 candidates: the batch evaluator spreads each batch);
* ``evolve``: ``tol evolve --run DIR --set recording.rrd=false`` (the default experiment: 36
  lives of 12 RL PoWER episodes of 4 s; a generation's 6 lives spread over the workers in
  parts, the most work left first; the recording, written after the run by one process, is
  left out).

Each with ``--workers 1``, ``--workers 2`` and ``--executor dask --workers 4`` (a Dask
``LocalCluster`` of 4 single-threaded workers: on a 2-core machine it shows the Dask path and
over-subscription, not 4 cores). The settings alternate within every round, so a change of the
machine's speed hits them alike. Reported per setting (medians over rounds):

* the wall time of the whole command (start to exit: imports, pool start, work) and the *run*'s
  own: the learning loop's ``wall_s`` (its JSON), or an evolution's first conception to its last
  life's end (its store); evaluations per second and the speed-up over 1 worker of both;
* the CPU seconds per evaluation of the command and all its processes (read from ``/proc`` every
  0.1 s while it runs): what the parallel settings add in work;
* the 2-worker *ceiling* of each workload: the speed-up its barriers leave when communication
  and start-up cost nothing (CMA-ES's batches of 15 on 2 workers; for evolve, half of each
  generation's lives or its longest life, timed in the 1-worker runs; and, for comparison,
  what whole lives started longest first would leave);
* the machine's own limit, measured at the start of every round (``bench_cores.py``): raw
  PyBullet stepping of the gecko in 2 processes against 1. On a virtual machine whose cores
  share their host with others this varies from round to round; the project's speed-up can
  only be judged against it.
* *steady* rounds: before every command and after a round's last, a short probe times raw
  stepping in 2 processes at once (``--probe-episodes`` each). A round is steady when all its
  probes lie within ``--steady-tolerance`` (5 %) of each other: the machine's speed did not
  change while its settings ran, so their paired speed-up is this code's, not the host's.
  The paired speed-up over the steady rounds is reported beside that over all rounds.

Results do not depend on the settings (checked: same curve / same stored individuals).
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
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
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT))
from bench_cores import run_round  # noqa: E402  (the benchmarks folder is no package)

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
    run_s: float
    """The work's own wall time: the command's, less its start-up (imports) and its exit."""
    cpu_s: float
    fingerprint: str
    ceiling_2: float
    """The speed-up 2 workers could reach on this work with free communication and start-up:
    what its barriers leave (see :func:`learn_ceiling` and :func:`evolve_ceiling`)."""
    ceiling_2_longest_first: float | None = None
    """For evolve, what whole lives started longest first, each on the first free worker, would
    leave (:func:`evolve_whole_lives_ceiling`); for learn, whose episodes take alike, the same as
    ``ceiling_2``; None in files of older runs."""
    round_index: int | None = None
    """The round it ran in (None in files of older runs)."""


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
                       evaluations=int(report["evaluations"]), run_s=float(report["wall_s"]),
                       cpu_s=cpu, fingerprint=json.dumps(report["curve"]),
                       ceiling_2=(ceiling := learn_ceiling(int(report["evaluations"]))),
                       ceiling_2_longest_first=ceiling)


def learn_ceiling(evaluations: int) -> float:
    """CMA-ES's batches are barriers: a batch of ``b`` episodes takes ``ceil(b / 2)`` episode
    times on 2 workers. Its popsize is cma's default ``4 + floor(3 ln n)`` for the gecko CPG's
    ``n`` parameters (49: 15, an odd batch, so one worker waits one episode per batch)."""
    from bodies.library import reference_plan
    from brains import make_brain

    n = make_brain("cpg", reference_plan("gecko")).n_parameters
    popsize = 4 + math.floor(3 * math.log(n))
    batches = [popsize] * (evaluations // popsize) + [evaluations % popsize]
    return sum(batches) / sum(math.ceil(b / 2) for b in batches)


def evolve_ceiling(lives: list[tuple[int, float]]) -> float:
    """A generation is a barrier: its lives (``(generation, wall_s)`` of each) run in parts
    that any worker may take, but each life's parts one after the other, so on 2 workers a
    generation takes at least half its lives' sum and at least its longest life; the ceiling is
    the sum of the lives over the sum of those makespans."""
    total = makespans = 0.0
    for _, group in itertools.groupby(lives, key=lambda life: life[0]):
        walls = [wall for _, wall in group]
        total += sum(walls)
        makespans += max(sum(walls) / 2, max(walls))
    return total / makespans


def evolve_whole_lives_ceiling(lives: list[tuple[int, float]]) -> float:
    """What whole lives (one task each) leave when each generation's start longest first, each
    on the worker that is free first (list scheduling): the limit of the scheduling before
    lives ran in parts, for comparison."""
    total = makespans = 0.0
    for _, group in itertools.groupby(lives, key=lambda life: life[0]):
        loads = [0.0, 0.0]
        for wall in sorted((wall for _, wall in group), reverse=True):
            total += wall
            loads[loads.index(min(loads))] += wall
        makespans += max(loads)
    return total / makespans


def run_evolve(setting: list[str], scratch: Path) -> Measurement:
    directory = scratch / f"run-{time.monotonic_ns()}"
    wall, cpu, _ = run_timed([*TOL, "evolve", "--run", str(directory), "--set",
                              "recording.rrd=false", *setting])
    connection = sqlite3.connect(directory / "run.sqlite")
    try:
        rows = connection.execute(
            "SELECT id, evaluations, fitness, curve, generation, wall_s, born_at, finished_at "
            "FROM individuals ORDER BY id").fetchall()
    finally:
        connection.close()
    run_s = max(r[7] for r in rows) - min(r[6] for r in rows)
    return Measurement(workload="evolve", setting="", wall_s=wall,
                       evaluations=sum(int(r[1]) for r in rows), run_s=run_s, cpu_s=cpu,
                       fingerprint=json.dumps([[r[0], r[2], r[3]] for r in rows]),
                       ceiling_2=evolve_ceiling(lives := [(int(r[4]), float(r[5])) for r in rows]),
                       ceiling_2_longest_first=evolve_whole_lives_ceiling(lives))


RUNNERS = {"learn": run_learn, "evolve": run_evolve}


def _environment() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def raw_speedup(episodes: int) -> float:
    """The machine's own 2-process speed-up now: raw PyBullet stepping of the gecko (30-s
    episodes, ``episodes`` per process) in 2 processes over 1 (``bench_cores.py``)."""
    one = run_round(1, episodes, 30.0)
    return run_round(2, episodes, 30.0) / one


@dataclass(kw_only=True)
class Machine:
    """What the benchmark measured of the machine itself, per round."""

    raw_episodes: int
    """Raw 30-s episodes per process of each round's 2-over-1 speed-up (0: not measured)."""
    probe_episodes: int
    """Raw 30-s episodes per process of each steadiness probe (0: no probes)."""
    raw: list[float]
    """Per round: raw stepping's speed-up, 2 processes over 1."""
    probes: list[list[float]]
    """Per round: episodes per second of 2 processes, before every command and at its end."""

    def probe(self) -> list[float]:
        """A probe's reading appended to the current round's (none without probes)."""
        if self.probe_episodes:
            self.probes[-1].append(run_round(2, self.probe_episodes, 30.0))
        return self.probes[-1]


def measure(
    workloads: list[str], settings: list[str], rounds: int, machine: Machine
) -> list[Measurement]:
    """Every workload x setting, the settings alternating within each round; each round starts
    with the machine's raw 2-process speed-up (unless ``machine.raw_episodes`` is 0) and probes
    the machine's speed before every command and at the round's end."""
    results: list[Measurement] = []
    with tempfile.TemporaryDirectory(prefix="bench-parallel-") as scratch:
        for index in range(rounds):
            if machine.raw_episodes:
                machine.raw.append(raw_speedup(machine.raw_episodes))
                print(f"  raw PyBullet, 2 processes over 1: {machine.raw[-1]:.2f}x",
                      file=sys.stderr)
            machine.probes.append([])
            for workload in workloads:
                for name in settings:
                    machine.probe()
                    one = RUNNERS[workload](SETTINGS[name], Path(scratch))
                    results.append(Measurement(**{**asdict(one), "setting": name,
                                                  "round_index": index}))
                    print(f"  {workload:6s} {name:30s} {one.wall_s:7.1f} s wall "
                          f"{one.cpu_s:7.1f} s cpu", file=sys.stderr)
            readings = machine.probe()
            if readings:
                print(f"  probes, raw episodes/s of 2 processes: "
                      f"{', '.join(f'{r:.2f}' for r in readings)}", file=sys.stderr)
    return results


def steady_rounds(probes: list[list[float]], tolerance: float) -> set[int]:
    """The rounds whose probes all lie within ``tolerance`` (a fraction) of each other."""
    return {index for index, readings in enumerate(probes)
            if readings and max(readings) <= (1.0 + tolerance) * min(readings)}


def summarize(results: list[Measurement], steady: set[int] | None = None) -> list[dict[str, Any]]:
    """Per workload and setting: median wall and run times, evaluations per second, speed-ups
    over 1 worker (of the whole command and of the run alone; and *paired*: the median, over
    the rounds, of the whole command's speed-up within one round, which a drift of the
    machine's speed between rounds does not touch; the same over the ``steady`` rounds), and
    the 2-worker ceiling (from the 1-worker runs, whose lives' times no other worker
    disturbs)."""
    rows: list[dict[str, Any]] = []
    for workload in dict.fromkeys(r.workload for r in results):
        mine = [r for r in results if r.workload == workload]
        same = len({r.fingerprint for r in mine}) == 1
        settings = [name for name in SETTINGS if any(r.setting == name for r in mine)]
        base = [r for r in mine if r.setting == settings[0]]
        base_wall = statistics.median(r.wall_s for r in base)
        base_run = statistics.median(r.run_s for r in base)
        for setting in settings:
            runs = [r for r in mine if r.setting == setting]
            wall = statistics.median(r.wall_s for r in runs)
            run = statistics.median(r.run_s for r in runs)
            rows.append({
                "workload": workload, "setting": setting, "rounds": len(runs),
                "wall_s": wall, "wall_s_range": [min(r.wall_s for r in runs),
                                                 max(r.wall_s for r in runs)],
                "run_s": run,
                "evaluations": runs[0].evaluations,
                "evaluations_per_s": runs[0].evaluations / wall,
                "run_evaluations_per_s": runs[0].evaluations / run,
                "speedup_over_1": base_wall / wall,
                "run_speedup_over_1": base_run / run,
                "paired_speedup_over_1": statistics.median(paired := [
                    one.wall_s / other.wall_s for one, other in zip(base, runs, strict=True)]),
                "paired_speedup_range": [min(paired), max(paired)],
                **_steady_paired(base, runs, steady),
                "ceiling_2_workers": statistics.median(r.ceiling_2 for r in base),
                "ceiling_2_workers_longest_first": _median_or_none(
                    [r.ceiling_2_longest_first for r in base]),
                "cpu_s_per_evaluation": statistics.median(r.cpu_s for r in runs)
                / runs[0].evaluations,
                "same_results_in_every_setting": same,
            })
    return rows


def _steady_paired(
    base: list[Measurement], runs: list[Measurement], steady: set[int] | None
) -> dict[str, Any]:
    """The paired speed-ups of the steady rounds: how many, their median and range."""
    if steady is None:
        return {}
    paired = [one.wall_s / other.wall_s for one, other in zip(base, runs, strict=True)
              if one.round_index in steady]
    run_paired = [one.run_s / other.run_s for one, other in zip(base, runs, strict=True)
                  if one.round_index in steady]
    return {"steady_rounds": len(paired),
            "steady_paired_speedup_over_1": statistics.median(paired) if paired else None,
            "steady_paired_speedup_range": [min(paired), max(paired)] if paired else None,
            "steady_paired_run_speedup_over_1": (statistics.median(run_paired)
                                                 if run_paired else None)}


def _median_or_none(values: list[float | None]) -> float | None:
    """The median of ``values``, or None if one is missing (files of older runs)."""
    known = [v for v in values if v is not None]
    return statistics.median(known) if known and len(known) == len(values) else None


def markdown(rows: list[dict[str, Any]], load: float) -> str:
    lines = [f"(load average at the end {load:.1f})", "",
             "| workload | setting | wall s (range) | run s | evaluations/s (run) | x 1 worker "
             "(run) | x 1 worker, paired (range) | CPU s/evaluation |",
             "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for r in rows:
        low, high = r["wall_s_range"]
        paired_low, paired_high = r["paired_speedup_range"]
        lines.append(f"| {r['workload']} | {r['setting']} | {r['wall_s']:.1f} "
                     f"({low:.1f}-{high:.1f}) | {r['run_s']:.1f} | "
                     f"{r['evaluations_per_s']:.2f} ({r['run_evaluations_per_s']:.2f}) | "
                     f"{r['speedup_over_1']:.2f} ({r['run_speedup_over_1']:.2f}) | "
                     f"{r['paired_speedup_over_1']:.2f} ({paired_low:.2f}-{paired_high:.2f}) | "
                     f"{r['cpu_s_per_evaluation']:.3f} |")
    ceilings = {r["workload"]: r["ceiling_2_workers"] for r in rows}
    lines += ["", "2-worker ceilings left by the barriers: " + ", ".join(
        f"{workload} {value:.3f}x" for workload, value in ceilings.items())]
    in_order = {r["workload"]: r["ceiling_2_workers_longest_first"] for r in rows
                if r.get("ceiling_2_workers_longest_first") is not None}
    if in_order:
        lines += ["... with whole lives started longest first (evolve): " + ", ".join(
            f"{workload} {value:.3f}x" for workload, value in in_order.items())]
    return "\n".join(lines + _steady_lines(rows))


def _steady_lines(rows: list[dict[str, Any]]) -> list[str]:
    """The paired speed-ups over the steady rounds, one line per setting after the first."""
    lines, references = [], set()
    for r in rows:
        if r["workload"] not in references:  # the first setting: the reference
            references.add(r["workload"])
            continue
        if r.get("steady_rounds") is None:
            continue
        if r["steady_paired_speedup_over_1"] is None:
            lines.append(f"{r['workload']}, {r['setting']}: no steady round")
            continue
        low, high = r["steady_paired_speedup_range"]
        lines.append(f"{r['workload']}, {r['setting']}: x 1 worker, paired over "
                     f"{r['steady_rounds']} steady round(s): "
                     f"{r['steady_paired_speedup_over_1']:.3f} ({low:.3f}-{high:.3f}), run "
                     f"{r['steady_paired_run_speedup_over_1']:.3f}")
    return ["", *lines] if lines else []


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--workloads", nargs="+", choices=tuple(RUNNERS), default=list(RUNNERS))
    parser.add_argument("--settings", nargs="+", choices=tuple(SETTINGS), default=list(SETTINGS),
                        help="which settings (the first is the reference of the speed-ups)")
    parser.add_argument("--raw-episodes", type=int, default=3,
                        help="raw 30-s episodes per process for the machine's own speed-up "
                        "measured in every round (0: not measured)")
    parser.add_argument("--probe-episodes", type=int, default=2,
                        help="raw 30-s episodes per process of each steadiness probe (0: none)")
    parser.add_argument("--steady-tolerance", type=float, default=0.05,
                        help="how far a steady round's probes may differ (a fraction)")
    parser.add_argument("--json", type=Path, default=None, help="write the results here")
    parser.add_argument("--summarize", type=Path, default=None, metavar="JSON",
                        help="summarize the runs of an earlier --json file again (no runs)")
    args = parser.parse_args()
    machine = Machine(raw_episodes=args.raw_episodes, probe_episodes=args.probe_episodes,
                      raw=[], probes=[])
    if args.summarize is not None:
        earlier = json.loads(args.summarize.read_text())  # runs in the order they ran
        results = [Measurement(**run) for run in earlier["runs"]]
        machine.raw = earlier["raw_2_process_speedup_per_round"]
        machine.probes = earlier.get("probe_episodes_per_s_per_round", [])
    else:
        results = measure(args.workloads, args.settings, args.rounds, machine)
    steady = (steady_rounds(machine.probes, args.steady_tolerance)
              if any(machine.probes) else None)
    rows = summarize(results, steady)
    load = earlier["load_average_1min"] if args.summarize is not None else os.getloadavg()[0]
    print(markdown(rows, load))
    if machine.raw:
        print(f"\nraw PyBullet stepping, 2 processes over 1, per round: "
              f"{', '.join(f'{x:.2f}' for x in machine.raw)} "
              f"(median {statistics.median(machine.raw):.2f}x)")
    if steady is not None:
        print(f"steady rounds (probes within {args.steady_tolerance:.0%}): "
              f"{sorted(index + 1 for index in steady)} of {len(machine.probes)}")
    if args.json is not None:
        args.json.write_text(json.dumps({
            "rows": rows, "runs": [asdict(r) for r in results],
            "raw_2_process_speedup_per_round": machine.raw,
            "probe_episodes_per_s_per_round": machine.probes,
            "steady_tolerance": args.steady_tolerance,
            "load_average_1min": load}, indent=2) + "\n")


if __name__ == "__main__":
    main()
