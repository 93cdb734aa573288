"""`tol simulate`: JSON output, repeatability, parameter files, recordings and bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bodies.library import reference_plan
from brains import CppnBrain, make_brain
from ecosystem.cli.main import main
from genome.cppn import CppnGenome

REQUIRED = {"body", "brain", "seconds", "displacement_m", "speed_cm_s", "fitness", "wall_s",
            "reason", "terms"}


def simulate(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["simulate", *args])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_json_is_pure_and_repeatable_across_processes() -> None:
    command = [sys.executable, "-m", "ecosystem.cli.main", "simulate", "gecko", "--brain", "cpg",
               "--seconds", "2", "--seed", "1", "--json"]
    runs = [subprocess.run(command, capture_output=True, text=True, check=True, timeout=120)
            for _ in range(2)]
    reports = [json.loads(run.stdout) for run in runs]
    assert set(reports[0]) >= REQUIRED
    for report in reports:
        report.pop("wall_s")
    assert reports[0] == reports[1]
    assert reports[0]["body"] == "gecko" and reports[0]["brain"] == "cpg"
    assert reports[0]["fitness"] == reports[0]["speed_cm_s"]
    assert reports[0]["fitness"] > 0.0
    lengths = [v for k, v in reports[0]["terms"].items() if k.endswith("_m")]
    assert len(lengths) == 3 and all(v == round(v, 9) for v in lengths)  # 1e-9 m, no dust
    assert reports[0]["displacement_m"] == reports[0]["terms"]["displacement_m"]


def test_params_file_reproduces_the_seeded_start(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    brain = make_brain("sine", reference_plan("gecko"))
    params = tmp_path / "params.json"
    params.write_text(json.dumps(brain.initial_parameters(np.random.default_rng(4)).tolist()))
    args = ("gecko", "--brain", "sine", "--seconds", "1", "--json")
    seeded = json.loads(simulate(capsys, *args, "--seed", "4")[1])
    from_file = json.loads(simulate(capsys, *args, "--params", str(params))[1])
    assert seeded["fitness"] == from_file["fitness"]
    assert seeded["terms"] == from_file["terms"]


def test_cppn_brain_from_seed_and_from_genome_file(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    brain = make_brain("cppn-cpg", reference_plan("spider"))
    assert isinstance(brain, CppnBrain)
    cppn = brain.random_genome(np.random.default_rng(2))
    assert isinstance(cppn, CppnGenome)
    genome = tmp_path / "cppn.json"
    genome.write_text(cppn.to_json())
    args = ("spider", "--brain", "cppn-cpg", "--seconds", "1", "--json")
    seeded = json.loads(simulate(capsys, *args, "--seed", "2")[1])
    from_file = json.loads(simulate(capsys, *args, "--params", str(genome))[1])
    assert seeded["terms"] == from_file["terms"]
    assert seeded["reason"] == "ok"


def test_rrd_output_and_plain_text(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "gecko.rrd"
    code, stdout, _ = simulate(capsys, "gecko", "--brain", "hopf", "--seconds", "1", "--rrd",
                               str(out))
    assert code == 0 and out.stat().st_size > 0
    assert "speed" in stdout and "recording" in stdout


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("gecko", "--brain", "nope"), "unknown brain 'nope'"),
        (("nobody", "--brain", "cpg"), "unknown body 'nobody'"),
        (("gecko", "--seconds", "0"), "--seconds: must be a finite number > 0, got 0"),
        (("gecko", "--seconds", "-1"), "--seconds: must be a finite number > 0, got -1"),
        (("gecko", "--seconds", "inf"), "--seconds: must be a finite number > 0, got inf"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], args: tuple[str, ...], message: str
) -> None:
    code, stdout, stderr = simulate(capsys, *args)
    assert code == 2 and stdout == ""
    assert stderr.count("\n") == 1 and message in stderr


def test_wrong_parameter_count_is_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    params = tmp_path / "short.json"
    params.write_text("[0.1, 0.2]")
    code, stdout, stderr = simulate(capsys, "gecko", "--brain", "cpg", "--params", str(params))
    assert code == 2 and stdout == ""
    assert stderr.count("\n") == 1
    assert "short.json" in stderr and "expects 49 parameters, got 2" in stderr
    params.write_text("[0.1, 0.2")
    code, stdout, stderr = simulate(capsys, "gecko", "--brain", "cpg", "--params", str(params))
    assert code == 2 and stdout == "" and stderr.count("\n") == 1
    assert "short.json: not valid JSON" in stderr


def test_unwritable_recording_is_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    for target in (blocker / "x.rrd", tmp_path):  # under a file; a directory
        code, stdout, stderr = simulate(capsys, "gecko", "--seconds", "0.1", "--rrd", str(target))
        assert code == 2 and stdout == "" and stderr.count("\n") == 1
        assert f"--rrd {target}: cannot write" in stderr
