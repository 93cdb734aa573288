"""Crash-safe run storage: the SQLite database of an evolution run and its queries.

The run directory (``RUN/run.sqlite``, a copy of the config in ``RUN/config.toml``, the lock of
the one writer) is :mod:`ecosystem.experiment.run_directory`; the rows are
:mod:`ecosystem.experiment.run_rows`. Tables:

* ``meta``: key/value text (``schema``, ``config_toml``, ``created_at``...);
* ``individuals``: one row per individual, inserted and committed in one transaction when the
  individual is done (developed, learned, evaluated). ``(generation, slot)`` is unique and so is
  ``id``: a second insert of the same individual is a :class:`StoreError`, never a duplicate;
* ``generations``: population statistics, one row per finished generation;
* ``infancy_checkpoints``: at most one row per individual still in its infancy, the latest
  checkpoint of its learning (``state``: bytes the life layer writes and reads, a pickle, so
  resume only runs you trust, as with any pickle). It is replaced as the infancy goes on and
  deleted in the transaction that inserts the individual's row. Runs made before the table
  existed get it when opened for writing.

Only the run's main process writes; workers return results to it. One process at a time may
write a run: :meth:`RunStore.create` and ``RunStore.open(..., writer=True)`` take the run's
:class:`~ecosystem.experiment.run_directory.RunLock` and a second writer is refused at once. A
process killed at any moment leaves every committed row intact (SQLite's WAL journal,
``synchronous=FULL``: :mod:`ecosystem.experiment.sqlite_files`) and nothing half-written.

Damage (a damaged database page, a row whose JSON does not decode) is a :class:`StoreError`
naming the run, the table and the row; a writer checks the whole database before it starts, so a
damaged run is refused before anything in its directory changes
(:func:`~ecosystem.experiment.run_directory.left_as_found`). Readers (``tol report``,
``tol replay``) only read; on read-only storage they open the database read-only (immutable when
SQLite cannot make its shared-memory file there: rows a killed writer left in an
un-checkpointed WAL are then not seen), and :meth:`RunStore.readable_individuals` reads around
damaged rows.
"""

from __future__ import annotations

import sqlite3
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ecosystem.experiment.run_directory import (
    CONFIG_NAME,
    DB_NAME,
    LOCK_NAME,
    STAGING_NAME,
    RunLock,
    check_new_run_directory,
    left_as_found,
    write_atomically,
)
from ecosystem.experiment.run_rows import CheckpointRow, GenerationRow, IndividualRow
from ecosystem.experiment.sqlite_files import (
    connect_for_reading,
    connect_for_writing,
    connect_read_only,
    create_database,
)
from ecosystem.experiment.sqlite_table import META_SCHEMA, Row, SqliteTable
from ecosystem.experiment.store_error import StoreError

SCHEMA_VERSION = 1

_INDIVIDUALS = SqliteTable("individuals", IndividualRow, ("UNIQUE (generation, slot)",))
_GENERATIONS = SqliteTable("generations", GenerationRow)
_CHECKPOINTS = SqliteTable("infancy_checkpoints", CheckpointRow)
_SCHEMA = "\n".join([
    META_SCHEMA,
    _INDIVIDUALS.schema(),
    _GENERATIONS.schema(),
    _CHECKPOINTS.schema(),
])


