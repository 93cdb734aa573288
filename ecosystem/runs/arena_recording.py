"""The Rerun recording of an arena run (``RUN/arena.rrd``), written as the run goes.

:class:`ArenaRecording` implements the arena's observer
(:class:`ecosystem.life.arena.engine.ArenaObserver`) through its own ``rr.RecordingStream``, with
a file sink and, optionally, a Rerun viewer (a gRPC sink) at the same time. Layout, on the
``sim_time`` timeline (simulated seconds since the run began):

* ``arena``: z-up view coordinates; ``arena/floor`` and ``arena/walls``: the floor inside the walls
  and the four walls (static, sizes from the config);
* ``arena/robots/<id>/boxes``, ``cylinders``, ``spheres``: every shape of a robot's links in world
  coordinates. Sizes and colours are logged once, at its birth; each pose sample then logs only the
  shapes' centres and orientations (one call per robot and shape kind, computed with numpy from the
  link frames). The robot's entities are cleared at its death;
* ``arena/births/<id>`` and ``arena/deaths/<id>``: a marker where a robot was born or died (from
  its last pose sample), labelled with its id (and cause of death);
* ``log``: one text line per event (birth, mature, mating, miscarriage, death with its cause,
  reseed);
* ``population/size``, ``population/adults``, ``fitness/median``, ``fitness/best`` (cm/s, of the
  measured adults): scalars from the census, once per simulated second;
* ``family``: the family graph, a node per robot (coloured by origin, grey once dead) and a
  directed edge per parent -> child, re-logged at every birth and death.

The file is flushed every ``flush_interval_s`` of wall time, so a killed run keeps what it had
(such a file lacks the footer that :meth:`ArenaRecording.close` writes; :func:`repair_recording`
adds it). The default blueprint shows the 3D arena, the time series, the text log and the graph.
"""

from __future__ import annotations

import logging
import math
import shutil
import subprocess
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np
import rerun as rr

from bodies.plan import BodyPlan
from bodies.rotations import quat_multiply, quat_rotate, yaw_quat
from ecosystem.experiment.arena_config import ArenaConfig
from ecosystem.experiment.arena_rows import ArenaEvent, CensusRow
from ecosystem.life.arena.resident import Resident
from ecosystem.runs.blueprints import arena_blueprint
from ecosystem.runs.recorder import APPLICATION_ID, SIM_TIME
from ecosystem.sim.arena import ArenaSettings
from ecosystem.sim.episode import CHECK_HZ

log = logging.getLogger(__name__)

FLOOR_RGBA = (90, 110, 90, 255)
WALL_RGBA = (150, 140, 120, 255)
BIRTH_RGBA = (60, 200, 90, 255)
DEATH_RGBA = (220, 50, 50, 255)
DEAD_NODE_RGBA = (140, 140, 140, 255)
ORIGIN_RGBA = {"initial": (70, 130, 220, 255), "birth": (60, 200, 90, 255),
               "reseed": (240, 160, 40, 255)}
MARKER_RADIUS_M = 0.08
SHAPE_KINDS = ("box", "cylinder", "sphere")
ENTITY_OF_KIND = {"box": "boxes", "cylinder": "cylinders", "sphere": "spheres"}


# ---------------------------------------------------------------------- a robot's shapes


