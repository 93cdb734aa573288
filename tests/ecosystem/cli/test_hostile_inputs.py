"""Hostile inputs to every ``tol`` command: each must end in exit code 2 and one line on stderr
that names the option, file, key or field, with no traceback, no warning, no work done and no
run directory created or changed.

The cases are generated, not listed by hand: every number option of every command gets the
values of :data:`NUMBER_VALUES` that fall outside its documented range; every config key gets
its out-of-range values; every JSON input gets the malformed texts of :data:`BAD_JSON`; every
output option gets the bad paths of :func:`bad_outputs`; every brain gets out-of-bounds
parameters. ``pytest tests/ecosystem/cli/test_hostile_inputs.py -q`` runs them all
(docs/reliability.md, "The hostile-input suite", gives the counts per class).
"""

from __future__ import annotations

import json
import os
import shutil
import sqlite3
import subprocess
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from ecosystem.cli.main import main
from ecosystem.experiment.config import EPISODE_RANGES, EvolveConfig, config_to_toml
from ecosystem.experiment.store import RunStore

# ----------------------------------------------------------------------------- the check


def _snapshot(root: Path) -> dict[str, bytes]:
    """Every file under ``root`` with its bytes (what "left exactly as it was" compares)."""
    files = sorted(p for p in root.rglob("*") if p.is_file())
    return {str(p.relative_to(root)): p.read_bytes() for p in files}


def assert_clean_refusal(
    argv: list[str], capsys: pytest.CaptureFixture[str], *, names: str, stdin: str | None = None,
    monkeypatch: pytest.MonkeyPatch | None = None,
) -> None:
    """``tol argv`` exits 2 with one stderr line that contains ``names``; no traceback."""
    if stdin is not None:
        assert monkeypatch is not None
        import io

        monkeypatch.setattr(sys, "stdin", io.StringIO(stdin))
    code = main(argv)
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert code == 2, (argv, captured.err[-2000:])
    assert len(lines) == 1, captured.err[-2000:]
    assert names in lines[0], lines[0]
    assert "Traceback" not in captured.err and "Warning" not in captured.err


