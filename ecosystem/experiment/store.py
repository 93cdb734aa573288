"""Crash-safe run storage: a run directory with a copy of its config and an SQLite database.

Layout of a run directory::

    RUN/config.toml     the effective experiment config (a copy; the database holds the original)
    RUN/run.sqlite      the database (WAL mode: RUN/run.sqlite-wal and -shm beside it)
    RUN/run.rrd         the run recording (written by ecosystem.runs.run_recording)
    RUN/run.lock        held (flock) by the one process writing the run

Tables:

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
write a run: :meth:`RunStore.create` and ``RunStore.open(..., writer=True)`` take an exclusive
``flock`` on ``RUN/run.lock`` (the kernel drops it when the process ends, even by kill -9, so a
lock is never stale) and a second writer is refused at once. A process killed at any moment
leaves every committed row intact (SQLite's WAL journal, ``synchronous=FULL``) and nothing
half-written.

Damage (a damaged database page, a row whose JSON does not decode) is a :class:`StoreError`
naming the run, the table and the row; a writer checks the whole database before it starts, so a
damaged run is refused before anything in its directory changes (:func:`left_as_found`).
Readers (``tol report``, ``tol replay``) only read; on read-only storage they open the database
read-only (immutable when SQLite cannot make its shared-memory file there: rows a killed writer
left in an un-checkpointed WAL are then not seen), and :meth:`RunStore.readable_individuals`
reads around damaged rows.
"""

from __future__ import annotations

import dataclasses
import fcntl
import functools
import json
import os
import sqlite3
import time
import typing
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from genome.errors import TolError

SCHEMA_VERSION = 1
DB_NAME = "run.sqlite"
CONFIG_NAME = "config.toml"
RRD_NAME = "run.rrd"
LOCK_NAME = "run.lock"
_SIDE_FILES = (f"{DB_NAME}-wal", f"{DB_NAME}-shm", LOCK_NAME)
"""Files that opening a run may create beside the database; a refusal removes those it made."""


class StoreError(TolError):
    """A run directory or database problem the user can act on (names the path)."""


@dataclass(frozen=True, kw_only=True)
class IndividualRow:
    """One stored individual; genomes and curves are JSON text, times in seconds.

    ``born_at`` is the Unix time at conception, ``finished_at`` when its row was written;
    ``wall_s`` is the wall time of its life (development, infancy, evaluation) in its worker.
    ``body_genome`` and ``brain_genome`` are the genotype as born; ``learned_brain`` is the brain
    genome at the end of infancy (equal to ``brain_genome`` for darwinian runs).
    """

    id: int
    generation: int
    slot: int
    parents: tuple[int, ...]
    born_at: float
    finished_at: float
    body_genome: str
    brain_genome: str
    learned_brain: str
    fitness: float
    initial_fitness: float
    evaluations: int
    curve: tuple[float, ...]
    reason: str
    wall_s: float
    descriptors: dict[str, float]
    terms: dict[str, float]


@dataclass(frozen=True, kw_only=True)
class GenerationRow:
    """Statistics of the population after one generation (fitness in the fitness unit, cm/s
    for speed). ``population`` lists the ids alive at the end of the generation; ``births`` and
    ``evaluations`` count all individuals and episodes so far."""

    generation: int
    births: int
    evaluations: int
    best: float
    mean: float
    median: float
    diversity: float
    best_id: int
    population: tuple[int, ...]
    finished_at: float


@dataclass(frozen=True, kw_only=True)
class CheckpointRow:
    """The latest infancy checkpoint of individual ``individual_id``: ``evaluations`` done so
    far, ``saved_at`` Unix time, ``state`` the checkpoint as bytes
    (:mod:`ecosystem.life.life_checkpoint`)."""

    individual_id: int
    evaluations: int
    saved_at: float
    state: bytes


_SQL_TYPES: dict[type, str] = {int: "INTEGER", float: "REAL", str: "TEXT", bytes: "BLOB"}
"""Column type of a scalar field; tuples and dicts are stored as JSON text."""


Row = typing.TypeVar("Row")


@dataclass(frozen=True)
class _Table(typing.Generic[Row]):
    """A table whose columns are the fields of a row dataclass, in field order (the first one is
    the primary key): the schema, the column names and the row <-> values codec, derived once."""

    name: str
    row_type: type[Row]
    constraints: tuple[str, ...] = ()

    @functools.cached_property
    def kinds(self) -> dict[str, Any]:
        """Field name -> its type (``int``, ``float``, ``str``, ``tuple[...]``, ``dict[...]``)."""
        return typing.get_type_hints(self.row_type)

    @functools.cached_property
    def columns(self) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(typing.cast(Any, self.row_type)))

    def schema(self) -> str:
        """``CREATE TABLE IF NOT EXISTS`` for this table."""
        kinds = self.kinds
        lines = [f"{name} {_SQL_TYPES.get(kinds[name], 'TEXT')} NOT NULL" for name in self.columns]
        lines[0] = lines[0].replace("NOT NULL", "PRIMARY KEY")
        body = ",\n    ".join([*lines, *self.constraints])
        return f"CREATE TABLE IF NOT EXISTS {self.name} (\n    {body}\n);"

    def values(self, row: Row) -> tuple[Any, ...]:
        kinds = self.kinds
        return tuple(_encode(kinds[name], getattr(row, name)) for name in self.columns)

    def row(self, values: Sequence[Any]) -> Row:
        """The row of stored ``values``; ValueError naming the column that does not decode."""
        kinds = self.kinds
        decoded = {}
        for name, value in zip(self.columns, values, strict=True):
            try:
                decoded[name] = _decode(kinds[name], value)
            except (ValueError, TypeError, AttributeError, KeyError, IndexError) as error:
                raise ValueError(f"column {name!r} does not decode ({error})") from None
        return self.row_type(**decoded)


