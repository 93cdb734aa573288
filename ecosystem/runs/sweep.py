"""Running a replicate sweep (:mod:`ecosystem.runs.sweep_plan`): the Python API behind
``tol replicate``.

    plan = prepare_sweep(Path("runs/lvb"), requested_plan)   # checked, or continued
    write_plan(Path("runs/lvb"), plan)                       # DIR/sweep.json
    outcomes = run_sweep(plan, Path("runs/lvb"), executor=executor, concurrent=4)

Every run is a normal run directory, exactly what ``tol evolve`` (or ``tol arena``) makes of the
same config and seed, and resumable on its own. :func:`run_sweep` skips the finished runs,
resumes the partial ones and starts the others, so a sweep killed at any moment (even by kill -9)
continues where it stopped when it is started again, and its runs end exactly as uninterrupted
ones.

**Where the work goes.** Evolution runs are driven by ``concurrent`` threads of this process,
one run each; every run sends its individuals' lives to the one shared executor (a local process
pool or a Dask cluster) and this process writes the stores, as ``tol evolve`` does, so Dask
workers need no shared file system. Several runs at a time keep the workers busy across the
generation barriers of a single run. An arena run is one world in one process: each arena run is
one task of the executor, which writes its run directory (with Dask the workers must see the
sweep directory, a shared file system).
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable
from concurrent.futures import Executor, Future, ThreadPoolExecutor, as_completed
from contextlib import nullcontext
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from ecosystem.experiment.arena_config import ArenaConfig
from ecosystem.experiment.config import EvolveConfig
from ecosystem.experiment.run_directory import DB_NAME
from ecosystem.runs.sweep_plan import MANIFEST_NAME, SweepError, SweepPlan, SweepRun, continued

RunState = Literal["new", "partial", "done"]


@dataclass(frozen=True, kw_only=True)
class RunOutcome:
    """What one run of a sweep amounted to in this session.

    ``state`` is what the run was when the session found it (``done`` runs are skipped);
    ``best`` its best fitness, ``size`` its individuals (arena: births), ``wall_s`` this
    session's wall time on it."""

    run: SweepRun
    state: RunState
    best: float
    size: int
    wall_s: float


RunCallback = Callable[[RunOutcome], None]


class _Stopped(Exception):
    """Raised inside a run's thread when the sweep stops (another run failed, Ctrl-C)."""


# ----------------------------------------------------------------------------- the plan


def prepare_sweep(directory: Path, requested: SweepPlan) -> SweepPlan:
    """The plan to run in ``directory``: ``requested``, every run's config checked, or the
    continuation of the sweep ``DIR/sweep.json`` holds
    (:func:`~ecosystem.runs.sweep_plan.continued`). Nothing is written (:func:`write_plan`)."""
    check_plan(requested)
    if (directory / MANIFEST_NAME).exists():
        return continued(read_plan(directory), requested, str(directory))
    if directory.exists() and not directory.is_dir():
        raise SweepError(f"{directory}: exists and is not a directory")
    if directory.exists() and any(directory.iterdir()):
        raise SweepError(f"{directory}: not empty and not a sweep; choose another --out")
    return requested


def read_plan(directory: Path) -> SweepPlan:
    """The plan stored in ``DIR/sweep.json``; SweepError if there is none or it is damaged."""
    path = directory / MANIFEST_NAME
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SweepError(f"{directory}: not a sweep directory (no {MANIFEST_NAME})") from None
    except (OSError, json.JSONDecodeError) as error:
        raise SweepError(f"{path}: cannot read the sweep manifest ({error})") from None
    if not isinstance(data, dict):
        raise SweepError(f"{path}: not a sweep manifest")
    return SweepPlan.from_manifest(data, str(path))


def write_plan(directory: Path, plan: SweepPlan) -> None:
    """Write ``DIR/sweep.json`` atomically (a kill leaves the old or the new one)."""
    try:
        directory.mkdir(parents=True, exist_ok=True)
        temporary = directory / f".{MANIFEST_NAME}.tmp"
        temporary.write_text(json.dumps(plan.manifest(), indent=1), encoding="utf-8")
        temporary.replace(directory / MANIFEST_NAME)
    except OSError as error:
        raise SweepError(f"{directory}: cannot write the sweep manifest ({error})") from None


