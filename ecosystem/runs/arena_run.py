"""Run an arena experiment into a run directory: the Python API behind ``tol arena``.

    from ecosystem.experiment.arena_config import load_arena_config
    from ecosystem.runs.arena_run import run_arena

    summary = run_arena(load_arena_config("experiments/arena_central.toml"), "runs/my-arena")

:func:`run_arena` creates the run directory (or, with ``resume=True``, continues the run in it
from its last checkpoint, with the config stored in it), runs the arena to its end with the store
(:mod:`ecosystem.experiment.arena_store`) written as things happen, records it in Rerun
(``RUN/arena.rrd``, and a viewer when ``viewer_url`` is given) and returns a summary. Progress
goes to the optional ``progress`` callback once per simulated second.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from ecosystem.experiment.arena_config import (
    ArenaConfig,
    arena_config_to_toml,
    arena_identity,
    parse_arena_config,
)
from ecosystem.experiment.arena_rows import ArenaEvent, CensusRow
from ecosystem.experiment.arena_store import ArenaStore
from ecosystem.experiment.store_error import StoreError
from ecosystem.life.arena.engine import Arena
from ecosystem.life.arena.resident import Resident
from ecosystem.life.learner_setup import learner_options
from ecosystem.runs.arena_recording import ArenaRecording

RRD_NAME = "arena.rrd"

CensusProgressCallback = Callable[[CensusRow, float], None]
"""Called with each census row and the run's end time (s of simulated time)."""


@dataclass(frozen=True, kw_only=True)
class ArenaSummary:
    """What a finished (or stopped) arena run amounts to."""

    run_dir: Path
    time_s: float
    births: int
    deaths: int
    population: int
    events: int
    wall_s: float
    finished: bool


def end_time_s(config: ArenaConfig) -> float:
    """The simulated time the run lasts at most (central: an estimate from the births)."""
    if config.arena.scheme == "autonomous":
        return config.autonomous.duration_s
    return (config.central.births + 1) * config.central.insertion_interval_s


def run_arena(
    config: ArenaConfig | None,
    run_dir: str | Path,
    *,
    resume: bool = False,
    viewer_url: str | None = None,
    progress: CensusProgressCallback | None = None,
    until_s: float | None = None,
) -> ArenaSummary:
    """Run (or resume) the arena of ``config`` in ``run_dir`` (see the module doc).

    When resuming, ``config`` may be None (the stored one is used) or differ from the stored one
    only in its recording; anything else is a StoreError naming the keys.
    """
    started = time.perf_counter()
    path = Path(run_dir)
    config = None if config is None else with_arena_learner_options(config)
    if resume:
        store = ArenaStore.open(path, write=True)
        config = _resumed_config(store, config)
    else:
        if config is None:
            raise StoreError(f"{path}: a new arena run needs a config")
        store = ArenaStore.create(path, arena_config_to_toml(config))
    try:
        recording = _open_recording(path, config, viewer_url, resume)
        observer = _Observer(recording, progress, end_time_s(config))
        with threadpool_limits(limits=1):  # one core: BLAS threads only slow small products
            arena = (Arena.resume(store, observer=observer, config=config) if resume
                     else Arena.new(config, store=store, observer=observer))
            try:
                arena.run(until_s=until_s)
            finally:
                arena.close()
                if recording is not None:
                    recording.close()
        return ArenaSummary(
            run_dir=path, time_s=arena.time_s, births=arena.births,
            deaths=arena.state.deaths, population=len(arena.residents),
            events=store.count_events(), wall_s=time.perf_counter() - started,
            finished=arena.finished,
        )
    finally:
        store.close()


def _resumed_config(store: ArenaStore, given: ArenaConfig | None) -> ArenaConfig:
    meta = store.meta()
    if "finished_s" in meta:
        raise StoreError(f"{store.directory}: this arena run has finished")
    stored = with_arena_learner_options(
        parse_arena_config(meta["config_toml"], source=f"{store.directory} (stored config)")
    )
    if given is None:
        return stored
    left, right = arena_identity(stored), arena_identity(given)
    differences = [f"{s}.{k}" for s, table in left.items() for k, v in table.items()
                   if right[s][k] != v]
    if differences:
        raise StoreError(
            f"{store.directory}: the run was made with another config "
            f"(differs in {', '.join(differences[:5])})"
        )
    return given


def with_arena_learner_options(config: ArenaConfig) -> ArenaConfig:
    """``config`` with ``infancy.options`` replaced by the options its infancies use (the tuned
    ones of :mod:`ecosystem.life.learner_setup`, overridden by the file's), as stored."""
    infancy = config.infancy
    options = learner_options(infancy.learner, config.brain.name, infancy.options)
    return replace(config, infancy=replace(infancy, options=options))


def _open_recording(path: Path, config: ArenaConfig, viewer_url: str | None,
                    resume: bool) -> ArenaRecording | None:
    if not config.recording.rrd and viewer_url is None:
        return None
    name = RRD_NAME
    if resume:
        part = 1
        while (path / f"arena-resume-{part}.rrd").exists():
            part += 1
        name = f"arena-resume-{part}.rrd"
    file = path / name if config.recording.rrd else None
    return ArenaRecording.open(file, config, viewer_url=viewer_url,
                               sample_hz=config.recording.sample_hz)


class _Observer:
    """The recording (if any) plus the progress callback, as one observer."""

    def __init__(self, recording: ArenaRecording | None, progress: CensusProgressCallback | None,
                 end_s: float):
        self.recording = recording
        self.progress = progress
        self.end_s = end_s
        self.pose_interval_ticks = recording.pose_interval_ticks if recording is not None else 0

    def event(self, event: ArenaEvent, residents: dict[int, Resident]) -> None:
        if self.recording is not None:
            self.recording.event(event, residents)

    def poses(self, time_s: float, poses: dict[int, np.ndarray],
              residents: dict[int, Resident]) -> None:
        if self.recording is not None:
            self.recording.poses(time_s, poses, residents)

    def census(self, row: CensusRow) -> None:
        if self.recording is not None:
            self.recording.census(row)
        if self.progress is not None:
            self.progress(row, self.end_s)


__all__ = [
    "RRD_NAME",
    "ArenaSummary",
    "CensusProgressCallback",
    "end_time_s",
    "run_arena",
    "with_arena_learner_options",
]
