"""The run recording ``RUN/run.rrd``, grown generation by generation as the run stores them.

Layout (one recording; ids are the store's individual ids):

* ``population/best``, ``population/mean``, ``population/median``, ``population/diversity`` and
  ``population/evaluations`` (cumulative episodes): one scalar per generation on the
  ``generation`` timeline; ``population/fitness``: every individual's fitness as a point at its
  birth generation;
* ``lineage``: a directed graph, one node per individual (label ``#id fitness``) placed at x =
  its generation (and slot), y = its fitness (up is fitter), and one edge per parent -> child: a
  node is at once a fitness point and the id of the individual's entity;
* ``individuals/<id>/...``: the episode of an individual, re-simulated with its learned brain
  (deterministic: the episode that earned the stored fitness), in the layout of
  :mod:`ecosystem.runs.replay` (its own ``sim_time`` from 0, its learning curve, a note of its
  generation, slot and parents). With ``recording.all_episodes`` every individual is there; with
  ``recording.best_episodes`` each generation's best;
* ``run/summary``: the config and the table of generations as text.

The file opens in :func:`ecosystem.runs.blueprints.run_blueprint`: the newest best episodes as
tabs, a 3D view of all recorded bodies (a row per generation), the population plots and the
lineage graph.

**Incremental and kill-safe.** :class:`RunRecording` records a generation when the run stores it
(:meth:`RunRecording.generation_stored`): a segment file with what the generation adds, merged
with the recording so far into ``RUN/.run.rrd.next``, renamed over ``RUN/run.rrd``
(:mod:`ecosystem.runs.rrd_files`). The store's ``meta`` keeps the account: ``recording_state``
(what ``run.rrd`` holds: generations, the ids whose episodes it has, the tabs of its layout),
written after the rename, and ``recording_pending`` (the state after the rename), written
before it. On opening, a pending state whose ``.next`` file is still there is completed (that
file was whole before the pending state was written); one without it was renamed already. So
``run.rrd`` verifies after a kill at any moment, holds every generation up to the last one
recorded, and a resumed run appends the generations after it, none twice. With a viewer
each segment is also streamed to it.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ecosystem.experiment.config import EvolveConfig, config_to_toml
from ecosystem.experiment.run_directory import RRD_NAME, fsync_path
from ecosystem.experiment.run_rows import GenerationRow, IndividualRow
from ecosystem.experiment.store import RunStore
from ecosystem.runs import rrd_files
from ecosystem.runs.replay import (
    individual_prefix,
    individual_title,
    log_individual,
    log_view_coordinates,
    replayed_all,
)

if TYPE_CHECKING:
    from ecosystem.runs.recorder import RerunRecorder

log = logging.getLogger(__name__)

STATE_KEY = "recording_state"
PENDING_KEY = "recording_pending"
TABS = 6
"""Best episodes shown as tabs in the run's layout (the newest generations')."""
LINEAGE_DX = 100.0
"""Graph-view distance between two generations of the lineage graph (slots share it)."""
LINEAGE_HEIGHT = 400.0
"""Graph-view height of the lineage graph's fitness range."""


@dataclass(frozen=True)
class RecordingState:
    """What ``run.rrd`` holds: generations ``0 .. generations-1``, the episodes of ``ids``, the
    layout's tabs (id, title, joint names), and the Rerun recording id it was written under
    (kept, so that a run directory moved or copied goes on in the same recording)."""

    generations: int = 0
    ids: tuple[int, ...] = ()
    tabs: tuple[tuple[int, str, tuple[str, ...]], ...] = ()
    recording_id: str = ""

    def to_json(self) -> str:
        return json.dumps({"generations": self.generations, "ids": list(self.ids),
                           "tabs": [[i, t, list(j)] for i, t, j in self.tabs],
                           "recording_id": self.recording_id})

    @classmethod
    def from_json(cls, text: str | None) -> RecordingState:
        if text is None:
            return cls()
        data = json.loads(text)
        return cls(generations=int(data["generations"]), ids=tuple(data["ids"]),
                   tabs=tuple((int(i), str(t), tuple(j)) for i, t, j in data["tabs"]),
                   recording_id=str(data.get("recording_id", "")))