def check_plan(plan: SweepPlan) -> None:
    """Build every group's config (first seed), so that a bad grid value or a learner that does
    not fit the brain is an error before any run starts."""
    from ecosystem.experiment.config import check_components

    if not plan.seeds:
        raise SweepError("a sweep needs at least one seed")
    first = [run for run in plan.runs() if run.seed == plan.seeds[0]]
    for run in first:
        source = f"sweep group {run.group or '(no grid)'}"
        if plan.kind == "arena":
            arena_run_config(plan, run, source)
        else:
            check_components(evolve_run_config(plan, run, source), source)


def evolve_run_config(plan: SweepPlan, run: SweepRun, source: str = "sweep") -> EvolveConfig:
    """The evolution config of ``run``: the base with the run's keys, the learner options its
    infancies use merged in (as ``tol evolve`` stores them)."""
    from ecosystem.experiment.config import parse_config, with_overrides
    from ecosystem.life.learner_setup import with_learner_options

    base = parse_config(plan.config_toml, source=source)
    return with_learner_options(with_overrides(base, run.overrides, source))


def arena_run_config(plan: SweepPlan, run: SweepRun, source: str = "sweep") -> ArenaConfig:
    """The arena config of ``run``: the base with the run's keys."""
    from ecosystem.experiment.arena_config import parse_arena_config, with_arena_overrides

    return with_arena_overrides(parse_arena_config(plan.config_toml, source=source),
                                run.overrides, source)


# ----------------------------------------------------------------------------- running


def run_sweep(
    plan: SweepPlan,
    directory: Path,
    *,
    executor: Executor | None,
    concurrent: int = 2,
    on_run: RunCallback | None = None,
) -> list[RunOutcome]:
    """Run every run of ``plan`` not yet finished in ``directory`` (see the module doc); the
    outcomes in the order the runs finished. ``concurrent`` evolution runs go at a time (one
    without an executor: the lives then run in this process, one simulation at a time)."""
    if concurrent < 1:
        raise SweepError(f"concurrent runs must be at least 1, got {concurrent}")
    if executor is None:
        concurrent = 1
    runs = plan.runs()
    if plan.kind == "arena":
        return _arena_sweep(plan, runs, directory, executor, on_run)
    stop = threading.Event()
    recording = threading.Lock()
    outcomes: list[RunOutcome] = []
    with ThreadPoolExecutor(max_workers=concurrent, thread_name_prefix="sweep-run") as threads:
        futures = [threads.submit(_evolve_run, plan, run, directory / run.directory,
                                  executor, stop, recording) for run in runs]
        try:
            for future in as_completed(futures):
                outcomes.append(future.result())
                if on_run is not None:
                    on_run(outcomes[-1])
        except BaseException:
            stop.set()  # the other runs stop at their next stored individual
            for pending in futures:
                pending.cancel()
            raise
    return outcomes


def evolve_run_state(path: Path, config: EvolveConfig) -> RunState:
    """``new`` (no database), ``done`` (every individual and the last generation stored) or
    ``partial``."""
    from ecosystem.experiment.store import open_run
    from ecosystem.life.population import total_births

    if not (path / DB_NAME).exists():
        return "new"
    with open_run(path) as store:
        individuals = len(store.stored_ids())
        generations = {row.generation for row in store.generations()}
    whole = individuals == total_births(config) and final_generation(config) in generations
    return "done" if whole else "partial"


