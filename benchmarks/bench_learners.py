"""Benchmark: best speed (cm/s) after N evaluations of T seconds, for every learner, on gecko and
spider, several seeds (the table gives the median and interquartile range over them), with wall
times.

    python benchmarks/bench_learners.py --evaluations 100 --seconds 30 --seeds 1 2 3 4 5 \\
        --workers 2 --json benchmarks/results/learners.json > benchmarks/results/learners.md

Every (body, learner, seed) run is one task of a local process pool of ``--workers`` processes;
inside a task the learning runs its episodes one after the other (sequential learners such as the
(1+1)-ES or RL PoWER cannot use more than one core, whole runs can). Each run is exactly what
``tol learn BODY --brain B --learner L --evaluations N --seconds T --seed S`` does (the same
defaults, :func:`ecosystem.life.learner_setup.prepare_infancy`), with brain ``cpg`` for vector
learners and ``cppn-cpg`` for ``neat``. The JSON file is rewritten after every finished run, and
``--resume`` skips the runs it already holds, so an interrupted benchmark loses nothing;
``--table-only`` prints the table of the runs in the JSON file without running any.
Markdown goes to stdout, progress to stderr.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from concurrent.futures import as_completed
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script from a checkout without `pip install -e .`
    sys.path.insert(0, str(ROOT))

BODIES = ("gecko", "spider")
CPPN_BRAIN = "cppn-cpg"
DIRECT_BRAIN = "cpg"


@dataclass(frozen=True, kw_only=True)
class Job:
    body: str
    learner: str
    seed: int
    evaluations: int
    seconds: float

    @property
    def brain(self) -> str:
        from learners import CPPN_LEARNERS

        return CPPN_BRAIN if self.learner in CPPN_LEARNERS else DIRECT_BRAIN

    @property
    def key(self) -> str:
        return f"{self.body}/{self.learner}/{self.seed}"


def run_job(job: Job) -> dict[str, Any]:
    """One learning run (in a worker process); its numbers as a JSON-able dict."""
    from bodies.library import reference_plan
    from brains import make_brain
    from ecosystem.life.infancy import learn
    from ecosystem.life.learner_setup import prepare_infancy
    from ecosystem.sim.episode import EpisodeSettings

    plan = reference_plan(job.body)
    setup = prepare_infancy(
        job.learner, make_brain(job.brain, plan), seed=job.seed, evaluations=job.evaluations
    )
    result = learn(
        plan,
        setup.brain,
        setup.learner,
        evaluations=job.evaluations,
        episode=EpisodeSettings(seconds=job.seconds),
        initial=setup.initial,
    )
    outcome = result.best_outcome
    return {
        **asdict(job),
        "brain": job.brain,
        "initial_fitness": result.initial_fitness,
        "best_fitness": result.best_fitness,
        "best_speed_cm_s": float(outcome.terms["speed_cm_s"]) if outcome is not None else None,
        "wall_s": result.wall_s,
        "curve": list(result.curve),
    }


DETERMINISTIC = frozenset({"surrogate"})
"""Learners that draw no random number (the surrogate's Taguchi design and response surface): with
deterministic episodes every seed gives the same run, so the table gives its one number once."""


def markdown_table(runs: list[dict[str, Any]], bodies: list[str], learners: list[str]) -> str:
    """Rows: learners; per body the median best speed (cm/s) over the seeds with its
    interquartile range and the number of seeds, and the median wall time of a run."""

    header = "| learner | " + " | ".join(
        f"{b} best speed cm/s: median [IQR] (seeds) | {b} wall s/run" for b in bodies
    ) + " |"
    lines = [header, "|" + " --- |" * (1 + 2 * len(bodies))]
    for learner in learners:
        cells = [learner]
        for body in bodies:
            mine = [r for r in runs if r["learner"] == learner and r["body"] == body]
            speeds = [r["best_speed_cm_s"] for r in mine if r["best_speed_cm_s"] is not None]
            if not speeds:
                cells += ["not run", "-"]
                continue
            cells.append(_speed_cell(learner, speeds, sorted(r["seed"] for r in mine)))
            cells.append(f"{statistics.median(r['wall_s'] for r in mine):.0f}")
        lines.append("| " + " | ".join(cells) + " |")
    born = [
        f"{body} {statistics.fmean(values):.2f} cm/s"
        for body in bodies
        if (values := [r["initial_fitness"] for r in runs if r["body"] == body
                       and r["brain"] == DIRECT_BRAIN])
    ]
    if born:
        lines.append("")
        lines.append(f"Born gait (the CPG's initial parameters, evaluation 1): {', '.join(born)}.")
    return "\n".join(lines)


def _speed_cell(learner: str, speeds: list[float], seeds: list[int]) -> str:
    """Median [q1, q3] (n); one number for a deterministic learner whose seeds all agree."""
    from ecosystem.runs.replicate_statistics import spread

    if learner in DETERMINISTIC and len(set(speeds)) == 1:
        listed = ", ".join(map(str, seeds))
        return f"{speeds[0]:.2f} (no randomness: seeds {listed} give this same run)"
    s = spread(speeds)
    return f"{s.median:.2f} [{s.q1:.2f}, {s.q3:.2f}] ({s.n})"


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    from learners import LEARNER_NAMES

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bodies", nargs="+", default=list(BODIES))
    parser.add_argument("--learners", nargs="+", default=list(LEARNER_NAMES))
    parser.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3])
    parser.add_argument("--evaluations", type=int, default=100)
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", type=Path, default=Path("benchmarks/results/learners.json"))
    parser.add_argument("--resume", action="store_true", help="skip runs already in --json")
    parser.add_argument(
        "--table-only", action="store_true", help="print the table of the runs in --json, run none"
    )
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    from ecosystem.runs.executors import make_executor

    args = parse_args(argv)
    jobs = [
        Job(body=b, learner=learner, seed=s, evaluations=args.evaluations, seconds=args.seconds)
        for s in args.seeds
        for b in args.bodies
        for learner in args.learners
    ]
    runs: list[dict[str, Any]] = []
    if args.resume and args.json.is_file():
        runs = json.loads(args.json.read_text(encoding="utf-8"))["runs"]
    if args.table_only:
        runs = json.loads(args.json.read_text(encoding="utf-8"))["runs"]
        print(markdown_table(runs, args.bodies, args.learners))
        return 0
    done = {f"{r['body']}/{r['learner']}/{r['seed']}" for r in runs}
    todo = [job for job in jobs if job.key not in done]
    started = time.perf_counter()
    with make_executor("local", workers=args.workers) as executor:
        futures = {executor.submit(run_job, job): job for job in todo}
        for count, future in enumerate(as_completed(futures), start=1):
            runs.append(future.result())
            _write(args, runs, time.perf_counter() - started)
            job = futures[future]
            print(f"[{count}/{len(todo)}] {job.key}: {runs[-1]['best_speed_cm_s']:.2f} cm/s "
                  f"({runs[-1]['wall_s']:.0f} s)", file=sys.stderr)
    print(f"command: python benchmarks/bench_learners.py {' '.join(sys.argv[1:])}\n")
    print(markdown_table(runs, args.bodies, args.learners))
    return 0


def _write(args: argparse.Namespace, runs: list[dict[str, Any]], wall_s: float) -> None:
    args.json.parent.mkdir(parents=True, exist_ok=True)
    payload = {
        "evaluations": args.evaluations,
        "seconds": args.seconds,
        "workers": args.workers,
        "session_wall_s": wall_s,
        "runs": sorted(runs, key=lambda r: (r["body"], r["learner"], r["seed"])),
    }
    args.json.write_text(json.dumps(payload, indent=1), encoding="utf-8")


if __name__ == "__main__":
    sys.exit(main())
