"""The arena store: events and individuals as they happen, replay skipped, one writer."""

from __future__ import annotations

import math
import multiprocessing
from pathlib import Path

import pytest

from ecosystem.experiment.arena_rows import ArenaEvent, ArenaIndividual, CensusRow
from ecosystem.experiment.arena_store import ArenaStore, is_arena_run
from ecosystem.experiment.store_error import StoreError


def _individual(i: int, **changes: object) -> ArenaIndividual:
    values: dict[str, object] = dict(
        id=i, parents=(), origin="initial", born_s=0.0, died_s=None, cause=None,
        body_genome="{}", brain_genome="{}", learned_brain="{}", fitness=1.5,
        infancy_fitness=1.0, windows=3, curve=(0.5, 1.0, 1.5), descriptors={"modules": 4.0},
    )
    values.update(changes)
    return ArenaIndividual(**values)  # type: ignore[arg-type]


def _event(seq: int, kind: str = "birth", subject: int = 0) -> ArenaEvent:
    return ArenaEvent(seq=seq, time_s=0.1 * seq, kind=kind, subject=subject, others=(1, 2),
                      detail={"origin": "birth", "population_fitness": [1.0, 2.0]})


def test_events_and_individuals_round_trip(tmp_path: Path) -> None:
    with ArenaStore.create(tmp_path / "run", "[arena]\n") as store:
        assert store.record(_event(0), (_individual(0),))
        assert store.record(_event(1, "death"), (_individual(0, died_s=3.0, cause="age"),))
        store.write_census(CensusRow(time_s=1.0, population=1, adults=0, births=0, deaths=0,
                                     median_fitness=math.nan, best_fitness=math.nan))
    assert is_arena_run(tmp_path / "run")
    with ArenaStore.open(tmp_path / "run") as store:
        assert [e.kind for e in store.events()] == ["birth", "death"]
        assert store.events()[0] == _event(0)
        assert store.individuals() == [_individual(0, died_s=3.0, cause="age")]
        census = store.census()[0]
        assert census.population == 1 and math.isnan(census.median_fitness)
        assert store.meta()["kind"] == "arena"


def test_a_replayed_event_is_skipped_with_its_rows(tmp_path: Path) -> None:
    with ArenaStore.create(tmp_path / "run", "") as store:
        store.record(_event(0), (_individual(0, fitness=2.0),))
        assert not store.record(_event(0), (_individual(0, fitness=9.0),))
        assert store.individuals()[0].fitness == 2.0
        assert store.count_events() == 1


def test_checkpoints_keep_the_newest_two(tmp_path: Path) -> None:
    with ArenaStore.create(tmp_path / "run", "") as store:
        for t in (0.0, 60.0, 120.0):
            store.save_checkpoint(t, int(t), b"state %d" % int(t))
        assert store.latest_checkpoint() == (120.0, 120, b"state 120")


def test_a_second_run_in_the_same_directory_is_refused(tmp_path: Path) -> None:
    ArenaStore.create(tmp_path / "run", "").close()
    with pytest.raises(StoreError, match="already holds an arena run"):
        ArenaStore.create(tmp_path / "run", "")
    with pytest.raises(StoreError, match="no arena run"):
        ArenaStore.open(tmp_path / "elsewhere")


def _hold_lock(directory: str, ready: object, release: object) -> None:
    store = ArenaStore.open(directory, write=True)
    ready.set()  # type: ignore[attr-defined]
    release.wait(10)  # type: ignore[attr-defined]
    store.close()


def test_one_writer_at_a_time_and_a_killed_writer_leaves_no_lock(tmp_path: Path) -> None:
    ArenaStore.create(tmp_path / "run", "").close()
    context = multiprocessing.get_context("spawn")
    ready, release = context.Event(), context.Event()
    holder = context.Process(target=_hold_lock, args=(str(tmp_path / "run"), ready, release))
    holder.start()
    assert ready.wait(30)
    with pytest.raises(StoreError, match=r"another process \(pid \d+\) is writing"):
        ArenaStore.open(tmp_path / "run", write=True)
    holder.kill()
    holder.join()
    ArenaStore.open(tmp_path / "run", write=True).close()


def test_a_damaged_database_is_a_store_error_naming_it(tmp_path: Path) -> None:
    ArenaStore.create(tmp_path / "run", "").close()
    database = tmp_path / "run" / "arena.sqlite"
    database.write_bytes(b"this is not a database" * 100)
    with pytest.raises(StoreError, match="damaged database"):
        ArenaStore.open(tmp_path / "run")


def test_an_evolution_run_directory_is_refused(tmp_path: Path) -> None:
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "run.sqlite").write_bytes(b"")
    with pytest.raises(StoreError, match="holds an evolution run"):
        ArenaStore.create(tmp_path / "run", "")
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == ["run.sqlite"]


def test_a_new_run_never_mixes_with_other_files(tmp_path: Path) -> None:
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "notes.txt").write_text("mine")
    with pytest.raises(StoreError, match="not empty and not an arena run"):
        ArenaStore.create(tmp_path / "run", "")
    (tmp_path / "file").write_text("")
    with pytest.raises(StoreError, match="not a directory"):
        ArenaStore.create(tmp_path / "file", "")


def test_the_tables_keep_the_columns_of_runs_made_before(tmp_path: Path) -> None:
    """(name, type, NOT NULL, primary key) per column, as arena runs have always stored them."""
    import sqlite3

    ArenaStore.create(tmp_path / "run", "").close()
    db = sqlite3.connect(tmp_path / "run" / "arena.sqlite")
    columns = {name: [(r[1], r[2], r[3], r[5]) for r in db.execute(f"PRAGMA table_info({name})")]
               for name in ("individuals", "events", "census", "checkpoints")}
    db.close()
    real, integer, text = "REAL", "INTEGER", "TEXT"
    assert columns == {
        "individuals": [
            ("id", integer, 0, 1), ("parents", text, 1, 0), ("origin", text, 1, 0),
            ("born_s", real, 1, 0), ("died_s", real, 0, 0), ("cause", text, 0, 0),
            ("body_genome", text, 1, 0), ("brain_genome", text, 1, 0),
            ("learned_brain", text, 1, 0), ("fitness", real, 1, 0),
            ("infancy_fitness", real, 1, 0), ("windows", integer, 1, 0),
            ("curve", text, 1, 0), ("descriptors", text, 1, 0),
        ],
        "events": [
            ("seq", integer, 0, 1), ("time_s", real, 1, 0), ("kind", text, 1, 0),
            ("subject", integer, 0, 0), ("others", text, 1, 0), ("detail", text, 1, 0),
        ],
        "census": [
            ("time_s", real, 0, 1), ("population", integer, 1, 0), ("adults", integer, 1, 0),
            ("births", integer, 1, 0), ("deaths", integer, 1, 0),
            ("median_fitness", real, 0, 0), ("best_fitness", real, 0, 0),
        ],
        "checkpoints": [
            ("time_s", real, 0, 1), ("next_seq", integer, 1, 0), ("state", "BLOB", 1, 0),
        ],
    }
