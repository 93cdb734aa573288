"""``tol hexapod`` and the ``ca`` brain in ``tol simulate`` / ``tol learn``: output, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ecosystem.cli.main import main
from tests.ecosystem.rrd_reading import view_origins


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_the_automaton_experiment_prints_json(capsys):
    code, out, _ = run(capsys, "hexapod", "automaton", "--generations", "2", "--seed", "1",
                       "--json")
    report = json.loads(out)
    assert code == 0 and len(report["best_per_generation"]) == 2
    assert len(report["best_table"]) == 384 and 0 <= report["tripod_fitness"] <= 1


@pytest.mark.parametrize(("content", "message"), [
    ([1] * 134, "135 entries, got 134"),
    ([2] * 135, "entry 0 is 2, outside [0, 1]"),
    ({"schema": 1, "kind": "table", "layout": "5-zone", "n_values": 4, "values": [0] * 384},
     "unknown discretization '5-zone'"),
])
def test_bad_tables_exit_2_with_one_line(capsys, tmp_path: Path, content, message):
    table = tmp_path / "table.json"
    table.write_text(json.dumps(content))
    code, _, err = run(capsys, "simulate", "hexapod", "--brain", "ca", "--params", str(table),
                       "--seconds", "1")
    assert code == 2 and message in err and err.count("\n") == 1


def test_a_table_genome_runs_in_simulate(capsys, tmp_path: Path):
    table = tmp_path / "table.json"
    table.write_text(json.dumps({"schema": 1, "kind": "table", "layout": "binary",
                                 "n_values": 2, "values": [1] * 135}))
    code, out, _ = run(capsys, "simulate", "hexapod", "--brain", "ca", "--params", str(table),
                       "--seconds", "3", "--json")
    assert code == 0 and json.loads(out)["terms"]["dx_m"] > 0.05


def test_learn_with_the_ca_brain_needs_the_hexapod_and_a_table_learner(capsys):
    code, _, err = run(capsys, "learn", "gecko", "--brain", "ca", "--learner", "ga")
    assert code == 2 and "hexapod" in err
    code, _, err = run(capsys, "learn", "hexapod", "--brain", "ca", "--learner", "cmaes")
    assert code == 2 and "ga or coop-q" in err


def test_learn_coop_q_writes_a_gait_recording(capsys, tmp_path: Path):
    rrd = tmp_path / "q.rrd"
    code, out, _ = run(capsys, "learn", "hexapod", "--brain", "ca", "--learner", "coop-q",
                       "--option", "episodes=1", "--option", "episode_steps=3", "--rrd",
                       str(rrd), "--json")
    report = json.loads(out)
    assert code == 0 and len(report["curve"]) == 3 and len(report["best_table"]) == 135
    assert rrd.stat().st_size > 0
    views = view_origins(rrd)
    assert ("TimeSeries", "trial/gait") in views and ("3D", "trial/world") in views


def test_ga_options_out_of_range_exit_2_before_any_trial(capsys):
    code, _, err = run(capsys, "hexapod", "ga", "--population", "4", "--generations", "1",
                       "--workers", "1")
    assert code == 2 and "keep must be in [2, population], got 15" in err
    assert err.count("\n") == 1  # the one line, no progress bar before it


def test_learn_ga_with_options_is_the_study_ga_with_those_settings(capsys):
    ga = ["--workers", "1", "--seed", "3", "--json"]
    code, out, _ = run(capsys, "learn", "hexapod", "--brain", "ca", "--learner", "ga",
                       "--option", "generations=2", "--option", "population=4",
                       "--option", "keep=2", "--option", "mutation_rate=0.2", *ga)
    learned = json.loads(out)
    assert code == 0 and learned["evaluations"] == 4 + 2  # all four, then two children
    from ecosystem.studies.hexapod.experiments import WalkingGaSettings, walking_ga_experiment

    direct = walking_ga_experiment(3, WalkingGaSettings(generations=2, population=4, keep=2,
                                                        mutation_rate=0.2))
    assert {**learned, "wall_s": 0} == {**direct, "wall_s": 0}


def test_learn_ga_refuses_an_option_it_does_not_take(capsys):
    code, _, err = run(capsys, "learn", "hexapod", "--brain", "ca", "--learner", "ga",
                       "--option", "gamma=0.5")
    assert code == 2 and err.count("\n") == 1
    assert "--option gamma: brain 'ca' with ga takes generations, population, keep" in err
