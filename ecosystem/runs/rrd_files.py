"""Growing a ``.rrd`` file that stays valid at every moment.

A Rerun file is valid (``rerun rrd verify``) only with its footer, which a stream writes when it
closes; two files cannot simply be concatenated. So a recording grows by segments: each segment
is a closed file of its own (:func:`segment_path`), which :func:`merge_files` merges with the
recording so far (``rerun rrd merge``, which also compacts the chunks) into the next version
(:func:`next_path`) that then replaces the recording in one rename
(:mod:`ecosystem.runs.run_recording` keeps the account that makes this safe against kills).
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

from ecosystem.experiment.run_directory import fsync_path
from genome.errors import TolError

MERGE_TIMEOUT_S = 3600.0


class RecordingFileError(TolError):
    """The rerun command line could not merge or verify a recording."""


def rerun_command(*args: str) -> list[str]:
    """The rerun command line of the installed rerun-sdk: its bundled binary (``python -m rerun``
    would first import the SDK, seconds on a loaded machine, for a merge that takes a fraction of
    one)."""
    spec = importlib.util.find_spec("rerun_cli")
    if spec is not None and spec.origin is not None:
        binary = Path(spec.origin).parent / "rerun"
        if binary.is_file():
            return [str(binary), *args]
    return [sys.executable, "-m", "rerun", *args]


def merge_files(inputs: list[Path], output: Path) -> None:
    """Write the merge of ``inputs`` to ``output`` (fsynced); RecordingFileError on failure."""
    result = subprocess.run(
        rerun_command("rrd", "merge", *map(str, inputs), "-o", str(output)),
        capture_output=True, text=True, timeout=MERGE_TIMEOUT_S, check=False,
        env={**os.environ, "RUST_LOG": "error"},
    )
    if result.returncode != 0:
        output.unlink(missing_ok=True)
        last = (result.stderr.strip().splitlines() or ["no output"])[-1]
        raise RecordingFileError(f"{output}: rerun rrd merge failed: {last}")
    fsync_path(output)


def next_path(recording: Path) -> Path:
    """Where the next version of ``recording`` is built before it replaces it."""
    return recording.with_name(f".{recording.name}.next")


def segment_path(recording: Path) -> Path:
    """Where a new segment of ``recording`` is written."""
    return recording.with_name(f".{recording.name}.segment")


def remove_leftovers(recording: Path) -> None:
    """Remove what a killed append left beside ``recording`` (never the recording itself)."""
    next_path(recording).unlink(missing_ok=True)
    segment_path(recording).unlink(missing_ok=True)


def verify(path: Path) -> str | None:
    """None if ``rerun rrd verify`` accepts ``path``, else its last line of error."""
    result = subprocess.run(rerun_command("rrd", "verify", str(path)), capture_output=True,
                            text=True, timeout=600, check=False,
                            env={**os.environ, "RUST_LOG": "error"})
    if result.returncode == 0:
        return None
    return (result.stderr.strip().splitlines() or ["verification failed"])[-1]


__all__ = [
    "RecordingFileError",
    "merge_files",
    "next_path",
    "remove_leftovers",
    "rerun_command",
    "segment_path",
    "verify",
]