def final_generation(config: EvolveConfig) -> int:
    """The number of the last generation a finished run of ``config`` has stored."""
    p = config.population
    if p.scheme != "steady-state":
        return p.generations
    return -(-p.births // p.offspring)


def _evolve_run(plan: SweepPlan, run: SweepRun, path: Path, executor: Executor | None,
                stop: threading.Event, recording: threading.Lock) -> RunOutcome:
    """One evolution run, created or resumed (a finished one replays what it stored and adds
    nothing) by the flow of ``tol evolve`` (:func:`ecosystem.runs.evolution.run_requested`),
    in a thread of this process; its lives go to the shared ``executor`` and one recording
    writes at a time (``recording``)."""
    from ecosystem.life.population import RunProgress
    from ecosystem.runs.evolution import RunRequest, run_requested

    if stop.is_set():
        raise _Stopped
    started = time.perf_counter()
    config = evolve_run_config(plan, run, f"{path}")
    state = evolve_run_state(path, config)

    def check_stop(_: RunProgress) -> None:
        if stop.is_set():
            raise _Stopped

    request = RunRequest(config=config, directory=path, resume=state != "new",
                         source=str(path), progress=check_stop, recording_lock=recording)
    run_requested(request, lambda _: nullcontext(executor))
    return _finished(run, path, state, started)


def _finished(run: SweepRun, path: Path, state: RunState, started: float) -> RunOutcome:
    from ecosystem.experiment.store import open_run

    with open_run(path) as store:
        individuals = store.individuals()
    best = max((row.fitness for row in individuals), default=float("nan"))
    return RunOutcome(run=run, state=state, best=best, size=len(individuals),
                      wall_s=time.perf_counter() - started)


# ----------------------------------------------------------------------------- arena runs


def _arena_sweep(plan: SweepPlan, runs: list[SweepRun], directory: Path,
                 executor: Executor | None, on_run: RunCallback | None) -> list[RunOutcome]:
    """Every arena run as one task of ``executor`` (None: one after the other, here)."""
    from ecosystem.experiment.arena_config import arena_config_to_toml

    tasks = [(run, arena_config_to_toml(arena_run_config(plan, run)),
              str(directory / run.directory)) for run in runs]
    outcomes: list[RunOutcome] = []

    def finished(run: SweepRun, result: dict[str, Any]) -> None:
        outcomes.append(RunOutcome(run=run, **result))
        if on_run is not None:
            on_run(outcomes[-1])

    if executor is None:
        for run, config_toml, path in tasks:
            finished(run, arena_run_task(config_toml, path))
        return outcomes
    futures: dict[Future[dict[str, Any]], SweepRun] = {
        executor.submit(arena_run_task, config_toml, path): run for run, config_toml, path in tasks
    }
    try:
        for future in as_completed(futures):
            finished(futures[future], future.result())
    except BaseException:
        for pending in futures:
            pending.cancel()
        raise
    return outcomes


def arena_run_task(config_toml: str, run_dir: str) -> dict[str, Any]:
    """Run, resume or skip (finished) one arena run; ``state``, ``best``, ``size`` (births)
    and ``wall_s`` of it (in a worker process)."""
    from ecosystem.experiment.arena_config import parse_arena_config
    from ecosystem.experiment.arena_store import ArenaStore, is_arena_run
    from ecosystem.runs.arena_run import run_arena

    started = time.perf_counter()
    path = Path(run_dir)
    config = parse_arena_config(config_toml, source=run_dir)
    state: RunState = "new"
    if is_arena_run(path):
        with ArenaStore.open(path) as store:
            state = "done" if "finished_s" in store.meta() else "partial"
    if state != "done":
        run_arena(config, path, resume=state == "partial")
    with ArenaStore.open(path) as store:
        individuals = store.individuals()
        births = sum(e.kind == "birth" and e.detail.get("origin") != "initial"
                     for e in store.events())
    fitness = [row.fitness for row in individuals if row.fitness == row.fitness]
    return {"state": state, "best": max(fitness, default=float("nan")), "size": births,
            "wall_s": time.perf_counter() - started}


__all__ = [
    "RunCallback",
    "RunOutcome",
    "RunState",
    "arena_run_config",
    "arena_run_task",
    "check_plan",
    "evolve_run_config",
    "evolve_run_state",
    "final_generation",
    "prepare_sweep",
    "read_plan",
    "run_sweep",
    "write_plan",
]