class RunStore:
    """The database of one run. Use :meth:`create` or :meth:`open`; close it (context manager)."""

    def __init__(
        self, directory: Path, connection: sqlite3.Connection, lock: RunLock | None = None
    ) -> None:
        self.directory = directory
        self._db = connection
        self._lock = lock

    # ------------------------------------------------------------------ opening

    @classmethod
    def create(cls, directory: str | Path, *, config_toml: str) -> RunStore:
        """Make a new run in ``directory`` (created if needed; must not hold anything else).

        The database (with the config text in ``meta``) is built under a temporary name and
        renamed into place, then ``config.toml`` is written: a kill at any moment leaves either
        no run (the directory may be reused) or a run that :meth:`open` can resume.
        """
        directory = Path(directory)
        check_new_run_directory(directory)
        try:
            directory.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise StoreError(f"{directory}: cannot create the run directory ({error})") from None
        lock = RunLock.acquire(directory / LOCK_NAME)
        try:
            check_new_run_directory(directory)  # another writer may have made it meanwhile
        except StoreError:
            lock.release()
            raise
        lock.sign()
        create_database(directory / DB_NAME, directory / STAGING_NAME, _SCHEMA, [
            ("schema", str(SCHEMA_VERSION)),
            ("config_toml", config_toml),
            ("created_at", repr(time.time())),
        ])
        store = cls(directory, connect_for_writing(directory / DB_NAME, create=False), lock)
        store.write_config_copy()
        return store

    @classmethod
    def open(cls, directory: str | Path, *, writer: bool = False) -> RunStore:
        """Open an existing run, read-only unless ``writer``; StoreError if ``directory`` is not
        a run directory, is damaged, or (``writer``) another process writes it. A refusal
        leaves the directory as it was."""
        directory = Path(directory)
        path = directory / DB_NAME
        if not directory.is_dir():
            raise StoreError(f"{directory}: no such run directory")
        if not path.is_file():
            raise StoreError(f"{directory}: not a run directory (no {DB_NAME} in it)")
        with left_as_found(directory):
            check_run_database(path)
            if not writer:
                return cls(directory, connect_for_reading(path))
            lock = RunLock.acquire(directory / LOCK_NAME)
            try:
                check_whole_run(directory)
                store = cls(directory, connect_for_writing(path, create=False), lock)
                store._db.executescript(_CHECKPOINTS.schema())  # a run older than the table
            except BaseException:
                lock.release()
                raise
        lock.sign()
        return store

    def close(self) -> None:
        self._db.close()
        if self._lock is not None:
            self._lock.release()
            self._lock = None

    def __enter__(self) -> RunStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ meta

    @property
    def config_toml(self) -> str:
        return str(self.meta("config_toml"))

    def meta(self, key: str) -> str | None:
        with self._reading("meta"):
            row = self._db.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return None if row is None else str(row[0])

    @contextmanager
    def _reading(self, what: str) -> Iterator[None]:
        """Turn a damaged database met while reading ``what`` into a StoreError naming it."""
        try:
            yield
        except sqlite3.DatabaseError as error:
            raise StoreError(
                f"{self.directory}: the run database is damaged ({what}: {error})"
            ) from None

    def set_meta(self, key: str, value: str) -> None:
        with self._db:
            self._db.execute(
                "INSERT INTO meta (key, value) VALUES (?, ?) "
                "ON CONFLICT(key) DO UPDATE SET value = excluded.value",
                (key, value),
            )

    def write_config_copy(self) -> None:
        """(Re)write ``config.toml`` from the database, atomically."""
        write_atomically(self.directory / CONFIG_NAME, self.config_toml)

    # ------------------------------------------------------------------ individuals

    def add_individual(self, row: IndividualRow) -> None:
        """Insert and commit one finished individual (and drop its infancy checkpoint, in the
        same transaction); StoreError if its id or slot exists."""
        self._insert(
            _INDIVIDUALS, row,
            f"individual {row.id} (generation {row.generation}, slot {row.slot})",
            also=(f"DELETE FROM {_CHECKPOINTS.name} WHERE individual_id = ?", (row.id,)),
        )

    def _insert(
        self,
        table: SqliteTable[Row],
        row: Row,
        what: str,
        *,
        verb: str = "INSERT",
        also: tuple[str, tuple[Any, ...]] | None = None,
    ) -> None:
        """One row (and the ``also`` statement) in one committed transaction; StoreError naming
        ``what`` if it exists."""
        try:
            with self._db:
                self._db.execute(table.insert_statement(verb), table.values(row))
                if also is not None:
                    self._db.execute(*also)
        except sqlite3.IntegrityError as error:
            raise StoreError(
                f"{self.directory}: {what} is already stored ({error})"
            ) from None

    def individuals(self) -> list[IndividualRow]:
        """All stored individuals, by id; StoreError naming the first damaged one."""
        rows, problems = self.readable_individuals()
        if problems:
            raise StoreError(f"{self.directory}: {problems[0]}")
        return rows

    def readable_individuals(self) -> tuple[list[IndividualRow], list[str]]:
        """The individuals that can be read, by id, and one line per row or part that cannot."""
        return self._readable(_INDIVIDUALS)

    def _readable(self, table: SqliteTable[Row]) -> tuple[list[Row], list[str]]:
        """The rows of ``table`` that decode, by key, and what could not be read."""
        rows: list[Row] = []
        problems: list[str] = []
        key = table.columns[0]
        try:
            cursor = self._db.execute(f"{table.select_statement()} ORDER BY {key}")
            for values in cursor:
                try:
                    rows.append(table.row(values))
                except ValueError as error:
                    problems.append(f"{table.name} row {key} {values[0]!r} is damaged: {error}")
        except sqlite3.DatabaseError as error:
            after = f" after {key} {getattr(rows[-1], key)}" if rows else ""
            problems.append(f"{table.name}{after} cannot be read (damaged database: {error})")
        return rows, problems

    def individual(self, individual_id: int) -> IndividualRow:
        with self._reading(f"individual {individual_id}"):
            cursor = self._db.execute(f"{_INDIVIDUALS.select_statement()} WHERE id = ?",
                                      (individual_id,))
            values = cursor.fetchone()
        if values is None:
            raise StoreError(f"{self.directory}: no individual with id {individual_id}")
        try:
            return _INDIVIDUALS.row(values)
        except ValueError as error:
            raise StoreError(
                f"{self.directory}: individual {individual_id} is damaged: {error}"
            ) from None

    def stored_ids(self) -> set[int]:
        with self._reading("individual ids"):
            return {int(r[0]) for r in self._db.execute("SELECT id FROM individuals")}

    # ------------------------------------------------------------------ generations

    def add_generation(self, row: GenerationRow) -> None:
        """Insert and commit the statistics of one generation; StoreError if they exist."""
        self._insert(_GENERATIONS, row, f"generation {row.generation}")

    def generations(self) -> list[GenerationRow]:
        """All stored generations, in order; StoreError naming the first damaged one."""
        rows, problems = self.readable_generations()
        if problems:
            raise StoreError(f"{self.directory}: {problems[0]}")
        return rows

    def readable_generations(self) -> tuple[list[GenerationRow], list[str]]:
        """The generations that can be read, in order, and what cannot."""
        return self._readable(_GENERATIONS)

    # ------------------------------------------------------------------ infancy checkpoints

    def save_checkpoint(self, row: CheckpointRow) -> None:
        """Store (replace) the infancy checkpoint of ``row.individual_id``, committed."""
        self._insert(_CHECKPOINTS, row, f"checkpoint of individual {row.individual_id}",
                     verb="INSERT OR REPLACE")

    def checkpoints(self) -> dict[int, CheckpointRow]:
        """The stored infancy checkpoints by individual id (none in a run older than the table);
        StoreError naming the first damaged one."""
        with self._reading("infancy checkpoints"):
            exists = self._db.execute(
                "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?",
                (_CHECKPOINTS.name,),
            ).fetchone()
        if exists is None:
            return {}
        rows, problems = self._readable(_CHECKPOINTS)
        if problems:
            raise StoreError(f"{self.directory}: {problems[0]}")
        return {row.individual_id: row for row in rows}