def settled_state(store: RunStore, path: Path, recording_id: str = "") -> RecordingState:
    """The state of ``path`` after completing (or dropping) what a kill interrupted; the files a
    kill left beside it are removed. A run without an account restarts its recording, under
    ``recording_id``."""
    state = RecordingState.from_json(store.meta(STATE_KEY))
    pending = RecordingState.from_json(store.meta(PENDING_KEY))
    following = rrd_files.next_path(path)
    if pending.generations > state.generations:
        if following.exists():  # whole: the pending state is written after it
            following.replace(path)
            fsync_path(path.parent)
        state = pending
        store.set_meta(STATE_KEY, state.to_json())
    rrd_files.remove_leftovers(path)
    if state.generations == 0 or not path.exists():
        path.unlink(missing_ok=True)  # a file without an account (older code): made again
        state = RecordingState(recording_id=recording_id)
        store.set_meta(STATE_KEY, state.to_json())
    store.set_meta(PENDING_KEY, state.to_json())
    return state


class RunRecording:
    """Appends each stored generation to ``RUN/run.rrd`` (module doc); ``viewer_url``: stream the
    same to that viewer; ``executor``: where the episodes are re-simulated (in parallel)."""

    def __init__(self, store: RunStore, config: EvolveConfig, *, viewer_url: str | None = None,
                 executor: Executor | None = None):
        self.store, self.config, self.viewer_url = store, config, viewer_url
        self.executor = executor
        self.path = store.directory / RRD_NAME
        self.state = settled_state(
            store, self.path,
            f"{config.experiment.name}-{config.experiment.seed}-{store.directory.name}",
        )

    @property
    def recording_id(self) -> str:
        return self.state.recording_id

    def catch_up(self) -> None:
        """Send the viewer what ``run.rrd`` holds already (a resumed run), then record the
        stored generations that it does not hold yet."""
        if self.viewer_url is not None and self.state.generations > 0:
            from ecosystem.runs.viewer import send_recording

            if not send_recording(self.viewer_url, self.path, recording_id=self.recording_id):
                log.warning("live viewer at %s does not answer; recording to the file only",
                            self.viewer_url)
                self.viewer_url = None
        for row in self.store.generations():
            self.generation_stored(row)

    def generation_stored(self, row: GenerationRow) -> None:
        """Record generation ``row`` (once: generations already held are skipped)."""
        if row.generation < self.state.generations:
            return
        segment = rrd_files.segment_path(self.path)
        segment.unlink(missing_ok=True)
        rows = self.store.individuals()
        state = self._write_segment(segment, row, rows)
        self._append(segment, state)

    # ------------------------------------------------------------------ the segment

    def _episode_rows(self, generation: GenerationRow, rows: Sequence[IndividualRow]
                      ) -> list[IndividualRow]:
        recording = self.config.recording
        wanted: list[int] = []
        if recording.all_episodes:
            wanted += [r.id for r in rows if r.generation == generation.generation]
        if recording.best_episodes or recording.all_episodes:
            wanted.append(generation.best_id)
        by_id = {r.id: r for r in rows}
        held = set(self.state.ids)
        return [by_id[i] for i in dict.fromkeys(wanted) if i not in held and i in by_id]

    def _write_segment(self, segment: Path, generation: GenerationRow,
                       rows: Sequence[IndividualRow]) -> RecordingState:
        from ecosystem.runs.blueprints import run_blueprint
        from ecosystem.runs.recorder import RerunRecorder

        born = [r for r in rows if r.generation == generation.generation]
        recorded: list[int] = []
        tabs = list(self.state.tabs)
        with RerunRecorder(segment, recording_id=self.recording_id, viewer_url=self.viewer_url,
                           episode_layout=False) as recorder:
            if self.state.generations == 0:
                log_view_coordinates(recorder)
            _log_statistics(recorder, generation)
            _log_fitness_points(recorder, born)
            _log_lineage(recorder, rows)
            recorder.log_text("run/summary",
                              _summary_text(self.config, self.store.generations()))
            episodes = self._episode_rows(generation, rows)
            replays = replayed_all(episodes, self.config, self.executor)
            for row, replay in zip(episodes, replays, strict=True):
                joints = log_individual(recorder, row, self.config, replay)
                recorded.append(row.id)
                if joints is not None and row.id == generation.best_id:
                    tabs = [(row.id, f"best of gen {generation.generation}: "
                             f"{individual_title(row)}", joints), *tabs][:TABS]
            if tabs != list(self.state.tabs):
                recorder.send_blueprint(run_blueprint(
                    [(individual_prefix(i), title, joints) for i, title, joints in tabs]))
        if self.viewer_url is not None and recorder.viewer_failed:
            self.viewer_url = None  # reported once; the file goes on without the viewer
        return replace(self.state, generations=generation.generation + 1,
                       ids=(*self.state.ids, *recorded), tabs=tuple(tabs))

    def _append(self, segment: Path, state: RecordingState) -> None:
        following = rrd_files.next_path(self.path)
        if self.path.exists():
            rrd_files.merge_files([self.path, segment], following)
            segment.unlink()
        else:
            fsync_path(segment)
            segment.replace(following)
        self.store.set_meta(PENDING_KEY, state.to_json())
        following.replace(self.path)
        fsync_path(self.path.parent)
        self.store.set_meta(STATE_KEY, state.to_json())
        self.state = state


