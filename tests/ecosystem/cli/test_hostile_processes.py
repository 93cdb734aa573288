"""Hostile process deaths: the forkserver and pool workers killed (SIGKILL) at random moments
never hang a run, and what it computes is the same as without the kills; a second writer of an
evolve run is refused at once, and a killed writer leaves no stale lock."""

from __future__ import annotations

import contextlib
import multiprocessing.forkserver
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from ecosystem.experiment.run_directory import LOCK_NAME, RunLock
from ecosystem.experiment.store import RunStore
from ecosystem.experiment.store_error import StoreError
from ecosystem.runs.executors import RetryingProcessPool

pytestmark = pytest.mark.skipif(sys.platform != "linux", reason="Linux process model")


def slow_square(x: int) -> int:
    """A deterministic task that takes long enough to be killed in the middle."""
    time.sleep(0.02)
    return x * x


def _helper_pids(pool: RetryingProcessPool) -> list[int]:
    """The pool's worker processes and the forkserver they were forked from."""
    pids = list(getattr(pool._pool, "_processes", None) or {})
    forkserver = getattr(multiprocessing.forkserver._forkserver, "_forkserver_pid", None)
    return [*pids, *([forkserver] if forkserver else [])]


KILLS = 10


def _killer(pool: RetryingProcessPool, rng: np.random.Generator, stop: threading.Event) -> None:
    """Kill one random helper process every 0.1-0.5 s, :data:`KILLS` times or until ``stop``."""
    for _ in range(KILLS):
        if stop.wait(float(rng.uniform(0.1, 0.5))):
            return
        if pids := _helper_pids(pool):
            with contextlib.suppress(ProcessLookupError):
                os.kill(int(rng.choice(pids)), signal.SIGKILL)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_kills_of_forkserver_and_workers_change_nothing_and_never_hang(seed: int) -> None:
    pool = RetryingProcessPool(2, retries=KILLS + 1)
    stop = threading.Event()
    killer = threading.Thread(target=_killer, args=(pool, np.random.default_rng(seed), stop))
    started = time.monotonic()
    try:
        killer.start()
        futures = [pool.submit(slow_square, x) for x in range(60)]
        results = [f.result(timeout=60) for f in futures]
    finally:
        stop.set()
        killer.join()
        pool.shutdown()
    assert results == [x * x for x in range(60)]
    assert time.monotonic() - started < 60


def test_killing_the_forkserver_alone_rebuilds_the_pool() -> None:
    with RetryingProcessPool(2) as pool:
        assert pool.submit(slow_square, 3).result(timeout=30) == 9
        forkserver = multiprocessing.forkserver._forkserver._forkserver_pid
        assert forkserver is not None
        os.kill(forkserver, signal.SIGKILL)
        assert [pool.submit(slow_square, x).result(timeout=30) for x in range(4)] == [0, 1, 4, 9]


# ----------------------------------------------------------------------------- one writer

HOLD = """
import sys, time
from pathlib import Path
from ecosystem.experiment.store import RunStore
store = RunStore.open(Path(sys.argv[1]), writer=True)
print("locked", flush=True)
time.sleep(60)
"""


def _new_run(directory: Path) -> Path:
    from ecosystem.experiment.config import EvolveConfig, config_to_toml

    RunStore.create(directory, config_toml=config_to_toml(EvolveConfig())).close()
    return directory


def test_a_second_writer_is_refused_at_once_and_a_killed_writer_leaves_no_stale_lock(
    tmp_path: Path,
) -> None:
    run = _new_run(tmp_path / "run")
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(run)], stdout=subprocess.PIPE,
                              text=True)
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "locked"
        started = time.monotonic()
        with pytest.raises(StoreError, match=f"pid {holder.pid}"):
            RunStore.open(run, writer=True)
        assert time.monotonic() - started < 2.0
        with RunStore.open(run) as reader:  # readers are never refused
            assert reader.individuals() == []
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    assert (run / LOCK_NAME).exists()  # the file stays; the kernel dropped the lock
    RunStore.open(run, writer=True).close()


def test_the_cli_refuses_a_second_evolve_writer_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from ecosystem.cli.main import main

    run = _new_run(tmp_path / "run")
    lock = RunLock.acquire(run / LOCK_NAME)  # this process writes: a resume is a second writer
    try:
        assert main(["evolve", "--run", str(run), "--resume"]) == 2
    finally:
        lock.release()
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "is writing this run" in err[0]