def _encode(kind: Any, value: Any) -> Any:
    if kind in _SQL_TYPES:
        return value
    return json.dumps(list(value) if typing.get_origin(kind) is tuple else value)


def _decode(kind: Any, value: Any) -> Any:
    if kind in _SQL_TYPES:
        return kind(value)
    data, args = json.loads(value), typing.get_args(kind)
    if typing.get_origin(kind) is tuple:
        return tuple(args[0](item) for item in data)
    return {args[0](key): args[1](item) for key, item in data.items()}


_INDIVIDUALS = _Table("individuals", IndividualRow, ("UNIQUE (generation, slot)",))
_GENERATIONS = _Table("generations", GenerationRow)
_CHECKPOINTS = _Table("infancy_checkpoints", CheckpointRow)
_SCHEMA = "\n".join([
    "CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);",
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
        lock = RunLock.acquire(directory)
        try:
            check_new_run_directory(directory)  # another writer may have made it meanwhile
        except StoreError:
            lock.release()
            raise
        lock.sign()
        staging = directory / f".{DB_NAME}.new"
        for leftover in directory.glob(f".{DB_NAME}.new*"):  # an earlier create killed midway
            leftover.unlink()
        connection = _connect(staging)
        with connection:
            connection.executescript(_SCHEMA)
            connection.executemany(
                "INSERT INTO meta (key, value) VALUES (?, ?)",
                [
                    ("schema", str(SCHEMA_VERSION)),
                    ("config_toml", config_toml),
                    ("created_at", repr(time.time())),
                ],
            )
        connection.close()  # checkpoints and removes the WAL: the file is complete
        staging.replace(directory / DB_NAME)  # atomic: the run exists whole or not at all
        fsync_path(directory)  # the rename itself survives a power cut, not only a kill
        store = cls(directory, _connect(directory / DB_NAME, create=False), lock)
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
                return cls(directory, _connect_reader(path))
            lock = RunLock.acquire(directory)
            try:
                check_whole_run(directory)
                store = cls(directory, _connect(path, create=False), lock)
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
        target = self.directory / CONFIG_NAME
        temporary = target.with_suffix(".toml.tmp")
        temporary.write_text(self.config_toml, encoding="utf-8")
        temporary.replace(target)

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
        table: _Table[Row],
        row: Row,
        what: str,
        *,
        verb: str = "INSERT",
        also: tuple[str, tuple[Any, ...]] | None = None,
    ) -> None:
        """One row (and the ``also`` statement) in one committed transaction; StoreError naming
        ``what`` if it exists."""
        placeholders = ", ".join("?" for _ in table.columns)
        try:
            with self._db:
                self._db.execute(
                    f"{verb} INTO {table.name} ({', '.join(table.columns)}) "
                    f"VALUES ({placeholders})",
                    table.values(row),
                )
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

    def _readable(self, table: _Table[Row]) -> tuple[list[Row], list[str]]:
        """The rows of ``table`` that decode, by key, and what could not be read."""
        rows: list[Row] = []
        problems: list[str] = []
        key = table.columns[0]
        try:
            cursor = self._db.execute(
                f"SELECT {', '.join(table.columns)} FROM {table.name} ORDER BY {key}"
            )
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
            cursor = self._db.execute(
                f"SELECT {', '.join(_INDIVIDUALS.columns)} FROM individuals WHERE id = ?",
                (individual_id,),
            )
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


class RunLock:
    """The exclusive ``flock`` on ``RUN/run.lock`` of the process writing a run.

    The kernel releases it when the process ends, however it ends, so it is never stale; the
    file (holding the writer's pid, for the message) may stay behind harmlessly.
    """

    def __init__(self, path: Path, descriptor: int) -> None:
        self.path = path
        self._descriptor: int | None = descriptor

    @classmethod
    def acquire(cls, directory: Path) -> RunLock:
        """The lock of ``directory``'s run; StoreError at once if another process holds it."""
        path = directory / LOCK_NAME
        try:
            descriptor = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as error:
            raise StoreError(f"{directory}: cannot lock the run ({error.strerror})") from None
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = os.pread(descriptor, 32, 0).decode(errors="replace").strip() or "?"
            os.close(descriptor)
            raise StoreError(
                f"{directory}: another process (pid {holder}) is writing this run; "
                "wait for it to end"
            ) from None
        return cls(path, descriptor)

    def sign(self) -> None:
        """Write this process's pid into the lock file (once the run is accepted for writing,
        so a refusal leaves the file as it was)."""
        if self._descriptor is not None:
            os.ftruncate(self._descriptor, 0)
            os.pwrite(self._descriptor, f"{os.getpid()}\n".encode(), 0)

    def release(self) -> None:
        if self._descriptor is not None:
            os.close(self._descriptor)  # closing the only descriptor drops the flock
            self._descriptor = None


@contextmanager
def left_as_found(directory: Path) -> Iterator[None]:
    """On an error inside, remove the side files (:data:`_SIDE_FILES`) that were not there
    before, so a refused run directory is left exactly as it was."""
    before = {name for name in _SIDE_FILES if (directory / name).exists()}
    try:
        yield
    except BaseException:
        for name in _SIDE_FILES:
            if name not in before:
                (directory / name).unlink(missing_ok=True)
        raise


def check_whole_run(directory: Path) -> None:
    """StoreError naming the run and the damage unless every page and row of its database reads
    (SQLite's ``quick_check``, then every row decoded); read-only."""
    store = RunStore(directory, _connect_read_only(directory / DB_NAME))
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


def check_new_run_directory(directory: Path) -> None:
    """StoreError unless ``directory`` is absent or empty (a new run never mixes with files)."""
    if (directory / DB_NAME).exists():
        raise StoreError(
            f"{directory}: already holds a run "
            "(use --resume to continue it, or --run DIR for a new run)"
        )
    if directory.exists() and not directory.is_dir():
        raise StoreError(f"{directory}: exists and is not a directory")
    if directory.is_dir() and any(
        not p.name.startswith(f".{DB_NAME}.new") and p.name != LOCK_NAME
        for p in directory.iterdir()
    ):
        raise StoreError(f"{directory}: not empty and not a run directory; choose another --run")


def check_run_database(path: Path) -> None:
    """StoreError unless ``path`` is a run database of this schema.

    Read only, and before any PRAGMA: a file that is not a run (another SQLite database, text)
    is refused without being changed.
    """
    try:
        connection = _connect_read_only(path)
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


def _uri(path: Path, mode: str) -> str:
    """An SQLite URI for ``path`` (percent-encoded, so any file name works)."""
    return f"{path.resolve().as_uri()}?mode={mode}"


def fsync_path(path: Path) -> None:
    """Flush a file's or a directory's entries to the disk (a rename or a write then survives a
    power cut, not only a kill)."""
    descriptor = os.open(path, os.O_RDONLY)
    try:
        os.fsync(descriptor)
    finally:
        os.close(descriptor)


def _connect_reader(path: Path) -> sqlite3.Connection:
    """A connection for reading: a normal one where the storage is writable (its close tidies
    the WAL files away, as a writer's does), else a read-only one."""
    try:
        return _connect(path, create=False)
    except (StoreError, sqlite3.OperationalError):
        return _connect_read_only(path)


def _connect_read_only(path: Path) -> sqlite3.Connection:
    """A read-only connection; on read-only storage, where SQLite cannot make the WAL's shared
    memory file, one that treats the file as immutable."""
    connection = sqlite3.connect(_uri(path, "ro"), uri=True, timeout=30.0)
    try:
        connection.execute("SELECT count(*) FROM sqlite_master").fetchone()
        return connection
    except sqlite3.OperationalError:
        connection.close()
    try:
        return sqlite3.connect(_uri(path, "ro") + "&immutable=1", uri=True, timeout=30.0)
    except sqlite3.OperationalError as error:
        raise StoreError(f"{path}: cannot open the database ({error})") from None


def _connect(path: Path, *, create: bool = True) -> sqlite3.Connection:
    try:
        connection = sqlite3.connect(
            _uri(path, "rwc" if create else "rw"), uri=True, timeout=30.0, isolation_level=None
        )
    except sqlite3.OperationalError as error:
        raise StoreError(f"{path}: cannot open the database ({error})") from None
    connection.isolation_level = "DEFERRED"
    mode = connection.execute("PRAGMA journal_mode=WAL").fetchone()[0]
    if str(mode).lower() != "wal":  # e.g. a file system without shared memory
        connection.close()
        raise StoreError(f"{path}: cannot use SQLite's WAL journal here (journal mode {mode!r})")
    connection.execute("PRAGMA synchronous=FULL")
    return connection


@contextmanager
def open_run(directory: str | Path) -> Iterator[RunStore]:
    """``with open_run(path) as store:`` for read-only uses (report, replay)."""
    store = RunStore.open(directory)
    try:
        yield store
    finally:
        store.close()


__all__ = [
    "CONFIG_NAME",
    "DB_NAME",
    "LOCK_NAME",
    "RRD_NAME",
    "SCHEMA_VERSION",
    "CheckpointRow",
    "GenerationRow",
    "IndividualRow",
    "RunLock",
    "RunStore",
    "StoreError",
    "check_new_run_directory",
    "check_run_database",
    "check_whole_run",
    "fsync_path",
    "left_as_found",
    "open_run",
]
