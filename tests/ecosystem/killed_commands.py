"""A ``tol`` command killed (SIGKILL, with its worker processes) at a chosen moment, and the
rows its run stores counted meanwhile: the end-to-end tests of resuming after a kill."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def stored_rows(database: Path, table: str) -> int:
    """How many rows ``table`` of the SQLite file ``database`` holds now (0 while the file or
    the table does not exist yet, or a writer holds it)."""
    if not database.exists():
        return 0
    try:
        connection = sqlite3.connect(f"file:{database}?mode=ro", uri=True, timeout=1.0)
        try:
            return int(connection.execute(f"SELECT COUNT(*) FROM {table}").fetchone()[0])
        finally:
            connection.close()
    except sqlite3.OperationalError:
        return 0


def kill_when(arguments: list[str], reached: Callable[[], bool], *, poll_s: float = 0.01,
              timeout_s: float = 120.0) -> None:
    """Run ``tol arguments`` and kill it, with its process group, as soon as ``reached()``
    (checked every ``poll_s``); AssertionError if it ends first."""
    command = [sys.executable, "-m", "ecosystem.cli.main", *arguments]
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + timeout_s
    try:
        while not reached() and time.monotonic() < deadline:
            assert process.poll() is None, f"tol {arguments[0]} ended before it could be killed"
            time.sleep(poll_s)
    finally:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
