"""Every number argument of every ``tol`` command is checked before work starts: exit code 2 and
one line on stderr that names the option, never a traceback."""

from __future__ import annotations

import argparse
import subprocess
import sys
from collections.abc import Callable

import pytest

from ecosystem.cli.arguments import SEED_LIMIT, non_negative_int, positive_float, positive_int, seed
from ecosystem.cli.main import main

# (command line before the option, option, bad values)
CASES: list[tuple[list[str], str, list[str]]] = [
    (["simulate", "gecko"], "--seed", ["-1", str(2**63), "1.5", "x"]),
    (["simulate", "gecko"], "--seconds", ["0", "-2", "nan", "inf", "x"]),
    (["learn", "gecko"], "--seed", ["-1", str(2**63), "x"]),
    (["learn", "gecko"], "--seconds", ["0", "nan"]),
    (["learn", "gecko"], "--evaluations", ["0", "-3", "2.5"]),
    (["learn", "gecko"], "--workers", ["0", "-1"]),
    (["evolve"], "--seed", ["-1", str(2**64)]),
    (["evolve"], "--workers", ["0", "x"]),
    (["replay", "no-such-run"], "--individual", ["0", "-1", "x"]),
    (["random-body", "--family", "robogen"], "--seed", ["-1", "x"]),
    (["random-body", "--family", "robogen", "--seed", "1"], "--max-modules", ["0", "-1"]),
    (["random-body", "--family", "robogen", "--seed", "1"], "--max-depth", ["-1", "x"]),
]
BAD = [
    pytest.param(head, option, value, id=f"{head[0]} {option} {value}")
    for head, option, values in CASES
    for value in values
]


@pytest.mark.parametrize(("head", "option", "value"), BAD)
def test_a_bad_number_exits_2_with_one_line_naming_the_option(
    head: list[str], option: str, value: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main([*head, option, value]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert f"argument {option}:" in lines[0] and lines[0].startswith(f"tol {head[0]}: error:")
    assert "Traceback" not in captured.err and captured.out == ""


def test_the_installed_command_fails_the_same_way() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "ecosystem.cli.main", "simulate", "gecko", "--seed", "-1"],
        capture_output=True, text=True, timeout=120, check=False,
    )
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        "tol simulate: error: argument --seed: must be an integer in [0, 2**63), got -1 "
        "(see tol simulate --help)"
    ]


def test_help_still_exits_0(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", "--help"]) == 0
    assert "--seed" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("parse", "text", "value"),
    [
        (seed, "0", 0),
        (seed, str(SEED_LIMIT - 1), SEED_LIMIT - 1),
        (positive_int, "1", 1),
        (non_negative_int, "0", 0),
        (positive_float, "0.25", 0.25),
        (positive_float, "30", 30.0),
    ],
)
def test_good_values_pass_through(parse: Callable[[str], object], text: str, value: object) -> None:
    assert parse(text) == value


@pytest.mark.parametrize(
    ("parse", "text"),
    [(seed, str(SEED_LIMIT)), (seed, "-1"), (positive_int, "0"), (non_negative_int, "-1"),
     (positive_float, "0"), (positive_float, "-inf")],
)
def test_the_edges_are_refused(parse: Callable[[str], object], text: str) -> None:
    with pytest.raises(argparse.ArgumentTypeError):
        parse(text)
