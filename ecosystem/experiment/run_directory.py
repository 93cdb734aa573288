"""A run directory on disk: its files, the lock of its one writer, the checks before a new run.

Layout of an evolution run directory::

    RUN/config.toml     the effective experiment config (a copy; the database holds the original)
    RUN/run.sqlite      the database (WAL mode: RUN/run.sqlite-wal and -shm beside it)
    RUN/run.rrd         the run recording (written by ecosystem.runs.run_recording)
    RUN/run.lock        held (flock) by the one process writing the run

An arena run directory has the same shape under its own names
(:mod:`ecosystem.experiment.arena_store`). One process at a time may write a run: it holds a
:class:`RunLock`, an exclusive ``flock`` that the kernel drops when the process ends, even by
kill -9, so a lock is never stale, and a second writer is refused at once.
"""

from __future__ import annotations

import fcntl
import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from ecosystem.experiment.store_error import StoreError

DB_NAME = "run.sqlite"
CONFIG_NAME = "config.toml"
RRD_NAME = "run.rrd"
LOCK_NAME = "run.lock"
STAGING_NAME = f".{DB_NAME}.new"
"""The name a new run's database is built under before it is renamed to :data:`DB_NAME`."""
SIDE_FILES = (f"{DB_NAME}-wal", f"{DB_NAME}-shm", LOCK_NAME)
"""Files that opening a run may create beside the database; a refusal removes those it made."""


class RunLock:
    """The exclusive ``flock`` on a run's lock file, held by the process writing the run.

    The kernel releases it when the process ends, however it ends, so it is never stale; the
    file (holding the writer's pid, for the message) may stay behind harmlessly.
    """

    def __init__(self, path: Path, descriptor: int) -> None:
        self.path = path
        self._descriptor: int | None = descriptor

    @classmethod
    def acquire(cls, path: Path) -> RunLock:
        """The lock of lock file ``path`` (``RUN/run.lock``); StoreError naming the run
        directory at once if another process holds it."""
        directory = path.parent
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
    """On an error inside, remove the side files (:data:`SIDE_FILES`) that were not there
    before, so a refused run directory is left exactly as it was."""
    before = {name for name in SIDE_FILES if (directory / name).exists()}
    try:
        yield
    except BaseException:
        for name in SIDE_FILES:
            if name not in before:
                (directory / name).unlink(missing_ok=True)
        raise


def check_new_run_directory(directory: Path) -> None:
    """StoreError unless ``directory`` is absent or empty (a new run never mixes with files)."""
    if (directory / DB_NAME).exists():
        raise StoreError(
            f"{directory}: already holds a run "
            "(use --resume to continue it, or --run DIR for a new run)"
        )
    check_empty_directory(
        directory, "a run directory",
        kept=lambda name: name.startswith(STAGING_NAME) or name == LOCK_NAME,
    )


def check_empty_directory(directory: Path, what: str, *, kept: Callable[[str], bool]) -> None:
    """StoreError unless ``directory`` is absent or holds only files whose names are ``kept``
    (a lock, what a killed creation left): ``not empty and not WHAT``."""
    if directory.exists() and not directory.is_dir():
        raise StoreError(f"{directory}: exists and is not a directory")
    if directory.is_dir() and any(not kept(p.name) for p in directory.iterdir()):
        raise StoreError(f"{directory}: not empty and not {what}; choose another --run")


def write_atomically(path: Path, text: str) -> None:
    """(Re)write the text file ``path`` at once: whole, or as it was (``PATH.tmp`` renamed)."""
    temporary = path.with_name(path.name + ".tmp")
    temporary.write_text(text, encoding="utf-8")
    temporary.replace(path)


def fsync_path(path: Path) -> None:
    """Flush a file's or a directory's entries to the disk (a rename or a write then survives a
    power cut, not only a kill)."""
    descriptor = os.open(path, os.O_RDONLY)
    try:
        os.fsync(descriptor)
    finally:
        os.close(descriptor)


__all__ = [
    "CONFIG_NAME",
    "DB_NAME",
    "LOCK_NAME",
    "RRD_NAME",
    "SIDE_FILES",
    "STAGING_NAME",
    "RunLock",
    "check_empty_directory",
    "check_new_run_directory",
    "fsync_path",
    "left_as_found",
    "write_atomically",
]
