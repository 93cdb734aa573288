"""Crash-safe storage of an arena run: every individual, every event, the census, checkpoints.

Layout of an arena run directory::

    RUN/arena.toml      the effective arena config (a copy; the database holds the original)
    RUN/arena.sqlite    the database (WAL journal)
    RUN/arena.lock      held (flock) by the one process writing the run
    RUN/arena.rrd       the recording (arena-resume-N.rrd for the parts after each resume)

The rows are :mod:`ecosystem.experiment.arena_rows`; the lock, the checks of a new directory and
the database file work as an evolution run's (:mod:`~ecosystem.experiment.run_directory`,
:mod:`~ecosystem.experiment.sqlite_files`). Tables:

* ``meta``: key/value text (``kind`` = ``arena``, ``schema``, ``config_toml``, ``created_at``);
* ``individuals``: one row per robot that was born (initial, child or reseeded), rewritten as its
  life goes on (infancy done, death): genomes as born and as learned, parents, birth and death
  time (s of simulated time), cause of death, fitness;
* ``events``: numbered in the order they happened (``seq``): birth, mature, mating, miscarriage,
  death, reseed, with the simulated time, the robots concerned and details as JSON;
* ``census``: population size and fitness statistics once per second of simulated time;
* ``checkpoints``: the pickled arena state at a simulated time (the last two are kept).

Writes happen as things happen, each event in one transaction with the individual row it changes.
Events are numbered deterministically, so a resumed run (which replays from its last checkpoint
and, being deterministic, makes the same events again) skips those already stored: a ``kill -9``
at any moment loses nothing that was committed and duplicates nothing.
"""

from __future__ import annotations

import sqlite3
import time
from pathlib import Path

from ecosystem.experiment.arena_rows import (
    ArenaCheckpointRow,
    ArenaEvent,
    ArenaIndividual,
    CensusRow,
)
from ecosystem.experiment.run_directory import DB_NAME as EVOLUTION_DB_NAME
from ecosystem.experiment.run_directory import RunLock, check_empty_directory, write_atomically
from ecosystem.experiment.sqlite_files import (
    connect_for_writing,
    connect_read_only,
    create_database,
)
from ecosystem.experiment.sqlite_table import META_SCHEMA, Row, SqliteTable
from ecosystem.experiment.store_error import StoreError

SCHEMA_VERSION = 1
DB_NAME = "arena.sqlite"
CONFIG_NAME = "arena.toml"
LOCK_NAME = "arena.lock"
STAGING_NAME = f"{DB_NAME}.new"
"""The name a new run's database is built under before it is renamed to :data:`DB_NAME`."""
KEPT_CHECKPOINTS = 2

_INDIVIDUALS = SqliteTable("individuals", ArenaIndividual)
_EVENTS = SqliteTable("events", ArenaEvent)
_CENSUS = SqliteTable("census", CensusRow,
                      nan_as_null=frozenset({"median_fitness", "best_fitness"}))
_CHECKPOINTS = SqliteTable("checkpoints", ArenaCheckpointRow)
_SCHEMA = "\n".join([META_SCHEMA, *(table.schema() for table in
                                     (_INDIVIDUALS, _EVENTS, _CENSUS, _CHECKPOINTS))])


