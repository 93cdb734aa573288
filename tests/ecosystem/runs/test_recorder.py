"""Rerun recording: a whole episode in columns, valid for `rerun rrd verify`, readable back."""

from __future__ import annotations

import shutil
import subprocess
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from bodies.library import reference_plan
from ecosystem.runs.recorder import RerunRecorder, record_episode
from ecosystem.sim.episode import EpisodeSettings, Outcome, recording_settings, run_episode
from ecosystem.sim.recording import RECORDING_SAMPLE_HZ, EpisodeRecorder


class Wave:
    def __init__(self, n: int):
        self.t, self.lags = 0.0, np.arange(n)

    def control(self, dt_s: float, sensors: object) -> np.ndarray:
        self.t += dt_s
        return 0.6 * np.sin(2 * np.pi * self.t - self.lags)


def rows_per_entity(path: Path) -> Counter[str]:
    rows: Counter[str] = Counter()
    for chunk in RrdReader(path).stream().to_chunks():
        rows[str(chunk.entity_path)] += chunk.num_rows
    return rows


def verify(path: Path) -> None:
    rerun = shutil.which("rerun")
    if rerun is None:
        pytest.skip("the rerun CLI is not installed")
    result = subprocess.run([rerun, "rrd", "verify", str(path)], capture_output=True, text=True,
                            timeout=120, check=False)
    assert result.returncode == 0, result.stderr


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Outcome]:
    plan = reference_plan("gecko")
    path = tmp_path_factory.mktemp("rrd") / "gecko.rrd"
    settings = recording_settings(EpisodeSettings(seconds=2.0))
    with RerunRecorder(path, genome_text='{"genome": "gecko"}') as recorder:
        assert isinstance(recorder, EpisodeRecorder)
        outcome = run_episode(plan, Wave(6), settings, recorder=recorder)
        recorder.log_series("learning/fitness", [0.5, 1.0, 2.0], name="fitness")
    return path, outcome


def test_episode_file_verifies_and_holds_every_entity(recorded: tuple[Path, Outcome]) -> None:
    path, outcome = recorded
    verify(path)
    rows = rows_per_entity(path)
    n = len(outcome.times_s)
    assert n == 61  # 2 s at 30 Hz, both ends
    plan = reference_plan("gecko")
    for link in plan.links:
        assert rows[f"/episode/world/body/{link.name}"] == n  # one transform per sample
        assert rows[f"/episode/world/body/{link.name}/boxes"] == 1  # static shapes
    for name in outcome.joint_names:
        assert rows[f"/episode/joints/{name}/angle_rad"] == n
        assert rows[f"/episode/joints/{name}/target_rad"] == n
    for entity in ("/episode/world/trajectory", "/episode/world/ground", "/episode/genome",
                   "/episode/fitness", "/episode/fitness/speed_cm_s"):
        assert rows[entity] == 1, entity
    assert rows["/learning/fitness"] >= 3


def test_record_episode_after_the_fact_uses_kinematics(tmp_path: Path) -> None:
    plan = reference_plan("spider")
    outcome = run_episode(plan, Wave(8), EpisodeSettings(seconds=1.0))
    path = record_episode(tmp_path / "spider.rrd", plan, outcome, prefix="replay")
    verify(path)
    rows = rows_per_entity(path)
    assert rows[f"/replay/world/body/{plan.links[1].name}"] == len(outcome.times_s)


def test_recording_settings_sample_at_the_one_recording_rate() -> None:
    settings = recording_settings(EpisodeSettings(seconds=1.0, steps_per_control=8))
    assert settings.control_hz == pytest.approx(30.0)
    assert settings.sample_hz == pytest.approx(RECORDING_SAMPLE_HZ)
    assert recording_settings(EpisodeSettings()).sample_hz == pytest.approx(RECORDING_SAMPLE_HZ)
    assert EpisodeSettings().sample_hz != RECORDING_SAMPLE_HZ  # so the next test compares two


def test_recorded_episode_has_the_fitness_of_an_unrecorded_one() -> None:
    plan = reference_plan("gecko")
    plain = run_episode(plan, Wave(6), EpisodeSettings(seconds=1.0))
    recorded = run_episode(plan, Wave(6), recording_settings(EpisodeSettings(seconds=1.0)))
    assert recorded.fitness == plain.fitness and recorded.terms == plain.terms
    assert len(recorded.times_s) == 31 and len(plain.times_s) == 11