@dataclass(frozen=True)
class ShapeSet:
    """The shapes of one kind of a body plan, relative to their link frames.

    ``links`` (S,) link index of each shape; ``offsets_m`` (S, 3) shape centre minus its link
    frame origin at the development pose (link frames are world-aligned there); ``quats`` (S, 4)
    shape orientation; ``sizes_m`` (S, 3) the plan's sizes; ``colors`` (S, 4) RGBA bytes.
    """

    kind: str
    links: np.ndarray
    offsets_m: np.ndarray
    quats: np.ndarray
    sizes_m: np.ndarray
    colors: np.ndarray

    def place(self, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(centres (S, 3) m, orientations (S, 4)) in the world for link frames ``poses``
        (L, 7)."""
        frames = poses[self.links]
        centres = frames[:, :3] + quat_rotate(frames[:, 3:], self.offsets_m)
        return centres, quat_multiply(frames[:, 3:], self.quats)


@dataclass(frozen=True)
class PoseBatch:
    """Many robots' shape sets as one: placed in one numpy pass over all their link frames,
    stacked robot after robot (``base_rows``: the row of each robot's base frame). ``slices``:
    ((robot id, kind), start, stop) rows of each set in the placed arrays."""

    shapes: ShapeSet
    base_rows: np.ndarray
    slices: tuple[tuple[tuple[int, str], int, int], ...]

    @classmethod
    def of(cls, robots: Sequence[tuple[int, list[ShapeSet]]],
           link_counts: Sequence[int]) -> PoseBatch:
        starts = np.concatenate([[0], np.cumsum(link_counts)[:-1]]).astype(np.int64)
        parts = [(robot_id, start, s) for (robot_id, sets), start in zip(robots, starts,
                                                                          strict=True)
                 for s in sets]
        slices, row = [], 0
        for robot_id, _, s in parts:
            slices.append(((robot_id, s.kind), row, row + len(s.links)))
            row += len(s.links)
        merged = ShapeSet(
            kind="mixed",
            links=np.concatenate([np.zeros(0, np.int64)] + [s.links + a for _, a, s in parts]),
            offsets_m=np.concatenate([np.zeros((0, 3))] + [s.offsets_m for _, _, s in parts]),
            quats=np.concatenate([np.zeros((0, 4))] + [s.quats for _, _, s in parts]),
            sizes_m=np.concatenate([np.zeros((0, 3))] + [s.sizes_m for _, _, s in parts]),
            colors=np.concatenate([np.zeros((0, 4), np.uint8)] + [s.colors for _, _, s in parts]),
        )
        return cls(shapes=merged, base_rows=starts, slices=tuple(slices))

    def place(self, frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.shapes.place(frames)


def frame_origins(plan: BodyPlan) -> np.ndarray:
    """(L, 3) link frame origins at the development pose: the base's centre of mass, every other
    link's parent joint (as the simulator builds them)."""
    origins = [plan.links[0].com_m, *(joint.position_m for joint in plan.joints)]
    return np.asarray(origins, dtype=float).reshape(len(plan.links), 3)


def shape_sets(plan: BodyPlan) -> list[ShapeSet]:
    """The plan's shapes grouped by kind (kinds without shapes left out)."""
    origins = frame_origins(plan)
    result = []
    for kind in SHAPE_KINDS:
        found = [(link.index, shape) for link in plan.links for shape in link.shapes
                 if shape.kind == kind]
        if not found:
            continue
        links = np.array([index for index, _ in found], dtype=np.int64)
        result.append(ShapeSet(
            kind=kind,
            links=links,
            offsets_m=np.array([s.position_m for _, s in found], dtype=float) - origins[links],
            quats=np.array([s.orientation_xyzw for _, s in found], dtype=float),
            sizes_m=np.array([s.size_m for _, s in found], dtype=float),
            colors=np.clip(np.round(np.array([s.rgba for _, s in found]) * 255.0), 0, 255)
            .astype(np.uint8),
        ))
    return result


def development_poses(plan: BodyPlan, x_m: float, y_m: float, yaw_rad: float) -> np.ndarray:
    """(L, 7) link frames of the plan at its development pose, turned by ``yaw_rad`` and moved to
    (``x_m``, ``y_m``): where a newborn shows until its first pose sample."""
    q = np.array(yaw_quat(yaw_rad))
    origins = frame_origins(plan)
    poses = np.empty((len(origins), 7))
    poses[:, :3] = quat_rotate(np.broadcast_to(q, (len(origins), 4)), origins)
    poses[:, :3] += (x_m, y_m, 0.0)
    poses[:, 3:] = q
    return poses


def _shape_archetype(shapes: ShapeSet, centres: np.ndarray, quats: np.ndarray) -> Any:
    """The full archetype of a shape set (sizes, colours and pose)."""
    sizes, colors = shapes.sizes_m, shapes.colors
    if shapes.kind == "box":
        return rr.Boxes3D(centers=centres, half_sizes=0.5 * sizes, quaternions=quats,
                          colors=colors, fill_mode="solid")
    if shapes.kind == "cylinder":
        return rr.Cylinders3D(centers=centres, radii=sizes[:, 0], lengths=sizes[:, 1],
                              quaternions=quats, colors=colors, fill_mode="solid")
    return rr.Ellipsoids3D(centers=centres, half_sizes=np.repeat(sizes[:, :1], 3, axis=1),
                           quaternions=quats, colors=colors, fill_mode="solid")


def _pose_update(kind: str, centres: np.ndarray, quats: np.ndarray) -> Any:
    """A partial update of a shape set: centres and orientations only."""
    if kind == "box":
        return rr.Boxes3D.from_fields(centers=centres, quaternions=quats)
    if kind == "cylinder":
        return rr.Cylinders3D.from_fields(centers=centres, quaternions=quats)
    return rr.Ellipsoids3D.from_fields(centers=centres, quaternions=quats)


# ---------------------------------------------------------------------- the recording


class ArenaRecording:
    """Records an arena run to ``path`` (and a viewer); an ArenaObserver (module doc).

    Open with :meth:`open`; call :meth:`close` at the end (or use as a context manager).
    """

    def __init__(self, stream: rr.RecordingStream, path: Path | None, config: ArenaConfig, *,
                 sample_hz: float, viewer_url: str | None, flush_interval_s: float):
        self.stream, self.path, self.config = stream, path, config
        self.viewer_url = viewer_url
        self.pose_interval_ticks = max(1, round(CHECK_HZ / sample_hz))
        self.flush_interval_s = flush_interval_s
        self._shapes: dict[int, list[ShapeSet]] = {}
        self._last_xyz: dict[int, tuple[float, float, float]] = {}
        self._nodes: dict[int, tuple[str, tuple[int, int, int, int]]] = {}
        self._edges: list[tuple[str, str]] = []
        self._batch_cache: tuple[tuple[tuple[int, int], ...], PoseBatch] | None = None
        self._last_flush = time.monotonic()
        self._viewer_warned = False
        self._closed = False

    @classmethod
    def open(cls, path: str | Path | None, config: ArenaConfig, *, viewer_url: str | None = None,
             sample_hz: float | None = None, recording_id: str | None = None,
             flush_interval_s: float = 2.0) -> ArenaRecording:
        """Record to the file ``path`` (overwritten; None: no file) and, with
        ``viewer_url`` (e.g. ``rerun+http://127.0.0.1:9876/proxy``), to a viewer as well.
        ``sample_hz``: pose samples per simulated second (default: ``recording.sample_hz``);
        ``flush_interval_s``: wall time between two flushes of the file."""
        if path is not None:
            path = Path(path)
            path.parent.mkdir(parents=True, exist_ok=True)
        hz = config.recording.sample_hz if sample_hz is None else sample_hz
        if not (math.isfinite(hz) and hz > 0.0):
            raise ValueError(f"sample_hz must be positive, got {hz}")
        stream = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id)
        sinks: list[Any] = [] if path is None else [rr.FileSink(path)]
        if viewer_url is not None:
            sinks.append(rr.GrpcSink(viewer_url))
        stream.set_sinks(*sinks, default_blueprint=arena_blueprint())
        recording = cls(stream, path, config, sample_hz=hz, viewer_url=viewer_url,
                        flush_interval_s=flush_interval_s)
        recording._log_scene()
        return recording

    # ------------------------------------------------------------------ the observer

    def event(self, event: ArenaEvent, residents: dict[int, Resident]) -> None:
        """Log one event at its time: a text line, and for births and deaths the robot."""
        self.stream.set_time(SIM_TIME, duration=event.time_s)
        if event.kind == "birth" and event.subject is not None:
            self._birth(event, residents.get(event.subject))
        elif event.kind == "death" and event.subject is not None:
            self._death(event)
        level = rr.TextLogLevel.WARN if event.kind in ("death", "miscarriage") else (
            rr.TextLogLevel.INFO)
        self.stream.log("log", rr.TextLog(event_text(event), level=level))
        self._maybe_flush()

    def poses(self, time_s: float, poses: dict[int, np.ndarray],
              residents: dict[int, Resident]) -> None:
        """Log every robot's shapes at ``time_s`` from its (L, 7) link frames: one batched numpy
        placement for all robots, then one log call per robot and shape kind."""
        self.stream.set_time(SIM_TIME, duration=time_s)
        known: list[int] = []
        for robot_id, frames in poses.items():
            if robot_id in self._shapes:
                known.append(robot_id)
            elif robot_id in residents:
                self._add_robot(residents[robot_id], np.asarray(frames, dtype=float))
        if not known:
            return
        frames_all = np.concatenate([np.asarray(poses[i], dtype=float) for i in known])
        batch = self._batch(tuple((i, len(poses[i])) for i in known))
        centres, quats = batch.place(frames_all)
        for (robot_id, kind), start, stop in batch.slices:
            self.stream.log(_robot_entity(robot_id, kind),
                            _pose_update(kind, centres[start:stop], quats[start:stop]))
        bases = frames_all[batch.base_rows, :3]
        for robot_id, base in zip(known, bases, strict=True):
            self._last_xyz[robot_id] = (float(base[0]), float(base[1]), float(base[2]))

    def _batch(self, layout: tuple[tuple[int, int], ...]) -> PoseBatch:
        """The shapes of the robots in ``layout`` ((id, links) in the order of their frames)
        as one ShapeSet, cached while the population stays the same."""
        if self._batch_cache is None or self._batch_cache[0] != layout:
            self._batch_cache = (layout, PoseBatch.of(
                [(robot_id, self._shapes[robot_id]) for robot_id, _ in layout],
                [links for _, links in layout]))
        return self._batch_cache[1]

    def census(self, row: CensusRow) -> None:
        """Population size, adults and the adults' median and best fitness at ``row.time_s``."""
        self.stream.set_time(SIM_TIME, duration=row.time_s)
        for entity, value in (("population/size", row.population),
                              ("population/adults", row.adults),
                              ("fitness/median", row.median_fitness),
                              ("fitness/best", row.best_fitness)):
            if math.isfinite(value):
                self.stream.log(entity, rr.Scalars(float(value)))
        self._maybe_flush()

    # ------------------------------------------------------------------ lifetime

    def flush(self) -> None:
        """Hand everything logged so far to the sinks (the file at least; a viewer that
        cannot be reached is reported once in the log and otherwise ignored)."""
        self._last_flush = time.monotonic()
        try:
            self.stream.flush(timeout_sec=0.2 if self._viewer_warned else 5.0)
        except RuntimeError as error:  # the gRPC sink; the file sink is flushed before it
            if self.viewer_url is None:
                raise
            if not self._viewer_warned:
                log.warning("live viewer at %s: %s", self.viewer_url, error)
                self._viewer_warned = True

    def close(self) -> None:
        """Flush, write the file's footer and close; safe to call twice."""
        if self._closed:
            return
        self._closed = True
        self.flush()
        self.stream.disconnect()

    def __enter__(self) -> ArenaRecording:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self.close()

    # ------------------------------------------------------------------ parts

    def _maybe_flush(self) -> None:
        if time.monotonic() - self._last_flush >= self.flush_interval_s:
            self.flush()

    def _log_scene(self) -> None:
        settings = ArenaSettings(size_m=self.config.arena.size_m)  # the world's walls
        half, thick, height = settings.half_size_m, settings.wall_thickness_m, (
            settings.wall_height_m)
        self.stream.log("arena", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self.stream.log("arena/floor", rr.Boxes3D(
            centers=[[0.0, 0.0, -0.005]], half_sizes=[[half, half, 0.005]],
            colors=[FLOOR_RGBA], fill_mode="solid"), static=True)
        centres, half_sizes = wall_boxes(half, thick, height)
        self.stream.log("arena/walls", rr.Boxes3D(
            centers=centres, half_sizes=half_sizes, colors=[WALL_RGBA], fill_mode="solid"),
            static=True)
        for entity, name in (("population/size", "robots"), ("population/adults", "adults"),
                             ("fitness/median", "median of adults"),
                             ("fitness/best", "best adult")):
            self.stream.log(entity, rr.SeriesLines(names=name), static=True)

    def _birth(self, event: ArenaEvent, resident: Resident | None) -> None:
        detail = event.detail
        x, y = float(detail.get("x_m", 0.0)), float(detail.get("y_m", 0.0))
        assert event.subject is not None
        self.stream.log(f"arena/births/{event.subject}", rr.Points3D(
            [[x, y, 0.01]], radii=MARKER_RADIUS_M, colors=[BIRTH_RGBA],
            labels=[f"#{event.subject}"], show_labels=False))
        if resident is not None and event.subject not in self._shapes:
            frames = development_poses(resident.plan, x, y, float(detail.get("yaw_rad", 0.0)))
            self._add_robot(resident, frames, origin=str(detail.get("origin", "birth")))

    def _add_robot(self, resident: Resident, frames: np.ndarray, origin: str | None = None) -> None:
        """Log a robot's shapes in full at ``frames`` and add it to the family graph."""
        self._shapes[resident.id] = sets = shape_sets(resident.plan)
        self._last_xyz[resident.id] = (float(frames[0, 0]), float(frames[0, 1]),
                                       float(frames[0, 2]))
        for shapes in sets:
            centres, quats = shapes.place(frames)
            self.stream.log(_robot_entity(resident.id, shapes.kind),
                            _shape_archetype(shapes, centres, quats))
        colour = ORIGIN_RGBA.get(origin or resident.origin, ORIGIN_RGBA["birth"])
        self._nodes[resident.id] = (f"#{resident.id}", colour)
        self._edges.extend((str(p), str(resident.id)) for p in resident.parents)
        self._log_family()

    def _death(self, event: ArenaEvent) -> None:
        robot_id = event.subject
        assert robot_id is not None
        self.stream.log(f"arena/robots/{robot_id}", rr.Clear(recursive=True))
        self._shapes.pop(robot_id, None)
        place = self._last_xyz.pop(robot_id, None)
        if place is not None:
            cause = event.detail.get("cause", "?")
            self.stream.log(f"arena/deaths/{robot_id}", rr.Points3D(
                [[place[0], place[1], 0.01]], radii=MARKER_RADIUS_M, colors=[DEATH_RGBA],
                labels=[f"#{robot_id} {cause}"], show_labels=False))
        if robot_id in self._nodes:
            self._nodes[robot_id] = (self._nodes[robot_id][0], DEAD_NODE_RGBA)
            self._log_family()

    def _log_family(self) -> None:
        ids = sorted(self._nodes)
        self.stream.log("family", rr.GraphNodes(
            [str(i) for i in ids], labels=[self._nodes[i][0] for i in ids],
            colors=[self._nodes[i][1] for i in ids]))
        known = {str(i) for i in ids}
        edges = [e for e in self._edges if e[0] in known]
        self.stream.log("family", rr.GraphEdges(edges, graph_type="directed"))


def wall_boxes(half_m: float, thick_m: float, height_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(centres, half sizes) (4, 3) of the four walls around a floor of half side ``half_m``,
    as :class:`ecosystem.sim.arena.ArenaWorld` builds them."""
    long_half = half_m + thick_m
    offset = half_m + 0.5 * thick_m
    centres = np.array([[offset, 0.0, 0.5 * height_m], [-offset, 0.0, 0.5 * height_m],
                        [0.0, offset, 0.5 * height_m], [0.0, -offset, 0.5 * height_m]])
    half_sizes = np.array([[0.5 * thick_m, long_half, 0.5 * height_m]] * 2
                          + [[long_half, 0.5 * thick_m, 0.5 * height_m]] * 2)
    return centres, half_sizes


def _robot_entity(robot_id: int, kind: str) -> str:
    return f"arena/robots/{robot_id}/{ENTITY_OF_KIND[kind]}"


def _ids(ids: Sequence[int]) -> str:
    return ", ".join(f"#{i}" for i in ids)


def event_text(event: ArenaEvent) -> str:
    """One line for the text log, e.g. ``t 15.0 s  death #4: flung (age 12.3 s, 1.20 cm/s)``."""
    d: Mapping[str, Any] = event.detail
    who = f"#{event.subject}" if event.subject is not None else "?"
    if event.kind == "birth":
        parents = f" of {_ids(event.others)}" if event.others else ""
        text = (f"birth {who} ({d.get('origin', '?')}{parents}) at "
                f"({d.get('x_m', math.nan):.2f}, {d.get('y_m', math.nan):.2f}) m, "
                f"population {d.get('population', '?')}")
    elif event.kind == "death":
        text = (f"death {who}: {d.get('cause', '?')} (age {d.get('age_s', math.nan):.1f} s, "
                f"{d.get('fitness', math.nan):.2f} cm/s)")
    elif event.kind == "mature":
        text = f"mature {who}, infancy fitness {d.get('infancy_fitness', math.nan):.2f} cm/s"
    elif event.kind == "mating":
        child = f" -> #{d['child']}" if "child" in d else ""
        text = f"mating {who} with {_ids(event.others)}: {d.get('outcome', '?')}{child}"
    elif event.kind == "miscarriage":
        text = f"miscarriage {who} of {_ids(event.others)}: {d.get('reason', '?')}"
    elif event.kind == "reseed":
        text = f"reseed {who} (population {d.get('population', '?')})"
    else:
        text = f"{event.kind} {who}"
    return f"t {event.time_s:.1f} s  {text}"


def repair_recording(path: str | Path) -> bool:
    """Give a recording cut short by a kill its footer (``rerun rrd migrate``, which keeps the
    old file as ``*.backup.rrd``); False when the rerun CLI is missing or fails."""
    rerun = shutil.which("rerun")
    if rerun is None:
        return False
    result = subprocess.run([rerun, "rrd", "migrate", str(path)], capture_output=True,
                            text=True, timeout=600, check=False)
    return result.returncode == 0


__all__ = [
    "ArenaRecording",
    "arena_blueprint",
    "development_poses",
    "event_text",
    "frame_origins",
    "repair_recording",
    "shape_sets",
    "wall_boxes",
]
