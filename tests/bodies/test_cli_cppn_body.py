"""``tol random-body --encoding cppn`` and ``tol body FILE`` with CPPN body genomes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ecosystem.cli.main import main


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_random_cppn_body_is_reproducible_mobile_and_described(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    code, text, _ = _run(capsys, "random-body", "--family", "robogen", "--encoding", "cppn",
                         "--seed", "3", "--max-modules", "12")
    assert code == 0 and json.loads(text)["kind"] == "cppn-body"
    assert _run(capsys, "random-body", "--family", "robogen", "--encoding", "cppn",
                "--seed", "3", "--max-modules", "12")[1] == text
    path = tmp_path / "body.json"
    path.write_text(text, encoding="utf-8")
    code, out, _ = _run(capsys, "body", str(path), "--json")
    summary = json.loads(out)
    assert code == 0 and summary["active_joints"] >= 1 and summary["modules"] <= 12
    assert summary["pruned_genes"] == 0


def test_a_cppn_genome_missing_an_output_node_is_exit_2_one_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    _, text, _ = _run(capsys, "random-body", "--family", "yamor", "--encoding", "cppn",
                      "--seed", "1")
    data = json.loads(text)
    data["cppn"]["nodes"] = [n for n in data["cppn"]["nodes"] if n["key"] != 1]
    data["cppn"]["connections"] = [c for c in data["cppn"]["connections"] if c["out"] != 1]
    path = tmp_path / "broken.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    code, out, err = _run(capsys, "body", str(path))
    assert code == 2 and out == "" and err.count("\n") == 1
    assert f"{path}: CPPN genome 0 lacks output nodes [1]" in err


def test_an_unknown_encoding_is_exit_2_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = _run(capsys, "random-body", "--family", "robogen", "--encoding", "grammar",
                          "--seed", "1")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "argument --encoding: invalid choice: 'grammar'" in err
