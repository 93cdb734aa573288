"""The SQLite database file of a run: created whole or not at all, opened for writing or reading.

A writer's connection uses SQLite's WAL journal with ``synchronous=FULL``: a process killed at
any moment leaves every committed transaction intact and nothing half-written. Transactions are
committed by ``with connection:``. Readers open the file read-only (immutable on read-only
storage, where SQLite cannot make the WAL's shared-memory file).
"""

from __future__ import annotations

import sqlite3
from collections.abc import Sequence
from pathlib import Path

from ecosystem.experiment.run_directory import fsync_path
from ecosystem.experiment.store_error import StoreError


def create_database(
    path: Path, staging: Path, schema: str, meta: Sequence[tuple[str, str]]
) -> None:
    """A new database at ``path`` holding ``schema`` and the ``meta`` (key, value) rows.

    It is built at ``staging`` (what an earlier, killed creation left there is removed first)
    and renamed into place, the rename flushed to the disk: a kill at any moment leaves either
    no database or a complete one.
    """
    for leftover in staging.parent.glob(f"{staging.name}*"):
        leftover.unlink()
    connection = connect_for_writing(staging)
    with connection:
        connection.executescript(schema)
        connection.executemany("INSERT INTO meta (key, value) VALUES (?, ?)", meta)
    connection.close()  # checkpoints and removes the WAL: the file is complete
    staging.replace(path)  # atomic: the database exists whole or not at all
    fsync_path(path.parent)  # the rename itself survives a power cut, not only a kill


def connect_for_writing(path: Path, *, create: bool = True) -> sqlite3.Connection:
    """A connection that writes ``path`` (made if ``create``) in WAL mode with
    ``synchronous=FULL``; StoreError if it cannot be opened or the storage has no WAL."""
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


def connect_for_reading(path: Path) -> sqlite3.Connection:
    """A connection for reading: a normal one where the storage is writable (its close tidies
    the WAL files away, as a writer's does), else a read-only one."""
    try:
        return connect_for_writing(path, create=False)
    except (StoreError, sqlite3.OperationalError):
        return connect_read_only(path)


def connect_read_only(path: Path) -> sqlite3.Connection:
    """A read-only connection; on read-only storage, where SQLite cannot make the WAL's shared
    memory file, one that treats the file as immutable."""
    connection = sqlite3.connect(_uri(path, "ro"), uri=True, timeout=30.0)
    try:
        connection.execute("SELECT count(*) FROM sqlite_master").fetchone()
        return connection
    except sqlite3.OperationalError:
        connection.close()
    except sqlite3.DatabaseError:  # not a database at all
        connection.close()
        raise
    try:
        return sqlite3.connect(_uri(path, "ro") + "&immutable=1", uri=True, timeout=30.0)
    except sqlite3.OperationalError as error:
        raise StoreError(f"{path}: cannot open the database ({error})") from None


def _uri(path: Path, mode: str) -> str:
    """An SQLite URI for ``path`` (percent-encoded, so any file name works)."""
    return f"{path.resolve().as_uri()}?mode={mode}"


__all__ = ["connect_for_reading", "connect_for_writing", "connect_read_only", "create_database"]