def _log_statistics(recorder: RerunRecorder, generation: GenerationRow) -> None:
    steps = np.array([generation.generation], dtype=np.int64)
    for name in ("best", "mean", "median", "diversity", "evaluations"):
        recorder.log_series(f"population/{name}", [float(getattr(generation, name))],
                            timeline="generation", steps=steps, name=name)


def _log_fitness_points(recorder: RerunRecorder, rows: Sequence[IndividualRow]) -> None:
    import rerun as rr

    if not rows:
        return
    recorder.stream.send_columns(
        "population/fitness",
        indexes=[rr.TimeColumn("generation", sequence=np.array([r.generation for r in rows]))],
        columns=rr.Scalars.columns(scalars=np.array([r.fitness for r in rows], dtype=float)),
    )
    recorder.stream.log("population/fitness", rr.SeriesPoints(names="individuals"), static=True)


def lineage_positions(rows: Sequence[IndividualRow]) -> list[tuple[float, float]]:
    """Graph positions: x by generation (slots spread inside it), y up with fitness."""
    fitness = np.array([r.fitness for r in rows], dtype=float)
    low, high = (float(fitness.min()), float(fitness.max())) if len(rows) else (0.0, 1.0)
    scale = LINEAGE_HEIGHT / (high - low) if high > low else 0.0
    slots = max((r.slot for r in rows), default=0) + 1
    return [((r.generation + 0.8 * r.slot / slots) * LINEAGE_DX, -(r.fitness - low) * scale)
            for r in rows]


def _log_lineage(recorder: RerunRecorder, rows: Sequence[IndividualRow]) -> None:
    import rerun as rr

    if not rows:
        return
    recorder.stream.log(
        "lineage",
        rr.GraphNodes(
            node_ids=[str(r.id) for r in rows],
            labels=[f"#{r.id} {r.fitness:.2f}" for r in rows],
            positions=lineage_positions(rows),
        ),
        rr.GraphEdges(
            edges=[(str(p), str(r.id)) for r in rows for p in dict.fromkeys(r.parents)],
            graph_type="directed",
        ),
        static=True,
    )


def _summary_text(config: EvolveConfig, generations: list[GenerationRow]) -> str:
    lines = ["| generation | births | evaluations | best | mean | median | diversity | best id |",
             "|---|---|---|---|---|---|---|---|"]
    lines += [
        f"| {g.generation} | {g.births} | {g.evaluations} | {g.best:.3f} | {g.mean:.3f} | "
        f"{g.median:.3f} | {g.diversity:.3f} | {g.best_id} |"
        for g in generations
    ]
    return "\n".join(["## config", "```toml", config_to_toml(config), "```", "## generations",
                      *lines])


__all__ = ["RecordingState", "RunRecording", "lineage_positions", "settled_state"]
