"""Recording to Rerun (``.rrd`` files): episodes, scalar series and text.

Recording is a hook: brains and bodies never call Rerun. :class:`RerunRecorder` implements the
simulator's :class:`ecosystem.sim.recording.EpisodeRecorder` and writes the episode it is handed
to a file through its own ``rr.RecordingStream`` (no global recording), in columns
(``send_columns``: one call per entity for a whole episode). Recorded episodes are sampled at
:data:`ecosystem.sim.recording.RECORDING_SAMPLE_HZ` (``ecosystem.sim.episode.recording_settings``).

Layout of one episode under an entity prefix ``P`` (default ``"episode"``), on the ``sim_time``
timeline (seconds since the start of the episode, after settling):

* ``P/world``: z-up view coordinates; ``P/world/ground``: the ground plane (static);
* ``P/world/body/<link>``: the link's rigid motion (``Transform3D``) over time, and beneath it
  ``boxes``, ``cylinders``, ``spheres``: the link's shapes at the development pose (static);
* ``P/world/trajectory``: the base trajectory as a line strip (static);
* ``P/world/trajectories/centre_of_mass`` and ``P/world/trajectories/<foot link>``: the whole
  body's centre-of-mass path and the path of every link named ``*foot`` (the biped's swing
  feet), line strips (static);
* ``P/joints/<joint>/angle_rad`` and ``target_rad``: time series per active joint;
* ``P/fitness``: the fitness, reason and terms as a text document, and ``P/fitness/<term>`` as
  scalars at the end of the episode; ``P/genome``: the genome text, when given.

Every file opens in a layout (a blueprint, :mod:`ecosystem.runs.blueprints`): with
``episode_layout`` (the default) the first episode recorded sends the episode layout for its
prefix; a caller with its own layout passes ``episode_layout=False`` and calls
:meth:`RerunRecorder.send_blueprint`. ``viewer_url`` streams the same data to a running viewer
(``rerun+http://HOST:PORT/proxy``) while the file is written.

Learning (``tol learn``), run recordings (:mod:`ecosystem.runs.run_recording`) and the studies
use the small general API too: :meth:`RerunRecorder.log_series` (learning curves,
population statistics per generation), :meth:`RerunRecorder.log_text`.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Sequence
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING, Any

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from scipy.spatial.transform import Rotation

from bodies.kinematics import trajectory_link_motions
from bodies.plan import BodyPlan, Shape
from ecosystem.runs.blueprints import episode_blueprint

if TYPE_CHECKING:
    from ecosystem.sim.outcome import Outcome

log = logging.getLogger(__name__)

APPLICATION_ID = "triangle_of_life"
SIM_TIME = "sim_time"
GROUND_HALF_SIZE_M = 2.0


def entity_part(name: str) -> str:
    """``name`` as one entity path part (Rerun escapes what a path part cannot hold)."""
    return str(rr.escape_entity_path_part(name))


class RerunRecorder:
    """Writes one ``.rrd`` file through a private ``rr.RecordingStream``.

    ``prefix`` is where :meth:`record_episode` puts episodes (override per call); ``genome_text``
    is logged with every episode when given; ``viewer_url``: also stream to that viewer;
    ``episode_layout``: send the episode blueprint with the first episode. Use as a context
    manager or call :meth:`close` (which writes the file's footer).
    """

    def __init__(
        self,
        path: str | Path,
        *,
        application_id: str = APPLICATION_ID,
        recording_id: str | None = None,
        prefix: str = "episode",
        genome_text: str | None = None,
        viewer_url: str | None = None,
        episode_layout: bool = True,
    ):
        self.path = Path(path)
        self.prefix = prefix
        self.genome_text = genome_text
        self.viewer_url = viewer_url
        self.stream = rr.RecordingStream(application_id, recording_id=recording_id)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        sinks: list[Any] = [rr.FileSink(self.path)]
        if viewer_url is not None:
            sinks.append(rr.GrpcSink(viewer_url))
        self.stream.set_sinks(*sinks)
        self._layout_pending = episode_layout
        self.viewer_failed = False
        """Whether the viewer could not be reached when the file was closed."""
        self._closed = False

    # ------------------------------------------------------------------ general API

    def log_series(
        self,
        entity: str,
        values: Sequence[float] | np.ndarray,
        *,
        timeline: str = "evaluation",
        steps: Sequence[int] | np.ndarray | None = None,
        seconds: Sequence[float] | np.ndarray | None = None,
        name: str | None = None,
    ) -> None:
        """A scalar series in one column: at ``steps`` (sequence timeline, default 0..n-1) or at
        ``seconds`` (duration timeline). ``name`` labels the plotted line."""
        data = np.asarray(values, dtype=float).reshape(-1)
        if seconds is not None:
            index = rr.TimeColumn(timeline, duration=np.asarray(seconds, dtype=float))
        else:
            sequence = np.arange(len(data)) if steps is None else np.asarray(steps)
            index = rr.TimeColumn(timeline, sequence=sequence.astype(np.int64))
        if name is not None:
            self.stream.log(entity, rr.SeriesLines(names=name), static=True)
        self.stream.send_columns(entity, indexes=[index], columns=rr.Scalars.columns(scalars=data))

    def log_text(self, entity: str, text: str, *, media_type: str = "text/markdown") -> None:
        """A static text document (markdown by default)."""
        self.stream.log(entity, rr.TextDocument(text, media_type=media_type), static=True)

    def send_blueprint(self, blueprint: rrb.Blueprint) -> None:
        """Make ``blueprint`` the layout the file (and a viewer) opens in."""
        self.stream.send_blueprint(blueprint, make_active=True, make_default=True)

    # ------------------------------------------------------------------ episodes

    def record_episode(
        self,
        plan: BodyPlan,
        outcome: Outcome,
        *,
        link_motions: np.ndarray | None = None,
        prefix: str | None = None,
        genome_text: str | None = None,
    ) -> None:
        """Log a whole episode under ``prefix`` (see the module doc for the layout).

        Without ``link_motions`` they are rebuilt from the outcome by forward kinematics.
        """
        prefix = self.prefix if prefix is None else prefix
        if link_motions is None:
            link_motions = trajectory_link_motions(
                plan, outcome.base_positions_m, outcome.base_orientations_xyzw,
                outcome.joint_angles_rad,
            )
        times = np.asarray(outcome.times_s, dtype=float)
        self._log_ground(prefix)
        self._log_body(prefix, plan, times, link_motions)
        self._log_trajectory(prefix, outcome.base_positions_m)
        self._log_mass_and_feet(prefix, plan, link_motions)
        self._log_joints(prefix, outcome, times)
        self._log_fitness(prefix, outcome, times)
        text = genome_text if genome_text is not None else self.genome_text
        if text is not None:
            self.log_text(f"{prefix}/genome", text, media_type="text/plain")
        if self._layout_pending:
            self._layout_pending = False
            self.send_blueprint(episode_blueprint(prefix, joint_names(outcome)))

    def _log_ground(self, prefix: str) -> None:
        self.stream.log(f"{prefix}/world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self.stream.log(
            f"{prefix}/world/ground",
            rr.Boxes3D(
                centers=[[0.0, 0.0, -0.0005]],
                half_sizes=[[GROUND_HALF_SIZE_M, GROUND_HALF_SIZE_M, 0.0005]],
                colors=[[90, 110, 90, 255]],
                fill_mode="solid",
            ),
            static=True,
        )

    def _log_body(
        self, prefix: str, plan: BodyPlan, times: np.ndarray, motions: np.ndarray
    ) -> None:
        index = [rr.TimeColumn(SIM_TIME, duration=times)]
        for link_index, link in enumerate(plan.links):
            entity = f"{prefix}/world/body/{entity_part(link.name or f'link{link_index}')}"
            for kind, archetype in _shape_archetypes(link.shapes).items():
                self.stream.log(f"{entity}/{kind}", archetype, static=True)
            self.stream.send_columns(
                entity,
                indexes=index,
                columns=rr.Transform3D.columns(
                    translation=motions[:, link_index, :3],
                    quaternion=motions[:, link_index, 3:],
                ),
            )

    def _log_trajectory(self, prefix: str, positions: np.ndarray) -> None:
        if len(positions) < 2:
            return
        self.stream.log(
            f"{prefix}/world/trajectory",
            rr.LineStrips3D([np.asarray(positions, dtype=float)], colors=[[230, 80, 40, 255]]),
            static=True,
        )

    def _log_mass_and_feet(self, prefix: str, plan: BodyPlan, link_motions: np.ndarray) -> None:
        """The whole body's centre-of-mass path and each foot link's path (links named
        ``*foot``, e.g. the biped's ``L.foot``), as static line strips."""
        if len(link_motions) < 2:
            return
        coms = np.array([link.com_m for link in plan.links], dtype=float)
        masses = np.array([link.mass_kg for link in plan.links], dtype=float)
        flat = link_motions.reshape(-1, 7)
        points = Rotation.from_quat(flat[:, 3:]).apply(np.tile(coms, (len(link_motions), 1)))
        points = (points + flat[:, :3]).reshape(len(link_motions), len(plan.links), 3)
        com = (points * masses[None, :, None]).sum(axis=1) / masses.sum()
        self.stream.log(f"{prefix}/world/trajectories/centre_of_mass",
                        rr.LineStrips3D([com], colors=[[40, 120, 230, 255]]), static=True)
        for index, link in enumerate(plan.links):
            if link.name.endswith("foot"):
                self.stream.log(
                    f"{prefix}/world/trajectories/{entity_part(link.name)}",
                    rr.LineStrips3D([points[:, index]], colors=[[240, 180, 30, 255]]),
                    static=True,
                )

    def _log_joints(self, prefix: str, outcome: Outcome, times: np.ndarray) -> None:
        index = [rr.TimeColumn(SIM_TIME, duration=times)]
        for column, name in enumerate(joint_names(outcome)):
            entity = f"{prefix}/joints/{entity_part(name)}"
            for series, data in (
                ("angle_rad", outcome.joint_angles_rad[:, column]),
                ("target_rad", outcome.joint_targets_rad[:, column]),
            ):
                self.stream.send_columns(
                    f"{entity}/{series}", indexes=index,
                    columns=rr.Scalars.columns(scalars=np.asarray(data, dtype=float)),
                )

    def _log_fitness(self, prefix: str, outcome: Outcome, times: np.ndarray) -> None:
        summary = outcome.summary()
        lines = [
            f"# fitness {summary['fitness']:.6g}",
            "",
            f"reason: **{summary['reason']}**, simulated {summary['seconds_simulated']:g} s",
            "",
            "| term | value |",
            "| --- | --- |",
            *(f"| {name} | {value:.6g} |" for name, value in summary["terms"].items()),
        ]
        self.log_text(f"{prefix}/fitness", "\n".join(lines))
        end = float(times[-1]) if len(times) else 0.0
        self.stream.set_time(SIM_TIME, duration=end)
        for name, value in {"fitness": outcome.fitness, **outcome.terms}.items():
            self.stream.log(f"{prefix}/fitness/{entity_part(name)}", rr.Scalars(float(value)))
        self.stream.reset_time()

    # ------------------------------------------------------------------ lifetime

    def close(self) -> None:
        """Flush, write the file's footer and close; safe to call twice. A viewer that
        cannot be reached does not stop the file (it is reported once in the log)."""
        if self._closed:
            return
        self._closed = True
        try:
            self.stream.flush(timeout_sec=10.0)
        except RuntimeError as error:  # the gRPC sink; the file sink is flushed before it
            if self.viewer_url is None:
                raise
            self.viewer_failed = True
            log.warning("live viewer at %s: %s", self.viewer_url, error)
        self.stream.disconnect()

    def __enter__(self) -> RerunRecorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()


def joint_names(outcome: Outcome) -> tuple[str, ...]:
    """The outcome's joint names (their column numbers when it has none)."""
    return tuple(outcome.joint_names) or tuple(
        str(i) for i in range(outcome.joint_angles_rad.shape[1])
    )


def _rgba8(shapes: Sequence[Shape]) -> np.ndarray:
    return np.clip(np.round(np.array([s.rgba for s in shapes]) * 255.0), 0, 255).astype(np.uint8)


def _shape_archetypes(shapes: Sequence[Shape]) -> dict[str, Any]:
    """Rerun archetypes for a link's shapes at the development pose, one per kind."""
    result: dict[str, Any] = {}
    boxes = [s for s in shapes if s.kind == "box"]
    cylinders = [s for s in shapes if s.kind == "cylinder"]
    spheres = [s for s in shapes if s.kind == "sphere"]
    if boxes:
        result["boxes"] = rr.Boxes3D(
            centers=[s.position_m for s in boxes],
            half_sizes=[[v / 2.0 for v in s.size_m] for s in boxes],
            quaternions=[s.orientation_xyzw for s in boxes],
            colors=_rgba8(boxes),
            fill_mode="solid",
        )
    if cylinders:
        result["cylinders"] = rr.Cylinders3D(
            centers=[s.position_m for s in cylinders],
            radii=[s.size_m[0] for s in cylinders],
            lengths=[s.size_m[1] for s in cylinders],
            quaternions=[s.orientation_xyzw for s in cylinders],
            colors=_rgba8(cylinders),
            fill_mode="solid",
        )
    if spheres:
        result["spheres"] = rr.Ellipsoids3D(
            centers=[s.position_m for s in spheres],
            half_sizes=[[s.size_m[0]] * 3 for s in spheres],
            colors=_rgba8(spheres),
            fill_mode="solid",
        )
    return result


def record_episode(
    path: str | Path,
    plan: BodyPlan,
    outcome: Outcome,
    *,
    link_motions: np.ndarray | None = None,
    genome_text: str | None = None,
    prefix: str = "episode",
) -> Path:
    """Write one episode to a new ``.rrd`` file at ``path`` and return the path.

    Without ``link_motions`` (from a recorder passed to the episode), the links are placed by
    forward kinematics from the outcome's base trajectory and joint angles.
    """
    with RerunRecorder(path, prefix=prefix, genome_text=genome_text) as recorder:
        recorder.record_episode(plan, outcome, link_motions=link_motions)
    return Path(path)


def genome_json_text(data: Any) -> str:
    """Pretty JSON for a genome given as text or as a JSON-able value."""
    if isinstance(data, str):
        try:
            return json.dumps(json.loads(data), indent=2)
        except json.JSONDecodeError:
            return data
    return json.dumps(data, indent=2)


__all__ = [
    "APPLICATION_ID",
    "SIM_TIME",
    "RerunRecorder",
    "entity_part",
    "genome_json_text",
    "joint_names",
    "record_episode",
]
