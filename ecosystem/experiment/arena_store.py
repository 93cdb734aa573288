"""Crash-safe storage of an arena run: every individual, every event, the census, checkpoints.

Layout of an arena run directory::

    RUN/arena.toml      the effective arena config (a copy; the database holds the original)
    RUN/arena.sqlite    the database (WAL journal)
    RUN/arena.lock      held (flock) by the one process writing the run
    RUN/arena.rrd       the recording (arena-resume-N.rrd for the parts after each resume)

Tables:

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

import fcntl
import json
import os
import sqlite3
import time
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

from ecosystem.experiment.store import DB_NAME as EVOLUTION_DB_NAME
from ecosystem.experiment.store import StoreError

SCHEMA_VERSION = 1
DB_NAME = "arena.sqlite"
CONFIG_NAME = "arena.toml"
LOCK_NAME = "arena.lock"
KEPT_CHECKPOINTS = 2


@dataclass(frozen=True, kw_only=True)
class ArenaIndividual:
    """One robot's record. Times are simulated seconds since the run began; ``died_s`` and
    ``cause`` are None while it lives. ``fitness`` is its current fitness (cm/s; see
    :mod:`ecosystem.life.arena`); ``infancy_fitness`` the best window of its infancy."""

    id: int
    parents: tuple[int, ...]
    origin: str
    born_s: float
    died_s: float | None
    cause: str | None
    body_genome: str
    brain_genome: str
    learned_brain: str
    fitness: float
    infancy_fitness: float
    windows: int
    curve: tuple[float, ...]
    descriptors: dict[str, float]


@dataclass(frozen=True, kw_only=True)
class ArenaEvent:
    """Something that happened at ``time_s``: ``kind`` is one of :data:`EVENT_KINDS`;
    ``subject`` the robot it happened to (the child for a birth), ``others`` the robots
    involved (the parents of a birth or mating)."""

    seq: int
    time_s: float
    kind: str
    subject: int | None
    others: tuple[int, ...]
    detail: dict[str, Any]


EVENT_KINDS = ("birth", "mature", "mating", "miscarriage", "death", "reseed")


@dataclass(frozen=True, kw_only=True)
class CensusRow:
    """The population at ``time_s``: size, adults, births and deaths so far, fitness of the
    adults (cm/s; NaN without adults)."""

    time_s: float
    population: int
    adults: int
    births: int
    deaths: int
    median_fitness: float
    best_fitness: float


_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS individuals (
    id INTEGER PRIMARY KEY, parents TEXT NOT NULL, origin TEXT NOT NULL, born_s REAL NOT NULL,
    died_s REAL, cause TEXT, body_genome TEXT NOT NULL, brain_genome TEXT NOT NULL,
    learned_brain TEXT NOT NULL, fitness REAL NOT NULL, infancy_fitness REAL NOT NULL,
    windows INTEGER NOT NULL, curve TEXT NOT NULL, descriptors TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS events (
    seq INTEGER PRIMARY KEY, time_s REAL NOT NULL, kind TEXT NOT NULL, subject INTEGER,
    others TEXT NOT NULL, detail TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS census (
    time_s REAL PRIMARY KEY, population INTEGER NOT NULL, adults INTEGER NOT NULL,
    births INTEGER NOT NULL, deaths INTEGER NOT NULL, median_fitness REAL,
    best_fitness REAL);
CREATE TABLE IF NOT EXISTS checkpoints (
    time_s REAL PRIMARY KEY, next_seq INTEGER NOT NULL, state BLOB NOT NULL);
"""

_INDIVIDUAL_COLUMNS = tuple(field.name for field in fields(ArenaIndividual))
_JSON_FIELDS = frozenset({"parents", "curve", "descriptors", "others", "detail"})