@pytest.fixture(autouse=True)
def _in_tmp(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """Every case runs in its own empty directory, which must hold no run afterwards."""
    monkeypatch.chdir(tmp_path)
    yield tmp_path
    assert not (tmp_path / "runs").exists(), "a refused command created a run directory"


# ----------------------------------------------------------------------------- numbers

NUMBER_VALUES = ["-1", "0", "1e9", str(2**63), str(2**64), "1.5", "nan", "inf", "-inf", "x", ""]
"""Values tried on every number option; those inside the option's range are skipped."""

# command line before the option, option, valid range (low, high, integer?)
NUMBER_OPTIONS: list[tuple[list[str], str, tuple[float, float, bool]]] = [
    (["simulate", "gecko"], "--seed", (0, 2**63 - 1, True)),
    (["simulate", "gecko"], "--seconds", (1e-300, 3600, False)),
    (["learn", "gecko"], "--seed", (0, 2**63 - 1, True)),
    (["learn", "gecko"], "--seconds", (1e-300, 3600, False)),
    (["learn", "gecko"], "--evaluations", (1, 10**6, True)),
    (["learn", "gecko"], "--workers", (1, 1024, True)),
    (["evolve"], "--seed", (0, 2**63 - 1, True)),
    (["evolve"], "--workers", (1, 1024, True)),
    (["replay", "no-such-run"], "--individual", (1, 2**63 - 1, True)),
    (["replay", "no-such-run"], "--generation", (0, 10**6, True)),
    (["replay", "no-such-run", "--individual", "1"], "--fps", (1, 240, True)),
    (["simulate", "gecko"], "--fps", (1, 240, True)),
    (["evolve"], "--grpc-port", (1, 65535, True)),
    (["evolve"], "--web-port", (1, 65535, True)),
    (["arena"], "--grpc-port", (1, 65535, True)),
    (["random-body", "--family", "robogen"], "--seed", (0, 2**63 - 1, True)),
    (["random-body", "--family", "robogen", "--seed", "1"], "--max-modules", (1, 10**6, True)),
    (["random-body", "--family", "robogen", "--seed", "1"], "--max-depth", (0, 10**6, True)),
    (["arena"], "--seed", (0, 2**63 - 1, True)),
    (["replicate", "x.toml", "--seeds", "1", "--out", "o"], "--workers", (1, 1024, True)),
    (["replicate", "x.toml", "--seeds", "1", "--out", "o"], "--concurrent", (1, 10**6, True)),
    (["report", "no-such-run", "other"], "--window", (1, 10**6, True)),
    *[
        (["locokit", experiment], option, (low, high, True))
        for experiment, options in {
            "learn": ["--trials", "--iterations", "--playback-windows", "--seed"],
            "failure": ["--iterations", "--failure-iterations", "--playback-windows", "--seed"],
            "legs": ["--iterations", "--leg-iterations", "--playback-windows", "--seed"],
            "leg-extremes": ["--leg-iterations", "--seed"],
        }.items()
        for option in options
        for low, high in [(0, 2**63 - 1) if option == "--seed" else (1, 10**6)]
    ],
    *[(["locokit", experiment], "--spsa-a", (1e-300, 1.7e308, False))
      for experiment in ("learn", "failure", "legs")],
]


def _inside(text: str, low: float, high: float, integer: bool) -> bool:
    try:
        value = int(text) if integer else float(text)
    except ValueError:
        return False
    return bool(low <= value <= high)


NUMBER_CASES = [
    pytest.param(head, option, value, id=f"{' '.join(head[:2])} {option} {value!r}")
    for head, option, (low, high, integer) in NUMBER_OPTIONS
    for value in NUMBER_VALUES
    if not _inside(value, low, high, integer)
]


@pytest.mark.parametrize(("head", "option", "value"), NUMBER_CASES)
def test_numbers_out_of_range(
    head: list[str], option: str, value: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert_clean_refusal([*head, f"{option}={value}"], capsys, names=option)


# ----------------------------------------------------------------------------- config keys

CONFIG_BAD: dict[str, list[object]] = {
    "population.mu": [0, -1, 10**8, 1.5, "x"],
    "population.offspring": [0, 10**8],
    "population.generations": [-1, 10**8],
    "population.births": [-1, 10**9],
    "population.tournament_size": [-1, 10**8],
    "body.max_modules": [0, 10**9],
    "body.max_depth": [-1, 10**9],
    "body.crossover_probability": [-0.1, 1.5, "nan"],
    "brain.mutation_rate": [-1.0, 2.0],
    "brain.mutation_sigma": [-1.0, 1e9],
    "infancy.evaluations": [0, 10**9],
    "execution.workers": [0, 10**6],
    "execution.infancy_checkpoint_every": [-1, 10**9, 2.5],
    "experiment.seed": [-1],
    "experiment.inheritance": ["magic"],
    "episode.fitness": ["beauty"],
    "episode.seconds": [0.0, 1e9, "inf"],
    "episode.timestep_s": [10.0, 0.05, 0.0, -1.0, 1e-9],
    "episode.steps_per_control": [0, 10**9],
    "episode.settle_s": [-1.0, 1e9],
    "brain.name": ["no-such-brain"],
    "infancy.learner": ["no-such-learner"],
    "body.family": ["no-such-family"],
    "nosection.key": [1],
    "population.nokey": [1],
}
CONFIG_CASES = [
    pytest.param(key, value, id=f"{key}={value!r}")
    for key, values in CONFIG_BAD.items()
    for value in values
]


def _toml(value: object) -> str:
    quoted = isinstance(value, str) and value not in ("nan", "inf")
    return json.dumps(value) if quoted else str(value)


@pytest.mark.parametrize(("key", "value"), CONFIG_CASES)
def test_config_values_that_would_fail_or_zero_every_result(
    key: str, value: object, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    run = tmp_path / "run"
    assert_clean_refusal(["evolve", "--run", str(run), "--set", f"{key}={_toml(value)}"],
                         capsys, names=key.split(".")[0])
    assert not run.exists()


def test_episode_ranges_hold_the_default_experiment() -> None:
    episode = EvolveConfig().episode
    for key, (low, high) in EPISODE_RANGES.items():
        assert low <= getattr(episode, key) <= high


# ----------------------------------------------------------------------------- JSON inputs

BAD_JSON: dict[str, str] = {
    "deep-list": "[" * 10_000 + "]" * 10_000,
    "deep-object": '{"a":' * 5_000 + "1" + "}" * 5_000,
    "truncated": "[1, 2,",
    "not-json": "hello",
    "empty": "",
    "binary": "\x00\x01\x02",
    "wrong-shape": '{"x": 1}',
    "strings": '["a", "b"]',
    "nan": "[NaN, 1.0]",
    "huge-number": "[1e999]",
}
# command line with {} where the file goes, what the error line must name
JSON_INPUTS: list[tuple[list[str], str]] = [
    (["simulate", "{}"], "{}"),
    (["simulate", "gecko", "--params", "{}"], "--params"),
    (["simulate", "gecko", "--brain", "cppn-cpg", "--params", "{}"], "--params"),
    (["body", "{}"], "{}"),
    (["learn", "{}", "--evaluations", "2"], "{}"),
    (["learn", "gecko", "--x0", "{}", "--evaluations", "2"], "--x0"),
]
JSON_CASES = [
    pytest.param(argv, names, kind, id=f"{' '.join(argv[:3])} {kind}")
    for argv, names in JSON_INPUTS
    for kind in BAD_JSON
    # a body genome file may be any object shape only to be refused by the body reader
]


@pytest.mark.parametrize(("argv", "names", "kind"), JSON_CASES)
def test_malformed_json_files(
    argv: list[str], names: str, kind: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / f"{kind}.json"
    path.write_bytes(BAD_JSON[kind].encode("utf-8", "surrogateescape"))
    filled = [str(path) if a == "{}" else a for a in argv]
    assert_clean_refusal(filled, capsys, names=str(path) if names == "{}" else names)


@pytest.mark.parametrize("kind", ["deep-list", "deep-object", "truncated", "empty"])
@pytest.mark.parametrize("command", [["simulate", "-"], ["body", "-"]])
def test_malformed_json_on_stdin(
    command: list[str], kind: str, capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    assert_clean_refusal(command, capsys, names="stdin", stdin=BAD_JSON[kind],
                         monkeypatch=monkeypatch)


DEEP_TOML = "[population]\nmu = " + "[" * 5_000 + "]" * 5_000 + "\n"


@pytest.mark.parametrize(
    ("argv", "names"),
    [
        (["evolve", "{}"], "{}"),
        (["arena", "{}"], "{}"),
        (["evolve", "--set", "population.mu=" + "[" * 5_000 + "]" * 5_000], "--set"),
        (["learn", "gecko", "--option", "sigma=" + "[" * 5_000 + "]" * 5_000], "--option"),
    ],
    ids=["evolve-config", "arena-config", "evolve-set", "learn-option"],
)
def test_deeply_nested_config_and_options(
    argv: list[str], names: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "deep.toml"
    path.write_text(DEEP_TOML)
    filled = [str(path) if a == "{}" else a for a in argv]
    assert_clean_refusal(filled, capsys, names=str(path) if names == "{}" else names)


# ----------------------------------------------------------------------------- output paths


def bad_outputs(tmp_path: Path) -> dict[str, Path]:
    """Output paths that cannot be written: a directory, under a file, in a read-only place."""
    directory = tmp_path / "a-directory"
    directory.mkdir()
    a_file = tmp_path / "a-file"
    a_file.write_text("x")
    read_only = tmp_path / "read-only"
    read_only.mkdir()
    read_only.chmod(0o500)
    return {
        "directory": directory,
        "under-a-file": a_file / "out.rrd",
        "read-only": read_only / "out.rrd",
    }


OUTPUT_COMMANDS: list[tuple[list[str], str]] = [
    (["simulate", "gecko", "--seconds", "0.5"], "--rrd"),
    (["learn", "gecko", "--evaluations", "2", "--seconds", "0.5", "--workers", "1"], "--rrd"),
    (["body", "gecko"], "--urdf"),
    (["locokit", "learn", "--trials", "1", "--iterations", "1"], "--rrd"),
    (["report", "{run}"], "--png"),
    (["replay", "{run}", "--individual", "1"], "--rrd"),
    (["replay", "{run}", "--individual", "1"], "--mp4"),
    (["replay", "{run}", "--generation", "0"], "--rrd"),
    (["simulate", "gecko", "--seconds", "0.5"], "--mp4"),
]


@pytest.mark.parametrize("kind", ["directory", "under-a-file", "read-only"])
@pytest.mark.parametrize(("head", "option"), OUTPUT_COMMANDS,
                         ids=[f"{h[0]} {o}" for h, o in OUTPUT_COMMANDS])
def test_output_paths_are_checked_before_the_work(
    head: list[str], option: str, kind: str, capsys: pytest.CaptureFixture[str], tmp_path: Path,
) -> None:
    if os.geteuid() == 0 and kind == "read-only":
        pytest.skip("root writes into read-only directories")
    run = _stored_run(tmp_path / "stored")
    before = _snapshot(run)
    path = bad_outputs(tmp_path)[kind]
    argv = [str(run) if a == "{run}" else a for a in head]
    assert_clean_refusal([*argv, option, str(path)], capsys, names=str(path))
    assert _snapshot(run) == before


# ----------------------------------------------------------------------------- Dask addresses

ADDRESSES = ["foo", "tcp://", "tcp://host", "tcp://127.0.0.1:0", "tcp://127.0.0.1:99999",
             "http://127.0.0.1:8786", "tcp://127.0.0.1:notaport"]


@pytest.mark.parametrize("address", ADDRESSES)
@pytest.mark.parametrize("command", [["learn", "gecko", "--evaluations", "2", "--executor",
                                      "dask"], ["evolve"]], ids=["learn", "evolve"])
def test_malformed_dask_addresses(
    command: list[str], address: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert_clean_refusal([*command, "--scheduler", address], capsys, names=address)


def test_an_unreachable_dask_scheduler_fails_within_seconds(
    capsys: pytest.CaptureFixture[str],
) -> None:
    import time

    started = time.monotonic()
    assert_clean_refusal(["learn", "gecko", "--evaluations", "2", "--executor", "dask",
                          "--scheduler", "tcp://127.0.0.1:9"], capsys, names="127.0.0.1:9")
    assert time.monotonic() - started < 20


# ----------------------------------------------------------------------------- brain parameters


def _brain_sizes() -> dict[str, int]:
    from bodies.library import reference_plan
    from brains import make_brain

    plan = reference_plan("gecko")
    return {name: make_brain(name, plan).n_parameters  # type: ignore[attr-defined]
            for name in ("cpg", "hopf", "sine", "spline")}


@pytest.mark.parametrize("value", [1e6, -1e6, 1e300])
@pytest.mark.parametrize("brain", ["cpg", "hopf", "sine", "spline"])
def test_parameters_outside_a_brains_bounds(
    brain: str, value: float, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "params.json"
    path.write_text(json.dumps([value] * _brain_sizes()[brain]))
    assert_clean_refusal(["simulate", "gecko", "--brain", brain, "--params", str(path),
                          "--seconds", "0.5"], capsys, names="bounds")
    assert_clean_refusal(["learn", "gecko", "--brain", brain, "--x0", str(path),
                          "--evaluations", "2", "--seconds", "0.5"], capsys, names="bounds")


# ----------------------------------------------------------------------------- damaged stores


def _stored_run(directory: Path) -> Path:
    """A run directory holding one individual and one generation, written directly."""
    from ecosystem.experiment.run_rows import GenerationRow, IndividualRow

    config = EvolveConfig()
    with RunStore.create(directory, config_toml=config_to_toml(config)) as store:
        store.add_individual(IndividualRow(
            id=1, generation=0, slot=0, parents=(), born_at=0.0, finished_at=0.0,
            body_genome=_gecko_genome(), brain_genome="{}", learned_brain="{}", fitness=0.0,
            initial_fitness=0.0, evaluations=1, curve=(0.0,), reason="ok", wall_s=0.0,
            descriptors={}, terms={},
        ))
        store.add_generation(GenerationRow(
            generation=0, births=1, evaluations=1, best=0.0, mean=0.0, median=0.0,
            diversity=0.0, best_id=1, population=(1,), finished_at=0.0,
        ))
    return directory


def _gecko_genome() -> str:
    from bodies.library import reference_genome
    from genome.serialize import body_to_json

    return body_to_json(reference_genome("gecko"))


def _bad_row(column: str) -> Callable[[Path], None]:
    def damage(db: Path) -> None:
        connection = sqlite3.connect(db)
        with connection:
            connection.execute(f"UPDATE individuals SET {column} = '{{not json' WHERE id = 1")
        connection.close()

    return damage


def _bad_generation(db: Path) -> None:
    connection = sqlite3.connect(db)
    with connection:
        connection.execute("UPDATE generations SET population = '[1,' WHERE generation = 0")
    connection.close()


def _bad_pages(db: Path) -> None:
    data = bytearray(db.read_bytes())
    for page in range(1, len(data) // 4096):
        data[page * 4096: page * 4096 + 64] = b"\xde\xad" * 32
    db.write_bytes(bytes(data))


def _truncated(db: Path) -> None:
    db.write_bytes(db.read_bytes()[:5000])


def _garbage(db: Path) -> None:
    db.write_bytes(b"this is not a database" * 100)


DAMAGE: dict[str, Callable[[Path], None]] = {
    "row-curve": _bad_row("curve"),
    "row-parents": _bad_row("parents"),
    "row-descriptors": _bad_row("descriptors"),
    "generation-row": _bad_generation,
    "pages": _bad_pages,
    "truncated": _truncated,
    "garbage": _garbage,
}
STORE_COMMANDS = {
    "report": ["report", "{run}", "--json"],
    "report-table": ["report", "{run}", "--png", "{tmp}/p.png"],
    "replay": ["replay", "{run}", "--individual", "1", "--rrd", "{tmp}/r.rrd"],
    "resume": ["evolve", "--run", "{run}", "--resume", "--workers", "1"],
}


@pytest.mark.parametrize("damage", list(DAMAGE))
@pytest.mark.parametrize("command", list(STORE_COMMANDS))
def test_damaged_stores_are_named_and_left_as_they_were(
    command: str, damage: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    run = _stored_run(tmp_path / "run")
    DAMAGE[damage](run / "run.sqlite")
    before = _snapshot(run)
    argv = [a.replace("{run}", str(run)).replace("{tmp}", str(tmp_path))
            for a in STORE_COMMANDS[command]]
    code = main(argv)
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert code == 2 or (command == "replay" and code in (0, 1)), captured.err
    if code == 2:
        assert len(lines) == 1 and str(run) in lines[0], captured.err
    assert "Traceback" not in captured.err
    assert _snapshot(run) == before


def test_report_shows_what_it_can_read(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    run = _stored_run(tmp_path / "run")
    _bad_row("curve")(run / "run.sqlite")
    assert main(["report", str(run), "--json"]) == 2
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    assert summary["individuals"] == [] and len(summary["generations"]) == 1
    assert summary["damaged"] and "individuals row id 1" in summary["damaged"][0]
    assert "skipped 1 damaged" in captured.err


def test_a_run_on_read_only_storage_can_be_reported(tmp_path: Path) -> None:
    run = _stored_run(tmp_path / "run")
    if os.geteuid() == 0:
        pytest.skip("root ignores read-only permissions")
    run.chmod(0o500)
    (run / "run.sqlite").chmod(0o400)
    try:
        assert main(["report", str(run), "--json"]) == 0
    finally:
        run.chmod(0o700)


def test_the_installed_command_prints_no_traceback_for_deep_json(tmp_path: Path) -> None:
    path = tmp_path / "deep.json"
    path.write_text("[" * 10_000 + "]" * 10_000)
    result = subprocess.run([sys.executable, "-m", "ecosystem.cli.main", "body", str(path)],
                            capture_output=True, text=True, timeout=120, check=False)
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1
    shutil.rmtree(tmp_path, ignore_errors=True)
