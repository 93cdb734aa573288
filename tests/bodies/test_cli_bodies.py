"""``tol bodies``, ``tol body`` and ``tol random-body``: JSON output, and bad input as one line on
stderr with exit code 2."""

from __future__ import annotations

import io
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from ecosystem.cli.main import main

ROOT = Path(__file__).resolve().parents[2]


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_bodies_json_lists_the_reference_bodies(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(capsys, "bodies", "--json")
    assert code == 0
    rows = {row["name"]: row for row in json.loads(out)}
    assert {"gecko", "spider", "snake", "yamor-i", "yamor-t", "yamor-h"} <= set(rows)
    assert rows["gecko"]["active_joints"] == 6 and rows["spider"]["active_joints"] == 8
    assert rows["gecko"]["family"] == "robogen" and rows["yamor-t"]["family"] == "yamor"
    assert all({"name", "family", "modules", "active_joints"} <= set(r) for r in rows.values())


def test_bodies_table(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(capsys, "bodies")
    assert code == 0 and "gecko" in out and "yamor-h" in out


def test_body_json_and_urdf(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    urdf = tmp_path / "gecko.urdf"
    code, out, _ = _run(capsys, "body", "gecko", "--json", "--urdf", str(urdf))
    assert code == 0
    summary = json.loads(out)
    assert summary["modules"] == 13 and summary["active_joints"] == 6
    assert summary["mass_kg"] == pytest.approx(0.2137)
    assert len(summary["bbox_m"]["size"]) == 3 and min(summary["bbox_m"]["size"]) > 0.03
    # geometry is rounded to 1e-9 m: no float dust such as -0.17950000000005248
    numbers = [summary["mass_kg"], *(v for key in ("min", "max", "size")
                                     for v in summary["bbox_m"][key])]
    assert all(v == round(v, 9) for v in numbers)
    assert summary["bbox_m"]["min"][0] == pytest.approx(-0.1795, abs=1e-9)
    assert urdf.read_text().startswith('<?xml version="1.0"?>')


def test_random_body_round_trips_through_body(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    code, out, _ = _run(capsys, "random-body", "--family", "yamor", "--seed", "5",
                        "--max-modules", "6")
    assert code == 0
    genome = json.loads(out)
    assert genome["schema"] == 1 and genome["family"] == "yamor" and len(genome["modules"]) <= 6
    again = _run(capsys, "random-body", "--family", "yamor", "--seed", "5", "--max-modules", "6")
    assert again[1] == out
    path = tmp_path / "g.json"
    path.write_text(out)
    code, described, _ = _run(capsys, "body", str(path), "--json")
    assert code == 0
    assert json.loads(described)["modules"] + json.loads(described)["pruned_genes"] == len(
        genome["modules"]
    )


def _genome(edit: str) -> dict[str, Any]:
    modules: list[dict[str, Any]] = [
        {"id": 0, "parent": None, "slot": 0, "type": "core", "rotation": 0},
        {"id": 1, "parent": 0, "slot": 1, "type": "active_hinge", "rotation": 0},
        {"id": 2, "parent": 1, "slot": 0, "type": "brick", "rotation": 0},
    ]
    if edit == "unknown module type":
        modules[2]["type"] = "propeller"
    elif edit == "missing field":
        del modules[2]["rotation"]
    elif edit == "cycle":
        modules[1]["parent"] = 2
    elif edit == "slot":
        modules[2]["slot"] = 3
    return {"schema": 1, "family": "robogen", "modules": modules}


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        ("unknown module type", "unknown module type 'propeller'"),
        ("missing field", "module 2: missing field 'rotation'"),
        ("cycle", "cycle in parent links"),
        ("slot", "slot 3 does not exist on 'active_hinge'"),
    ],
)
def test_bad_genomes_exit_2_with_one_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, edit: str, needle: str
) -> None:
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(_genome(edit)))
    code, out, err = _run(capsys, "body", str(path), "--json")
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and needle in err and str(path) in err


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (("body", "dragon"), "unknown body 'dragon'"),
        (("body", "missing.json"), "does not exist"),
        (("random-body", "--family", "lego", "--seed", "1"), "unknown body family 'lego'"),
        (("random-body", "--family", "robogen", "--seed", "1", "--max-modules", "0"),
         "--max-modules: must be an integer in [1, 1,000,000]"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(
    capsys: pytest.CaptureFixture[str], argv: tuple[str, ...], needle: str
) -> None:
    code, _, err = _run(capsys, *argv)
    assert code == 2 and err.count("\n") == 1 and needle in err


def test_the_real_command_prints_one_line_and_no_traceback(tmp_path: Path) -> None:
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(_genome("cycle")))
    bad = subprocess.run([sys.executable, "-m", "ecosystem.cli.main", "body", str(path)],
                         capture_output=True, text=True, cwd=ROOT, check=False)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
    assert bad.stderr.count("\n") == 1 and "cycle in parent links" in bad.stderr


def test_body_reads_a_genome_from_stdin(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(sys, "stdin", io.StringIO(json.dumps(_genome("none"))))
    code, out, _ = _run(capsys, "body", "-", "--json")
    assert code == 0 and json.loads(out)["active_joints"] == 1