class ArenaStore:
    """The database of one arena run directory; one writer at a time (see :meth:`create`)."""

    def __init__(self, directory: Path, connection: sqlite3.Connection, lock: int | None):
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
        if path.exists() and not path.is_dir():
            raise StoreError(f"{path}: exists and is not a directory")
        if path.is_dir() and any(p.name not in (LOCK_NAME, DB_NAME + ".new")
                                 for p in path.iterdir()):
            raise StoreError(f"{path}: not empty and not an arena run; choose another --run")
        try:
            path.mkdir(parents=True, exist_ok=True)
            _write_new_database(path / DB_NAME, config_toml)
        except OSError as error:
            raise StoreError(
                f"{path}: cannot create the arena run ({error.strerror})"
            ) from None
        store = cls._open(path, write=True)
        _write_atomically(path / CONFIG_NAME, config_toml)
        return store

    @classmethod
    def open(cls, directory: str | Path, *, write: bool = False) -> ArenaStore:
        """Open an existing arena run (``write``: take the run's lock, for resuming)."""
        path = Path(directory)
        if not (path / DB_NAME).is_file():
            raise StoreError(f"{path}: no arena run here (no {DB_NAME})")
        store = cls._open(path, write=write)
        try:
            kind = store.meta().get("kind")
        except sqlite3.DatabaseError as error:
            store.close()
            raise StoreError(f"{path / DB_NAME}: damaged database ({error})") from None
        if kind != "arena":
            store.close()
            raise StoreError(f"{path}: not an arena run (kind {kind!r})")
        return store

    @classmethod
    def _open(cls, path: Path, *, write: bool) -> ArenaStore:
        lock = _take_lock(path) if write else None
        try:
            if write:
                connection = sqlite3.connect(path / DB_NAME, isolation_level=None)
                connection.execute("PRAGMA journal_mode=WAL")
                connection.execute("PRAGMA synchronous=FULL")
            else:
                uri = f"{(path / DB_NAME).resolve().as_uri()}?mode=ro"
                connection = sqlite3.connect(uri, uri=True, isolation_level=None)
            connection.isolation_level = "DEFERRED"  # transactions committed by `with`
        except sqlite3.Error as error:
            if lock is not None:
                os.close(lock)
            raise StoreError(f"{path / DB_NAME}: cannot open ({error})") from None
        return cls(path, connection, lock)

    def close(self) -> None:
        self._db.close()
        if self._lock is not None:
            os.close(self._lock)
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
            self._db.execute("INSERT INTO events VALUES (?, ?, ?, ?, ?, ?)", _values(event))
            for row in individuals:
                self._db.execute(
                    f"INSERT OR REPLACE INTO individuals VALUES "
                    f"({', '.join('?' * len(_INDIVIDUAL_COLUMNS))})", _values(row),
                )
        return True

    def write_individual(self, row: ArenaIndividual) -> None:
        """Store ``row`` alone (the final state of the robots alive when the run ends)."""
        with self._db:
            self._db.execute(
                f"INSERT OR REPLACE INTO individuals VALUES "
                f"({', '.join('?' * len(_INDIVIDUAL_COLUMNS))})", _values(row),
            )

    def write_census(self, row: CensusRow) -> None:
        with self._db:
            self._db.execute("INSERT OR REPLACE INTO census VALUES (?, ?, ?, ?, ?, ?, ?)",
                             _values(row))

    def save_checkpoint(self, time_s: float, next_seq: int, state: bytes) -> None:
        """Store a checkpoint and drop all but the newest :data:`KEPT_CHECKPOINTS`."""
        with self._db:
            self._db.execute("INSERT OR REPLACE INTO checkpoints VALUES (?, ?, ?)",
                             (time_s, next_seq, state))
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
        row = self._db.execute(
            "SELECT time_s, next_seq, state FROM checkpoints ORDER BY time_s DESC LIMIT 1"
        ).fetchone()
        return None if row is None else (float(row[0]), int(row[1]), bytes(row[2]))

    def individuals(self) -> list[ArenaIndividual]:
        rows = self._db.execute(
            f"SELECT {', '.join(_INDIVIDUAL_COLUMNS)} FROM individuals ORDER BY id"
        ).fetchall()
        return [_row(ArenaIndividual, row) for row in rows]

    def events(self) -> list[ArenaEvent]:
        rows = self._db.execute(
            "SELECT seq, time_s, kind, subject, others, detail FROM events ORDER BY seq"
        ).fetchall()
        return [_row(ArenaEvent, row) for row in rows]

    def census(self) -> list[CensusRow]:
        rows = self._db.execute("SELECT * FROM census ORDER BY time_s").fetchall()
        return [_row(CensusRow, row) for row in rows]

    def count_events(self) -> int:
        return int(self._db.execute("SELECT COUNT(*) FROM events").fetchone()[0])


def is_arena_run(directory: str | Path) -> bool:
    """True if ``directory`` holds an arena run database."""
    return (Path(directory) / DB_NAME).is_file()


def _write_new_database(path: Path, config_toml: str) -> None:
    """The schema and meta rows in a new database at ``path``, made under a temporary name."""
    temporary = path.with_name(path.name + ".new")
    temporary.unlink(missing_ok=True)
    connection = sqlite3.connect(temporary)
    try:
        with connection:
            connection.executescript(_SCHEMA)
            connection.executemany("INSERT INTO meta VALUES (?, ?)", [
                ("kind", "arena"), ("schema", str(SCHEMA_VERSION)),
                ("config_toml", config_toml), ("created_at", repr(time.time())),
            ])
    finally:
        connection.close()
    os.replace(temporary, path)


def _take_lock(path: Path) -> int:
    """An exclusive flock on RUN/arena.lock (released when the process dies, so a kill -9
    leaves no stale lock); StoreError at once if another process holds it."""
    fd = os.open(path / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        raise StoreError(f"{path}: another process is writing this run") from None
    return fd


def _values(row: Any) -> tuple[Any, ...]:
    return tuple(json.dumps(v) if k in _JSON_FIELDS else v for k, v in asdict(row).items())


def _row(cls: type, values: tuple[Any, ...]) -> Any:
    names = tuple(field.name for field in fields(cls))
    data: dict[str, Any] = {}
    for name, value in zip(names, values, strict=True):
        if name in _JSON_FIELDS:
            value = json.loads(value)
            value = tuple(value) if isinstance(value, list) else value
        data[name] = value
    if cls is CensusRow:
        for key in ("median_fitness", "best_fitness"):
            data[key] = float("nan") if data[key] is None else float(data[key])
    return cls(**data)


def _write_atomically(path: Path, text: str) -> None:
    temporary = path.with_name(path.name + ".tmp")
    temporary.write_text(text, encoding="utf-8")
    os.replace(temporary, path)


__all__ = [
    "CONFIG_NAME",
    "DB_NAME",
    "EVENT_KINDS",
    "ArenaEvent",
    "ArenaIndividual",
    "ArenaStore",
    "CensusRow",
    "is_arena_run",
]
