"""The arena's Rerun recording: a valid file with the scene, robots over their lives, events,
census series and the family graph; a dead robot's entities cleared."""

from __future__ import annotations

import shutil
import subprocess
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from bodies.kinematics import trajectory_link_motions
from bodies.library import reference_plan
from bodies.plan import BodyPlan
from ecosystem.experiment.arena_config import ArenaConfig
from ecosystem.experiment.arena_rows import ArenaEvent, CensusRow
from ecosystem.life.arena.resident import Resident
from ecosystem.runs.arena_recording import (
    ArenaRecording,
    development_poses,
    event_text,
    frame_origins,
    shape_sets,
)
from tests.ecosystem.arena_fakes import GENOTYPE

Rows = dict[str, list[tuple[frozenset[str], float | None]]]


def resident(robot_id: int, plan: BodyPlan, parents: tuple[int, ...] = (),
             origin: str = "initial") -> Resident:
    return Resident(id=robot_id, parents=parents, origin=origin, born_s=0.0, genotype=GENOTYPE,
                    plan=plan, brain=None, born_candidate=None, descriptors={})


def chunks(path: Path) -> Rows:
    """entity -> [(column names, sim_time s or None)] per row."""
    rows: Rows = defaultdict(list)
    for chunk in RrdReader(path).stream().to_chunks():
        batch = chunk.to_record_batch()
        names = frozenset(batch.schema.names)
        times = (batch.column("sim_time").cast("int64").to_pylist()
                 if "sim_time" in names else [None] * batch.num_rows)
        for t in times:
            rows[str(chunk.entity_path)].append((names, None if t is None else t * 1e-9))
    return rows


def timed(rows: Rows, entity: str) -> list[float]:
    """The sim_time of every row of ``entity`` on the timeline (static rows left out)."""
    return [t for _, t in rows[entity] if t is not None]


def verify(path: Path) -> None:
    rerun = shutil.which("rerun")
    if rerun is None:
        pytest.skip("the rerun CLI is not installed")
    result = subprocess.run([rerun, "rrd", "verify", str(path)], capture_output=True, text=True,
                            timeout=60, check=False)
    assert result.returncode == 0, result.stderr


def birth(seq: int, t: float, child: int, parents: tuple[int, ...], origin: str) -> ArenaEvent:
    return ArenaEvent(seq=seq, time_s=t, kind="birth", subject=child, others=parents,
                      detail={"origin": origin, "x_m": 0.5 * child, "y_m": -0.3, "yaw_rad": 0.4,
                              "population": child + 1, "population_fitness": [1.0]})


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    plan = reference_plan("gecko")
    path = tmp_path_factory.mktemp("arena") / "arena.rrd"
    residents = {i: resident(i, plan) for i in (0, 1)}
    with ArenaRecording.open(path, ArenaConfig(), sample_hz=5.0) as recording:
        assert recording.pose_interval_ticks == 2
        for seq, i in enumerate((0, 1)):
            recording.event(birth(seq, 0.0, i, (), "initial"), residents)
        for step in range(1, 11):  # 0.2 .. 2.0 s
            t = 0.2 * step
            if step == 5:
                residents[2] = resident(2, plan, (0, 1), "birth")
                recording.event(birth(2, t, 2, (0, 1), "birth"), residents)
            if step == 8:
                del residents[0]
                recording.event(ArenaEvent(seq=3, time_s=t, kind="death", subject=0, others=(),
                                           detail={"cause": "flung", "age_s": t,
                                                   "fitness": 1.5}), residents)
            frames = {i: development_poses(plan, 0.5 * i + 0.01 * step, 0.0, 0.1 * step)
                      for i in residents}
            recording.poses(t, frames, residents)
            if step % 5 == 0:
                recording.census(CensusRow(time_s=t, population=len(residents), adults=1,
                                           births=1, deaths=0, median_fitness=1.0,
                                           best_fitness=float("nan")))
    return path


def test_file_verifies(recorded: Path) -> None:
    verify(recorded)


def test_scene_robots_events_series_and_graph(recorded: Path) -> None:
    rows = chunks(recorded)
    for entity in ("/arena/floor", "/arena/walls"):
        assert [t for _, t in rows[entity]] == [None]  # static
    # robot 1 lives throughout: its full shapes at birth, then one update per pose sample
    assert len(timed(rows, "/arena/robots/1/boxes")) == 1 + 10
    # robot 2 is born at 1.0 s (full shapes at birth, then six samples 1.0 .. 2.0 s)
    times_2 = timed(rows, "/arena/robots/2/boxes")
    assert len(times_2) == 1 + 6 and min(times_2) == pytest.approx(1.0)
    assert rows["/arena/births/2"] and rows["/arena/deaths/0"]
    assert len(rows["/log"]) == 4  # three births, one death
    assert timed(rows, "/population/size") == [1.0, 2.0]
    assert timed(rows, "/fitness/median") == [1.0, 2.0]
    assert timed(rows, "/fitness/best") == []  # NaN (no adult) is not logged
    family = rows["/family"]
    assert any(any("GraphEdges" in n for n in names) for names, _ in family)


def test_a_dead_robot_is_cleared_and_no_longer_logged(recorded: Path) -> None:
    rows = chunks(recorded)
    clears = [t for names, t in rows["/arena/robots/0"] if any("Clear" in n for n in names)]
    assert clears == [pytest.approx(1.6)]
    assert max(timed(rows, "/arena/robots/0/boxes")) < 1.6


def test_shapes_follow_the_link_frames_of_forward_kinematics() -> None:
    """A shape at development-pose point s moves to R s + t with its link's motion (R, t);
    the link frames are the frame origins carried by the same motion."""
    plan = reference_plan("gecko")
    rng = np.random.default_rng(3)
    angles = rng.uniform(-0.8, 0.8, (1, len(plan.active_joints)))
    q = np.array([[0.1, -0.2, 0.3, 0.9]]) / np.linalg.norm([0.1, -0.2, 0.3, 0.9])
    motions = trajectory_link_motions(plan, np.array([[0.4, -1.0, 0.2]]), q, angles)[0]
    from scipy.spatial.transform import Rotation

    rotations = Rotation.from_quat(motions[:, 3:])
    frames = np.hstack([rotations.apply(frame_origins(plan)) + motions[:, :3], motions[:, 3:]])
    for shapes in shape_sets(plan):
        centres, quats = shapes.place(frames)
        link_shapes = [s for link in plan.links for s in link.shapes if s.kind == shapes.kind]
        expected = [rotations[i].apply(s.position_m) + motions[i, :3]
                    for i, s in zip(shapes.links, link_shapes, strict=True)]
        np.testing.assert_allclose(centres, expected, atol=1e-12)
        expected_q = (rotations[shapes.links] * Rotation.from_quat(shapes.quats)).as_quat()
        np.testing.assert_allclose(np.abs(np.sum(quats * expected_q, axis=1)), 1.0, atol=1e-12)


def test_event_lines_name_the_cause_of_death() -> None:
    death = ArenaEvent(seq=9, time_s=12.34, kind="death", subject=4, others=(),
                       detail={"cause": "tipped", "age_s": 10.0, "fitness": 0.5})
    assert event_text(death) == "t 12.3 s  death #4: tipped (age 10.0 s, 0.50 cm/s)"
    mating = ArenaEvent(seq=10, time_s=1.0, kind="mating", subject=1, others=(2,),
                        detail={"outcome": "conceived", "child": 7})
    assert "mating #1 with #2: conceived -> #7" in event_text(mating)
