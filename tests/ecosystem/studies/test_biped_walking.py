"""The biped walks with the hand-tuned pattern; tol simulate and tol biped with walking patterns."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from bodies.library import reference_plan
from brains import make_brain
from brains.walking_engine import HAND_TUNED
from ecosystem.cli.main import main
from ecosystem.sim.episode import EpisodeSettings, run_episode

HAND_TUNED_FILE = {"n_step_ph": 58, "h_COM": 0.285, "h_foot": 0.032, "w_feet": 0.038}


def test_hand_tuned_pattern_walks_ten_seconds_without_falling() -> None:
    plan = reference_plan("biped")
    brain = make_brain("walking-engine", plan)
    outcome = run_episode(plan, brain.controller_for(np.asarray(HAND_TUNED)),
                          EpisodeSettings(seconds=10.0, fitness="walk"))
    assert outcome.ok and outcome.terms["fallen"] == 0.0
    assert outcome.terms["forward_speed_cm_s"] > 4.0
    assert abs(outcome.terms["dy_m"]) < 0.05  # straight ahead
    assert outcome.fitness > 0.0


def _write(tmp_path: Path, data: object) -> Path:
    path = tmp_path / "pattern.json"
    path.write_text(json.dumps(data))
    return path


def test_simulate_a_named_pattern_with_the_walk_fitness(tmp_path: Path, capsys) -> None:
    path = _write(tmp_path, HAND_TUNED_FILE)
    code = main(["simulate", "biped", "--brain", "walking-engine", "--params", str(path),
                 "--fitness", "walk", "--seconds", "3", "--json"])
    report = json.loads(capsys.readouterr().out)
    assert code == 0
    assert {"sigma_fb_rad2", "sigma_lr_rad2", "stability", "fallen"} <= set(report["terms"])
    assert not report["terms"]["fallen"] and math.isfinite(report["terms"]["stability"])


@pytest.mark.parametrize(
    ("pattern", "message"),
    [
        ({**HAND_TUNED_FILE, "h_COM": 0.5}, "(h_COM) = 0.5, is not in [0.27, 0.32]"),
        ({k: v for k, v in HAND_TUNED_FILE.items() if k != "w_feet"}, "missing 'w_feet'"),
        ({**HAND_TUNED_FILE, "speed": 1}, "unknown key 'speed'"),
    ],
)
@pytest.mark.parametrize("command", ["simulate", "biped"])
def test_bad_patterns_exit_2_with_one_line_naming_them(
    tmp_path: Path, capsys, pattern: dict, message: str, command: str
) -> None:
    path = _write(tmp_path, pattern)
    if command == "simulate":
        argv = ["simulate", "biped", "--brain", "walking-engine", "--params", str(path),
                "--fitness", "walk", "--seconds", "1"]
    else:
        argv = ["biped", "pattern", "--pattern", str(path)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and str(path) in err


def test_recording_shows_centre_of_mass_and_foot_paths(tmp_path: Path) -> None:
    from rerun.chunk import RrdReader

    path = tmp_path / "walk.rrd"
    pattern = _write(tmp_path, HAND_TUNED_FILE)
    assert main(["simulate", "biped", "--brain", "walking-engine", "--params", str(pattern),
                 "--fitness", "walk", "--seconds", "2", "--rrd", str(path)]) == 0
    entities = {str(chunk.entity_path) for chunk in RrdReader(path).stream().to_chunks()}
    for name in ("centre_of_mass", "L.foot", "R.foot"):
        assert f"/episode/world/trajectories/{name}" in entities


def test_learn_the_pattern_with_the_walk_fitness(capsys) -> None:
    code = main(["learn", "biped", "--brain", "walking-engine", "--learner", "hillclimb",
                 "--fitness", "walk", "--evaluations", "3", "--seconds", "2", "--workers", "1",
                 "--json"])
    report = json.loads(capsys.readouterr().out)
    assert code == 0 and len(report["curve"]) == 3
    assert len(report["best_parameters"]) == 4
    assert "stability" in report["best_outcome"]["terms"]


def test_the_experiments_evaluator_reports_every_episode_for_progress() -> None:
    from ecosystem.studies.biped.experiments import Evaluator

    seen: list[tuple[int, float]] = []
    short = EpisodeSettings(seconds=1.0, fitness="walk")
    with Evaluator(short, on_evaluation=lambda count, fitness: seen.append((count, fitness))) as ev:
        first = ev.fitness(np.asarray(HAND_TUNED))
        ev.fitness(np.asarray(HAND_TUNED))
    assert [count for count, _ in seen] == [1, 2]
    assert first > 0.0 and seen[0][1] == seen[1][1]  # the same pattern twice: the same fitness
