"""``tol learn``: pure JSON on stdout, the same curve with 1 and 2 workers, one-line errors."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest
from rerun.chunk import RrdReader

from ecosystem.cli.main import main
from tests.ecosystem.rrd_reading import view_origins

ROOT = Path(__file__).resolve().parents[3]
CHEAP = ["--evaluations", "3", "--seconds", "1", "--seed", "1"]


def run_tol(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "ecosystem.cli.main", *argv],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=1800,
        check=False,
    )


def test_json_output_is_pure_and_complete() -> None:
    done = run_tol("learn", "gecko", "--brain", "cpg", "--learner", "es", *CHEAP,
                   "--workers", "1", "--json")
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)  # nothing but the JSON object on stdout
    for key in ("body", "brain", "learner", "initial_fitness", "best_fitness", "evaluations",
                "curve", "wall_s", "best_parameters"):
        assert key in report, key
    assert report["evaluations"] == len(report["curve"]) == 3
    assert report["initial_fitness"] == report["curve"][0]
    assert report["best_fitness"] == max(report["curve"])
    assert report["body"] == "gecko" and report["learner"] == "es"


def test_same_seed_same_curve_with_one_and_two_workers(capsys: pytest.CaptureFixture[str]) -> None:
    curves = []
    for workers in ("1", "2"):
        code = main(["learn", "gecko", "--learner", "cmaes", "--evaluations", "5", "--seconds",
                     "1", "--seed", "3", "--workers", workers, "--json"])
        assert code == 0
        curves.append(json.loads(capsys.readouterr().out)["curve"])
    assert curves[0] == curves[1]
    assert len(set(curves[0])) > 1  # different candidates, not one value repeated


def test_rrd_recording_is_written(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "learn.rrd"
    code = main(["learn", "gecko", "--learner", "spsa", "--evaluations", "3", "--seconds", "1",
                 "--workers", "1", "--rrd", str(out)])
    assert code == 0
    assert "best fitness" in capsys.readouterr().out
    rows: Counter[str] = Counter()
    for chunk in RrdReader(out).stream().to_chunks():
        rows[str(chunk.entity_path)] += chunk.num_rows
    # 3 curve points (+ the static series style), and the best episode's body and joints
    assert rows["/learning/fitness"] >= 3 and rows["/learning/best_so_far"] >= 3
    assert rows["/best/world/body/base"] > 1
    assert any(entity.startswith("/best/joints/") for entity in rows)
    origins = view_origins(out)  # it opens on the best episode and the learning curve
    assert {("3D", "best/world"), ("TimeSeries", "learning"),
            ("TextDocument", "learning/summary")} <= origins


def write_json(path: Path, data: object) -> Path:
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["gecko", "--learner", "no-such-learner"], "no-such-learner"),
        (["gecko", "--evaluations", "0"], "--evaluations: must be an integer in [1, 1,000,000]"),
        (["gecko", "--evaluations", "-5"], "--evaluations: must be an integer in [1, 1,000,000]"),
        (["gecko", "--seconds", "0"], "--seconds: must be a finite number > 0"),
        (["no-such-body"], "unknown body 'no-such-body'"),
        (["gecko", "--brain", "no-such-brain"], "no-such-brain"),
        (["gecko", "--option", "novalue"], "expected KEY=VALUE"),
        (["gecko", "--learner", "neat"], "needs a CPPN brain"),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    # cheap defaults first: a later repetition of an option wins
    code = main(["learn", "--evaluations", "1", "--seconds", "1", "--workers", "1", *argv])
    captured = capsys.readouterr()
    assert code == 2
    assert message in captured.err
    assert captured.err.count("\n") == 1
    assert captured.err.startswith("tol learn: error:")


def test_x0_of_the_wrong_length_is_rejected(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    x0 = write_json(tmp_path / "x0.json", [0.1, 0.2, 0.3])
    code = main(["learn", "gecko", "--learner", "es", "--x0", str(x0), "--evaluations", "2",
                 "--seconds", "1", "--workers", "1"])
    err = capsys.readouterr().err
    assert code == 2
    assert re.search(r"have 3 entries but brain 'cpg' has \d+ parameters", err)
    assert err.count("\n") == 1


def test_x0_file_that_is_not_a_list_of_numbers_is_rejected(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    x0 = write_json(tmp_path / "x0.json", {"weights": [1]})
    code = main(["learn", "gecko", "--x0", str(x0), "--evaluations", "2", "--seconds", "1",
                 "--workers", "1"])
    assert code == 2
    assert "'best_parameters' or 'parameters'" in capsys.readouterr().err


def test_best_parameters_of_a_run_restart_a_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["learn", "gecko", "--learner", "es", "--evaluations", "3", "--seconds", "1",
                 "--workers", "1", "--json"]) == 0
    first = json.loads(capsys.readouterr().out)
    previous = write_json(tmp_path / "previous.json", first)
    assert main(["learn", "gecko", "--learner", "es", "--evaluations", "2", "--seconds", "1",
                 "--workers", "1", "--x0", str(previous), "--json"]) == 0
    second = json.loads(capsys.readouterr().out)
    assert second["initial_fitness"] == pytest.approx(first["best_fitness"])


@pytest.mark.slow
@pytest.mark.parametrize("learner", ["spsa", "power", "es", "cmaes"])
def test_learning_beats_the_born_gait_on_gecko(learner: str) -> None:
    """The learning run of docs/infancy.md ("Check"): 100 evaluations of 30 s (about 2-5
    minutes each on 2 cores)."""
    done = run_tol("learn", "gecko", "--brain", "cpg", "--learner", learner, "--evaluations",
                   "100", "--seconds", "30", "--seed", "1", "--json")
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert report["evaluations"] == 100
    assert report["best_fitness"] > report["initial_fitness"]
