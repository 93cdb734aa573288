"""Run the same result commands on two commits side by side and say whether they agree.

Each commit is checked out into a temporary git worktree and its commands run with that tree
first on ``PYTHONPATH`` (so the installed ``tol`` entry point is not used), on this machine, one
after the other. What is compared is what a result is: the JSON a command prints and the rows a
run stores, without wall-clock times, timestamps and paths.

    python benchmarks/compare_commits.py HEAD~1 HEAD
    python benchmarks/compare_commits.py main WORK --only simulate,biped
    python benchmarks/compare_commits.py A B --json results.json

Exit 0 when every command agrees bit for bit, 1 when one differs (its first differences are
printed), 2 on bad arguments. Exact values depend on the machine's BLAS kernel, so both commits
must be run here, on one machine, by one call.
"""

from __future__ import annotations

import argparse
import json
import os
import sqlite3
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parent.parent

# Keys whose values are the machine's wall clock or a path, not a result.
UNSTABLE_KEYS = frozenset(
    {"wall_s", "born_at", "finished_at", "saved_at", "run_dir", "database", "rrd", "path",
     "recording", "report", "seconds_per_generation", "elapsed_s"}
)

BRAINS = ("cpg", "hopf", "sine", "spline", "cppn-cpg", "cppn-spline", "hyperneat")


@dataclass(frozen=True)
class Check:
    """One result to compare: a name, the ``tol`` arguments, and how to read its result."""

    name: str
    group: str
    args: tuple[str, ...]
    read: str = "stdout"  # stdout (one JSON object) | run (SQLite tables of --run DIR)


def checks() -> list[Check]:
    """Every result the comparison covers, in the order they run."""
    found = [
        Check(f"simulate gecko {brain}", "simulate",
              ("simulate", "gecko", "--brain", brain, "--seconds", "30", "--seed", "1", "--json"))
        for brain in BRAINS
    ]
    found += [
        Check("simulate hexapod ca", "simulate",
              ("simulate", "hexapod", "--brain", "ca", "--seconds", "10", "--seed", "1", "--json")),
        Check("simulate biped walking-engine", "simulate",
              ("simulate", "biped", "--brain", "walking-engine", "--seconds", "10", "--seed", "1",
               "--json")),
        Check("simulate gecko cpg walk fitness", "simulate",
              ("simulate", "gecko", "--brain", "cpg", "--seconds", "10", "--seed", "2",
               "--fitness", "walk", "--json")),
        Check("learn gecko cpg power", "learn",
              ("learn", "gecko", "--brain", "cpg", "--learner", "power", "--evaluations", "12",
               "--seconds", "4", "--seed", "1", "--workers", "1", "--json")),
        Check("biped pattern hand-tuned", "biped", ("biped", "pattern", "--json")),
        Check("hexapod tripod", "hexapod", ("hexapod", "tripod", "--json")),
        Check("hexapod automaton seed 1", "hexapod",
              ("hexapod", "automaton", "--seed", "1", "--generations", "20", "--json")),
        Check("locokit fixed gaits on the boom", "locokit",
              ("locokit", "learn", "--trials", "1", "--iterations", "1", "--seed", "0", "--boom",
               "--json")),
        Check("evolve default", "evolve",
              ("evolve", "--run", "{run}", "--set", "recording.rrd=false"), read="run"),
        Check("arena central", "arena",
              ("arena", "{repo}/experiments/arena_central.toml", "--run", "{run}",
               "--set", "central.births=6", "--no-rrd"), read="run"),
        Check("arena autonomous", "arena",
              ("arena", "{repo}/experiments/arena_autonomous.toml", "--run", "{run}",
               "--set", "autonomous.duration_s=120", "--no-rrd"), read="run"),
    ]
    return found


def stable(value: Any) -> Any:
    """The value without wall-clock times and paths, with JSON text inside it parsed."""
    if isinstance(value, dict):
        return {k: stable(v) for k, v in value.items() if k not in UNSTABLE_KEYS}
    if isinstance(value, list):
        return [stable(v) for v in value]
    if isinstance(value, str) and value[:1] in "[{":
        try:
            return stable(json.loads(value))
        except ValueError:
            return value
    return value