def check_whole_run(directory: Path) -> None:
    """StoreError naming the run and the damage unless every page and row of its database reads
    (SQLite's ``quick_check``, then every row decoded); read-only."""
    store = RunStore(directory, connect_read_only(directory / DB_NAME))
    try:
        with store._reading("integrity check"):
            problems = [str(r[0]) for r in store._db.execute("PRAGMA quick_check").fetchall()]
        if problems != ["ok"]:
            raise StoreError(
                f"{directory}: the run database is damaged ({'; '.join(problems[:3])})"
            )
        for readable in (store.readable_individuals, store.readable_generations):
            _, damaged = readable()
            if damaged:
                raise StoreError(f"{directory}: {damaged[0]}")
    finally:
        store.close()


def check_run_database(path: Path) -> None:
    """StoreError unless ``path`` is a run database of this schema.

    Read only, and before any PRAGMA: a file that is not a run (another SQLite database, text)
    is refused without being changed.
    """
    try:
        connection = connect_read_only(path)
    except sqlite3.DatabaseError as error:
        raise StoreError(f"{path}: not a run database ({error})") from None
    try:
        rows = dict(connection.execute("SELECT key, value FROM meta").fetchall())
    except sqlite3.DatabaseError as error:
        raise StoreError(f"{path}: not a run database ({error})") from None
    finally:
        connection.close()
    if rows.get("schema") != str(SCHEMA_VERSION) or "config_toml" not in rows:
        raise StoreError(
            f"{path}: not a run database of schema {SCHEMA_VERSION} "
            f"(schema {rows.get('schema')!r})"
        )


@contextmanager
def open_run(directory: str | Path) -> Iterator[RunStore]:
    """``with open_run(path) as store:`` for read-only uses (report, replay)."""
    store = RunStore.open(directory)
    try:
        yield store
    finally:
        store.close()


__all__ = [
    "SCHEMA_VERSION",
    "RunStore",
    "check_run_database",
    "check_whole_run",
    "open_run",
]
