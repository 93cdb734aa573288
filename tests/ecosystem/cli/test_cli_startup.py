"""``tol`` imports only the chosen command's module: ``--version`` and ``--help`` are instant, and
a command does not load the libraries of the others."""

from __future__ import annotations

import subprocess
import sys

import pytest

from ecosystem.cli.main import build_parser, chosen_command, likely_pool

HEAVY = ("rerun", "pybullet", "scipy", "numpy", "dask")


def imported_after(argv: list[str], names: tuple[str, ...]) -> list[str]:
    """Which of ``names`` a fresh interpreter has imported after ``tol argv`` (exit code 0)."""
    script = (
        "import sys\n"
        "from ecosystem.cli.main import main\n"
        f"code = main({argv!r})\n"
        f"print(code, *[n for n in {names!r} if n in sys.modules])\n"
    )
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            check=True)
    code, *loaded = result.stdout.split("\n")[-2].split()
    assert code == "0"
    return loaded


def test_version_and_help_import_no_library() -> None:
    assert imported_after(["--version"], HEAVY) == []
    assert imported_after(["--help"], HEAVY) == []


def test_a_command_imports_its_own_module_only() -> None:
    loaded = imported_after(["learn", "--help"], ("ecosystem.cli.learn", "ecosystem.cli.evolve",
                                                  "ecosystem.cli.arena", "rerun", "dask"))
    assert loaded == ["ecosystem.cli.learn"]


def test_a_cpg_learning_with_cmaes_loads_no_module_it_does_not_use() -> None:
    unused = ("matplotlib", "scipy.stats", "scipy.interpolate", "scipy.optimize")
    argv = ["learn", "gecko", "--brain", "cpg", "--learner", "cmaes", "--evaluations", "2",
            "--seconds", "0.05", "--workers", "1", "--json"]
    assert imported_after(argv, (*unused, "cma")) == ["cma"]


@pytest.mark.parametrize(("argv", "command"), [
    (["evolve", "--run", "R"], "evolve"),
    (["--version"], None),
    (["nosuch", "x"], None),
    ([], None),
    (["-h", "learn"], "learn"),
])
def test_the_chosen_command_is_the_first_word_that_is_no_option(
    argv: list[str], command: str | None
) -> None:
    assert chosen_command(argv) == command


@pytest.mark.parametrize(("argv", "expected"), [
    (["evolve", "--run", "R"], True),
    (["learn", "gecko", "--workers", "2"], True),
    (["learn", "gecko"], True),
    (["evolve", "--workers", "1"], False),
    (["learn", "gecko", "--workers=1"], False),
    (["evolve", "--workers", "2", "--workers", "1"], False),  # argparse keeps the last
    (["evolve", "--executor", "dask", "--workers", "4"], False),
    (["evolve", "--scheduler", "tcp://10.0.0.5:8786"], False),
    (["simulate", "gecko"], False),
])
def test_the_fork_server_starts_early_for_commands_that_will_make_a_pool(
    argv: list[str], expected: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    import ecosystem.runs.executors as executors

    monkeypatch.setattr(executors, "default_workers", lambda: 2)
    args = build_parser(only=chosen_command(argv)).parse_args(argv)
    assert likely_pool(args) is expected


def test_no_early_fork_server_on_one_core(monkeypatch: pytest.MonkeyPatch) -> None:
    import ecosystem.runs.executors as executors

    monkeypatch.setattr(executors, "default_workers", lambda: 1)
    assert likely_pool(build_parser(only="evolve").parse_args(["evolve"])) is False


def exit_state(argv: list[str]) -> tuple[int, str]:
    """(exit code, what an ``atexit`` handler saw) of ``tol argv`` run through :func:`entry`:
    whether the collector's objects were frozen before the interpreter's shutdown."""
    script = (
        "import atexit, gc, sys\n"
        "atexit.register(lambda: print('frozen' if gc.get_freeze_count() else 'not frozen'))\n"
        f"sys.argv = ['tol', *{argv!r}]\n"
        "from ecosystem.cli.main import entry\n"
        "entry()\n"
    )
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    return result.returncode, result.stdout.split("\n")[-2]


def test_tol_exits_with_the_commands_code_its_objects_frozen_out_of_the_collector() -> None:
    assert exit_state(["bodies"]) == (0, "frozen")
    assert exit_state(["learn", "gecko", "--workers", "0"]) == (2, "frozen")


def test_main_leaves_its_callers_collector_as_it_is() -> None:
    import gc

    from ecosystem.cli.main import main

    before = gc.get_freeze_count()
    assert main(["bodies"]) == 0
    assert gc.get_freeze_count() == before


def test_the_tol_script_runs_the_entry_point() -> None:
    import tomllib
    from pathlib import Path

    project = tomllib.loads((Path(__file__).parents[3] / "pyproject.toml").read_text())
    assert project["project"]["scripts"]["tol"] == "ecosystem.cli.main:entry"