class ArenaStore:
    """The database of one arena run directory; one writer at a time (see :meth:`create`)."""

    def __init__(
        self, directory: Path, connection: sqlite3.Connection, lock: RunLock | None
    ) -> None:
        self.directory = directory
        self._db = connection
        self._lock = lock

    # ------------------------------------------------------------------ opening

    @classmethod
    def create(cls, directory: str | Path, config_toml: str) -> ArenaStore:
        """Make a new run directory; StoreError if it already holds a run or is not writable.

        The database is written complete (schema and meta) under a temporary name and then
        renamed, so a reader never sees a half-made store, and a kill leaves none behind.
        """
        path = Path(directory)
        if (path / DB_NAME).exists():
            raise StoreError(f"{path}: already holds an arena run (resume it with --resume)")
        if (path / EVOLUTION_DB_NAME).exists():
            raise StoreError(f"{path}: holds an evolution run (tol evolve); choose another --run")
        check_empty_directory(
            path, "an arena run",
            kept=lambda name: name == LOCK_NAME or name.startswith(STAGING_NAME),
        )
        try:
            path.mkdir(parents=True, exist_ok=True)
            create_database(path / DB_NAME, path / STAGING_NAME, _SCHEMA, [
                ("kind", "arena"), ("schema", str(SCHEMA_VERSION)),
                ("config_toml", config_toml), ("created_at", repr(time.time())),
            ])
        except OSError as error:
            raise StoreError(
                f"{path}: cannot create the arena run ({error.strerror})"
            ) from None
        store = cls.open(path, write=True)
        write_atomically(path / CONFIG_NAME, config_toml)
        return store

    @classmethod
    def open(cls, directory: str | Path, *, write: bool = False) -> ArenaStore:
        """Open an existing arena run (``write``: take the run's lock, for resuming)."""
        path = Path(directory)
        database = path / DB_NAME
        if not database.is_file():
            raise StoreError(f"{path}: no arena run here (no {DB_NAME})")
        lock = RunLock.acquire(path / LOCK_NAME) if write else None
        store: ArenaStore | None = None
        try:
            connection = (connect_for_writing(database, create=False) if write
                          else connect_read_only(database))
            store = cls(path, connection, lock)
            kind = store.meta().get("kind")
        except (sqlite3.DatabaseError, StoreError) as error:
            if store is not None:
                store.close()  # releases the lock too
            elif lock is not None:
                lock.release()
            if isinstance(error, StoreError):
                raise
            raise StoreError(f"{database}: damaged database ({error})") from None
        if kind != "arena":
            store.close()
            raise StoreError(f"{path}: not an arena run (kind {kind!r})")
        if lock is not None:
            lock.sign()
        return store

    def close(self) -> None:
        self._db.close()
        if self._lock is not None:
            self._lock.release()
            self._lock = None

    def __enter__(self) -> ArenaStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ writing

    def has_event(self, seq: int) -> bool:
        row = self._db.execute("SELECT 1 FROM events WHERE seq = ?", (seq,)).fetchone()
        return row is not None

    def record(self, event: ArenaEvent, individuals: tuple[ArenaIndividual, ...] = ()) -> bool:
        """Store ``event`` with the individual rows it changes, in one transaction; False (and
        nothing written) if the event is already stored (a resumed run replaying it)."""
        if self.has_event(event.seq):
            return False
        with self._db:
            self._db.execute(_EVENTS.insert_statement(), _EVENTS.values(event))
            for row in individuals:
                self._db.execute(_INDIVIDUALS.insert_statement("INSERT OR REPLACE"),
                                 _INDIVIDUALS.values(row))
        return True

    def write_individual(self, row: ArenaIndividual) -> None:
        """Store ``row`` alone (the final state of the robots alive when the run ends)."""
        with self._db:
            self._db.execute(_INDIVIDUALS.insert_statement("INSERT OR REPLACE"),
                             _INDIVIDUALS.values(row))

    def write_census(self, row: CensusRow) -> None:
        with self._db:
            self._db.execute(_CENSUS.insert_statement("INSERT OR REPLACE"), _CENSUS.values(row))

    def save_checkpoint(self, time_s: float, next_seq: int, state: bytes) -> None:
        """Store a checkpoint and drop all but the newest :data:`KEPT_CHECKPOINTS`."""
        row = ArenaCheckpointRow(time_s=time_s, next_seq=next_seq, state=state)
        with self._db:
            self._db.execute(_CHECKPOINTS.insert_statement("INSERT OR REPLACE"),
                             _CHECKPOINTS.values(row))
            self._db.execute(
                "DELETE FROM checkpoints WHERE time_s NOT IN "
                "(SELECT time_s FROM checkpoints ORDER BY time_s DESC LIMIT ?)",
                (KEPT_CHECKPOINTS,),
            )

    def set_meta(self, key: str, value: str) -> None:
        with self._db:
            self._db.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, value))

    # ------------------------------------------------------------------ reading

    def meta(self) -> dict[str, str]:
        return dict(self._db.execute("SELECT key, value FROM meta").fetchall())

    def latest_checkpoint(self) -> tuple[float, int, bytes] | None:
        values = self._db.execute(
            f"{_CHECKPOINTS.select_statement()} ORDER BY time_s DESC LIMIT 1"
        ).fetchone()
        if values is None:
            return None
        row = _CHECKPOINTS.row(values)
        return row.time_s, row.next_seq, row.state

    def individuals(self) -> list[ArenaIndividual]:
        return self._rows(_INDIVIDUALS)

    def events(self) -> list[ArenaEvent]:
        return self._rows(_EVENTS)

    def census(self) -> list[CensusRow]:
        return self._rows(_CENSUS)

    def _rows(self, table: SqliteTable[Row]) -> list[Row]:
        """Every row of ``table``, by its key."""
        cursor = self._db.execute(f"{table.select_statement()} ORDER BY {table.columns[0]}")
        return [table.row(values) for values in cursor]

    def count_events(self) -> int:
        return int(self._db.execute("SELECT COUNT(*) FROM events").fetchone()[0])


def is_arena_run(directory: str | Path) -> bool:
    """True if ``directory`` holds an arena run database."""
    return (Path(directory) / DB_NAME).is_file()


__all__ = [
    "CONFIG_NAME",
    "DB_NAME",
    "KEPT_CHECKPOINTS",
    "LOCK_NAME",
    "SCHEMA_VERSION",
    "ArenaStore",
    "is_arena_run",
]
