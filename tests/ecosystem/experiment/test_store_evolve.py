"""Run storage: WAL SQLite, one commit per individual, no duplicates, clear errors."""

from __future__ import annotations

import dataclasses
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ecosystem.experiment.run_rows import GenerationRow, IndividualRow
from ecosystem.experiment.store import RunStore
from ecosystem.experiment.store_error import StoreError


def row(individual_id: int, generation: int = 0, slot: int | None = None) -> IndividualRow:
    return IndividualRow(
        id=individual_id, generation=generation,
        slot=individual_id if slot is None else slot, parents=(1, 2), born_at=1.5,
        finished_at=2.5, body_genome='{"b": 1}', brain_genome='{"r": 1}', learned_brain='{"l": 1}',
        fitness=0.1 + individual_id, initial_fitness=0.05, evaluations=3,
        curve=(0.05, 0.1, 0.1 + individual_id), reason="ok", wall_s=1.25,
        descriptors={"modules": 3.0}, terms={"speed_cm_s": 1.0},
    )


def test_round_trip_and_wal(tmp_path: Path) -> None:
    with RunStore.create(tmp_path / "run", config_toml="[experiment]\n") as store:
        store.add_individual(row(1))
        store.add_individual(row(2))
        store.add_generation(GenerationRow(
            generation=0, births=2, evaluations=6, best=2.1, mean=1.6, median=1.6,
            diversity=0.5, best_id=2, population=(1, 2), finished_at=3.0))
    with RunStore.open(tmp_path / "run") as store:
        assert store.individuals() == [row(1), row(2)]
        assert store.individual(2) == row(2)
        assert store.generations()[0].population == (1, 2)
        assert store.config_toml == "[experiment]\n"
    assert (tmp_path / "run" / "config.toml").read_text() == "[experiment]\n"
    mode = sqlite3.connect(tmp_path / "run" / "run.sqlite").execute("PRAGMA journal_mode")
    assert mode.fetchone()[0] == "wal"


def test_tables_have_one_column_per_row_field_in_order(tmp_path: Path) -> None:
    generation = GenerationRow(generation=3, births=4, evaluations=9, best=2.5, mean=1.0,
                               median=0.5, diversity=0.25, best_id=7, population=(7, 2),
                               finished_at=4.0)
    with RunStore.create(tmp_path / "run", config_toml="") as store:
        store.add_generation(generation)
        assert store.generations() == [generation]
    connection = sqlite3.connect(tmp_path / "run" / "run.sqlite")
    for table, row_type in (("individuals", IndividualRow), ("generations", GenerationRow)):
        columns = [c[1] for c in connection.execute(f"PRAGMA table_info({table})")]
        assert columns == [f.name for f in dataclasses.fields(row_type)]
    types = dict(c[1:3] for c in connection.execute("PRAGMA table_info(individuals)"))
    assert (types["id"], types["fitness"], types["reason"], types["curve"]) == (
        "INTEGER", "REAL", "TEXT", "TEXT")
    connection.close()


def test_a_committed_row_is_visible_to_another_connection_at_once(tmp_path: Path) -> None:
    with RunStore.create(tmp_path / "run", config_toml="") as store:
        store.add_individual(row(1))
        other = sqlite3.connect(tmp_path / "run" / "run.sqlite")
        assert other.execute("SELECT id, fitness FROM individuals").fetchall() == [(1, 1.1)]
        other.close()


def test_duplicates_are_refused(tmp_path: Path) -> None:
    with RunStore.create(tmp_path / "run", config_toml="") as store:
        store.add_individual(row(1))
        with pytest.raises(StoreError, match=r"individual 1 .* already stored"):
            store.add_individual(row(1))
        with pytest.raises(StoreError, match="already stored"):
            store.add_individual(row(5, slot=1))  # same (generation, slot) as id 1
        assert len(store.individuals()) == 1


def test_not_a_run_directory(tmp_path: Path) -> None:
    with pytest.raises(StoreError, match="no such run directory"):
        RunStore.open(tmp_path / "absent")
    (tmp_path / "plain").mkdir()
    with pytest.raises(StoreError, match="not a run directory"):
        RunStore.open(tmp_path / "plain")
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "run.sqlite").write_text("this is not a database")
    with pytest.raises(StoreError, match="not a run database"):
        RunStore.open(tmp_path / "junk")
    assert (tmp_path / "junk" / "run.sqlite").read_text() == "this is not a database"


