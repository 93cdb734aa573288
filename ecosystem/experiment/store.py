"""Crash-safe run storage: a run directory with a copy of its config and an SQLite database.

Layout of a run directory::

    RUN/config.toml     the effective experiment config (a copy; the database holds the original)
    RUN/run.sqlite      the database (WAL mode: RUN/run.sqlite-wal and -shm beside it)
    RUN/run.rrd         the run recording (written by ecosystem.runs.run_recording)

Tables:

* ``meta``: key/value text (``schema``, ``config_toml``, ``created_at``...);
* ``individuals``: one row per individual, inserted and committed in one transaction when the
  individual is done (developed, learned, evaluated). ``(generation, slot)`` is unique and so is
  ``id``: a second insert of the same individual is a :class:`StoreError`, never a duplicate;
* ``generations``: population statistics, one row per finished generation.

Only the run's main process writes; workers return results to it. A process killed at any
moment (kill -9) leaves every committed row intact (SQLite's WAL journal, ``synchronous=FULL``)
and nothing half-written.
"""

from __future__ import annotations

import json
import os
import sqlite3
import time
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


_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS individuals (
    id INTEGER PRIMARY KEY,
    generation INTEGER NOT NULL,
    slot INTEGER NOT NULL,
    parents TEXT NOT NULL,
    born_at REAL NOT NULL,
    finished_at REAL NOT NULL,
    body_genome TEXT NOT NULL,
    brain_genome TEXT NOT NULL,
    learned_brain TEXT NOT NULL,
    fitness REAL NOT NULL,
    initial_fitness REAL NOT NULL,
    evaluations INTEGER NOT NULL,
    curve TEXT NOT NULL,
    reason TEXT NOT NULL,
    wall_s REAL NOT NULL,
    descriptors TEXT NOT NULL,
    terms TEXT NOT NULL,
    UNIQUE (generation, slot)
);
CREATE TABLE IF NOT EXISTS generations (
    generation INTEGER PRIMARY KEY,
    births INTEGER NOT NULL,
    evaluations INTEGER NOT NULL,
    best REAL NOT NULL,
    mean REAL NOT NULL,
    median REAL NOT NULL,
    diversity REAL NOT NULL,
    best_id INTEGER NOT NULL,
    population TEXT NOT NULL,
    finished_at REAL NOT NULL
);
"""

_INDIVIDUAL_COLUMNS = (
    "id", "generation", "slot", "parents", "born_at", "finished_at", "body_genome",
    "brain_genome", "learned_brain", "fitness", "initial_fitness", "evaluations", "curve",
    "reason", "wall_s", "descriptors", "terms",
)
_GENERATION_COLUMNS = (
    "generation", "births", "evaluations", "best", "mean", "median", "diversity", "best_id",
    "population", "finished_at",
)


class RunStore:
    """The database of one run. Use :meth:`create` or :meth:`open`; close it (context manager)."""

    def __init__(self, directory: Path, connection: sqlite3.Connection) -> None:
        self.directory = directory
        self._db = connection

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
        _fsync_directory(directory)  # the rename itself survives a power cut, not only a kill
        store = cls(directory, _connect(directory / DB_NAME, create=False))
        store.write_config_copy()
        return store

    @classmethod
    def open(cls, directory: str | Path) -> RunStore:
        """Open an existing run; StoreError if ``directory`` is not a run directory."""
        directory = Path(directory)
        path = directory / DB_NAME
        if not directory.is_dir():
            raise StoreError(f"{directory}: no such run directory")
        if not path.is_file():
            raise StoreError(f"{directory}: not a run directory (no {DB_NAME} in it)")
        check_run_database(path)
        return cls(directory, _connect(path, create=False))

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> RunStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ meta

    @property
    def config_toml(self) -> str:
        return str(self.meta("config_toml"))

    def meta(self, key: str) -> str | None:
        row = self._db.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return None if row is None else str(row[0])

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
        """Insert and commit one finished individual; StoreError if its id or slot exists."""
        self._insert(
            "individuals", _INDIVIDUAL_COLUMNS, _individual_values(row),
            f"individual {row.id} (generation {row.generation}, slot {row.slot})",
        )

    def _insert(
        self, table: str, columns: Sequence[str], values: Sequence[Any], what: str
    ) -> None:
        """One row in its own committed transaction; StoreError naming ``what`` if it exists."""
        placeholders = ", ".join("?" for _ in columns)
        try:
            with self._db:
                self._db.execute(
                    f"INSERT INTO {table} ({', '.join(columns)}) VALUES ({placeholders})",
                    values,
                )
        except sqlite3.IntegrityError as error:
            raise StoreError(
                f"{self.directory}: {what} is already stored ({error})"
            ) from None

    def individuals(self) -> list[IndividualRow]:
        """All stored individuals, by id."""
        cursor = self._db.execute(
            f"SELECT {', '.join(_INDIVIDUAL_COLUMNS)} FROM individuals ORDER BY id"
        )
        return [_individual_from_values(values) for values in cursor]

    def individual(self, individual_id: int) -> IndividualRow:
        cursor = self._db.execute(
            f"SELECT {', '.join(_INDIVIDUAL_COLUMNS)} FROM individuals WHERE id = ?",
            (individual_id,),
        )
        values = cursor.fetchone()
        if values is None:
            raise StoreError(f"{self.directory}: no individual with id {individual_id}")
        return _individual_from_values(values)

    def stored_ids(self) -> set[int]:
        return {int(r[0]) for r in self._db.execute("SELECT id FROM individuals")}

    # ------------------------------------------------------------------ generations

    def add_generation(self, row: GenerationRow) -> None:
        """Insert and commit the statistics of one generation; StoreError if they exist."""
        values = (
            row.generation, row.births, row.evaluations, row.best, row.mean, row.median,
            row.diversity, row.best_id, json.dumps(list(row.population)), row.finished_at,
        )
        self._insert("generations", _GENERATION_COLUMNS, values, f"generation {row.generation}")

    def generations(self) -> list[GenerationRow]:
        cursor = self._db.execute(
            f"SELECT {', '.join(_GENERATION_COLUMNS)} FROM generations ORDER BY generation"
        )
        return [
            GenerationRow(
                generation=int(g), births=int(b), evaluations=int(e), best=float(best),
                mean=float(mean), median=float(median), diversity=float(d),
                best_id=int(best_id), population=tuple(json.loads(pop)),
                finished_at=float(at),
            )
            for g, b, e, best, mean, median, d, best_id, pop, at in cursor
        ]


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
        not p.name.startswith(f".{DB_NAME}.new") for p in directory.iterdir()
    ):
        raise StoreError(f"{directory}: not empty and not a run directory; choose another --run")


def is_run_directory(directory: str | Path) -> bool:
    return (Path(directory) / DB_NAME).is_file()


def check_run_database(path: Path) -> None:
    """StoreError unless ``path`` is a run database of this schema.

    Read only, and before any PRAGMA: a file that is not a run (another SQLite database, text)
    is refused without being changed.
    """
    try:
        connection = sqlite3.connect(_uri(path, "ro"), uri=True, timeout=30.0)
    except sqlite3.OperationalError as error:
        raise StoreError(f"{path}: cannot open the database ({error})") from None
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


def _fsync_directory(directory: Path) -> None:
    descriptor = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(descriptor)
    finally:
        os.close(descriptor)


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


def _individual_values(row: IndividualRow) -> tuple[Any, ...]:
    return (
        row.id, row.generation, row.slot, json.dumps(list(row.parents)), row.born_at,
        row.finished_at, row.body_genome, row.brain_genome, row.learned_brain, row.fitness,
        row.initial_fitness, row.evaluations, json.dumps(list(row.curve)), row.reason,
        row.wall_s, json.dumps(row.descriptors), json.dumps(row.terms),
    )


def _individual_from_values(values: Sequence[Any]) -> IndividualRow:
    record = dict(zip(_INDIVIDUAL_COLUMNS, values, strict=True))
    return IndividualRow(
        id=int(record["id"]),
        generation=int(record["generation"]),
        slot=int(record["slot"]),
        parents=tuple(int(p) for p in json.loads(record["parents"])),
        born_at=float(record["born_at"]),
        finished_at=float(record["finished_at"]),
        body_genome=str(record["body_genome"]),
        brain_genome=str(record["brain_genome"]),
        learned_brain=str(record["learned_brain"]),
        fitness=float(record["fitness"]),
        initial_fitness=float(record["initial_fitness"]),
        evaluations=int(record["evaluations"]),
        curve=tuple(float(v) for v in json.loads(record["curve"])),
        reason=str(record["reason"]),
        wall_s=float(record["wall_s"]),
        descriptors={k: float(v) for k, v in json.loads(record["descriptors"]).items()},
        terms={k: float(v) for k, v in json.loads(record["terms"]).items()},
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
    "CONFIG_NAME",
    "DB_NAME",
    "RRD_NAME",
    "SCHEMA_VERSION",
    "GenerationRow",
    "IndividualRow",
    "RunStore",
    "StoreError",
    "check_new_run_directory",
    "check_run_database",
    "is_run_directory",
    "open_run",
]