def store_tables(run_dir: Path) -> dict[str, Any]:
    """Every table of the run's SQLite store but checkpoints, rows in key order."""
    found = sorted(run_dir.glob("*.sqlite"))
    if not found:
        return {"error": f"no SQLite store in {run_dir}"}
    tables: dict[str, Any] = {}
    with sqlite3.connect(f"file:{found[0]}?mode=ro", uri=True) as db:
        names = [r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type='table'")]
        for name in sorted(names):
            if "checkpoint" in name or name == "meta":
                continue
            cursor = db.execute(f'SELECT * FROM "{name}" ORDER BY 1')
            columns = [c[0] for c in cursor.description]
            tables[name] = [stable(dict(zip(columns, row, strict=True))) for row in cursor]
    return tables


@contextmanager
def worktree(commit: str) -> Iterator[Path]:
    """A detached checkout of ``commit`` in a temporary directory, removed afterwards."""
    path = Path(tempfile.mkdtemp(prefix="tol-compare-"))
    subprocess.run(["git", "-C", str(REPO), "worktree", "add", "--detach", "--force",
                    str(path / "tree"), commit], check=True, capture_output=True)
    try:
        yield path / "tree"
    finally:
        subprocess.run(["git", "-C", str(REPO), "worktree", "remove", "--force",
                        str(path / "tree")], check=False, capture_output=True)


def run_check(tree: Path, check: Check, scratch: Path) -> Any:
    """The stable result of one check run from ``tree``."""
    run_dir = scratch / check.name.replace(" ", "_")
    args = [a.format(run=run_dir, repo=tree) for a in check.args]
    env = {**os.environ, "PYTHONPATH": str(tree)}
    code = "import sys; from ecosystem.cli.main import entry; sys.argv[0] = 'tol'; entry()"
    done = subprocess.run([sys.executable, "-c", code, *args], cwd=scratch, env=env,
                          capture_output=True, text=True, check=False)
    if done.returncode != 0:
        return {"exit": done.returncode, "stderr": done.stderr.strip().splitlines()[-3:]}
    if check.read == "run":
        return store_tables(run_dir)
    return stable(printed_json(done.stdout))


def printed_json(stdout: str) -> Any:
    """The last JSON object a command printed (one line, or indented over several)."""
    starts = [i for i, line in enumerate(stdout.splitlines()) if line.startswith("{")]
    lines = stdout.splitlines()
    for start in reversed(starts):
        try:
            return json.loads("\n".join(lines[start:]))
        except ValueError:
            continue
    return {"stdout": stdout[-400:]}


def differences(a: Any, b: Any, where: str = "") -> Iterator[str]:
    """Paths at which ``a`` and ``b`` differ, with both values."""
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b), key=str):
            yield from differences(a.get(key), b.get(key), f"{where}.{key}")
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            yield from differences(x, y, f"{where}[{i}]")
    elif a != b:
        yield f"{where or '.'}: {str(a)[:120]} != {str(b)[:120]}"


def results_of(commit: str, selected: list[Check], say: Callable[[str], None]) -> dict[str, Any]:
    """Each selected check's result on ``commit``."""
    out: dict[str, Any] = {}
    with worktree(commit) as tree, tempfile.TemporaryDirectory() as scratch:
        for check in selected:
            say(f"  {commit}: {check.name}")
            out[check.name] = run_check(tree, check, Path(scratch))
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", help="commit (or branch) before the change")
    parser.add_argument("after", help="commit (or branch) after the change")
    groups = sorted({c.group for c in checks()})
    parser.add_argument("--only", default="", help=f"comma-separated groups of {groups}")
    parser.add_argument("--json", type=Path, help="also write both results and the verdicts here")
    args = parser.parse_args(argv)
    wanted = {g for g in args.only.split(",") if g}
    if wanted - set(groups):
        parser.error(f"--only: unknown group {sorted(wanted - set(groups))}; known {groups}")
    selected = [c for c in checks() if not wanted or c.group in wanted]

    def say(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    before = results_of(args.before, selected, say)
    after = results_of(args.after, selected, say)
    same = True
    for check in selected:
        diff = list(differences(before[check.name], after[check.name]))
        same = same and not diff
        print(f"{'same' if not diff else 'DIFFERENT':9} {check.name}")
        for line in diff[:5]:
            print(f"          {line}")
    if args.json:
        args.json.write_text(json.dumps({"before": args.before, "after": args.after,
                                         "results": {"before": before, "after": after}}))
    print("all results agree" if same else "results differ")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