def test_another_sqlite_database_is_refused_unchanged(tmp_path: Path) -> None:
    (tmp_path / "foreign").mkdir()
    path = tmp_path / "foreign" / "run.sqlite"
    connection = sqlite3.connect(path)
    connection.execute("CREATE TABLE notes (text TEXT)")
    connection.commit()
    connection.close()
    before = path.read_bytes()
    with pytest.raises(StoreError, match="not a run database"):
        RunStore.open(tmp_path / "foreign")
    assert path.read_bytes() == before  # still in its own journal mode, not switched to WAL
    assert sorted(p.name for p in (tmp_path / "foreign").iterdir()) == ["run.sqlite"]


def test_any_directory_name_works(tmp_path: Path) -> None:
    directory = tmp_path / "run #1?x=%20"
    with RunStore.create(directory, config_toml="a") as store:
        store.add_individual(row(1))
    with RunStore.open(directory) as store:
        assert store.individuals() == [row(1)]


def test_a_new_run_never_overwrites(tmp_path: Path) -> None:
    RunStore.create(tmp_path / "run", config_toml="a").close()
    with pytest.raises(StoreError, match="already holds a run"):
        RunStore.create(tmp_path / "run", config_toml="b")
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    with pytest.raises(StoreError, match="not empty"):
        RunStore.create(tmp_path / "other", config_toml="b")
    with RunStore.open(tmp_path / "run") as store:
        assert store.config_toml == "a"
    assert sorted(p.name for p in (tmp_path / "other").iterdir()) == ["notes.txt"]


def test_unknown_individual(tmp_path: Path) -> None:
    with RunStore.create(tmp_path / "run", config_toml="") as store, pytest.raises(
        StoreError, match="no individual with id 4"
    ):
        store.individual(4)


def test_a_create_killed_before_the_rename_leaves_no_run(tmp_path: Path) -> None:
    directory = tmp_path / "run"
    directory.mkdir()
    (directory / ".run.sqlite.new").write_text("half a database")
    (directory / ".run.sqlite.new-wal").write_text("")
    with pytest.raises(StoreError, match="not a run directory"):
        RunStore.open(directory)
    with RunStore.create(directory, config_toml="x") as store:
        assert store.config_toml == "x"
    assert sorted(p.name for p in directory.iterdir() if "wal" not in p.name
                  and "shm" not in p.name) == ["config.toml", "run.lock", "run.sqlite"]


WRITER = """
import itertools, sys
from ecosystem.experiment.store import RunStore
sys.path.insert(0, sys.argv[2])
from test_store_evolve import row
directory = sys.argv[1]
try:
    store = RunStore.open(directory)
except Exception:
    store = RunStore.create(directory, config_toml="k")
start = max(store.stored_ids(), default=0) + 1
for i in itertools.count(start):
    store.add_individual(row(i))
"""


def test_kill_9_during_commits_never_loses_or_duplicates_a_row(tmp_path: Path) -> None:
    """A writer committing as fast as it can is SIGKILLed (often inside a commit), four times;
    every committed row is intact, ids have no gap and no duplicate, and writing goes on."""
    directory = tmp_path / "run"
    here = str(Path(__file__).parent)
    counts = []
    for kill in range(4):
        process = subprocess.Popen([sys.executable, "-c", WRITER, str(directory), here],
                                   cwd=Path(__file__).resolve().parents[3])
        deadline = time.monotonic() + 60
        while _count(directory) < 10 * (kill + 1) and time.monotonic() < deadline:
            assert process.poll() is None, "the writer stopped by itself"
            time.sleep(0.005)
        os.kill(process.pid, signal.SIGKILL)
        process.wait()
        counts.append(_count(directory))
    assert counts == sorted(counts) and counts[-1] >= 40
    with RunStore.open(directory) as store:
        rows = store.individuals()
        integrity = store._db.execute("PRAGMA integrity_check").fetchone()[0]
    assert integrity == "ok"
    assert rows == [row(i) for i in range(1, len(rows) + 1)]


def _count(directory: Path) -> int:
    try:
        with RunStore.open(directory) as store:
            return len(store.stored_ids())
    except StoreError:
        return 0
