"""Executors: the local pool and Dask give the same ordered results; a dead worker is retried."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import numpy as np
import pytest

from ecosystem.runs.executors import (
    ExecutorError,
    RetryingProcessPool,
    make_executor,
    safe_start_method,
)


def seeded_draw(seed: int) -> float:
    """A deterministic task: the same seed gives the same number in any process."""
    return float(np.random.default_rng(seed).normal())


def die_once(marker: str, value: int) -> int:
    """Kill the worker process the first time it runs (marker file absent), then return value."""
    path = Path(marker)
    if not path.exists():
        path.write_text("died", encoding="utf-8")
        os.kill(os.getpid(), signal.SIGKILL)
    return value * 10


def always_die(value: int) -> int:
    os.kill(os.getpid(), signal.SIGKILL)
    return value


def raise_value_error(value: int) -> int:
    raise ValueError(f"bad value {value}")


SEEDS = list(range(8))


def test_start_method_is_never_plain_fork() -> None:
    assert safe_start_method() in {"forkserver", "spawn"}


def test_local_pool_results_are_ordered_and_independent_of_workers() -> None:
    expected = [seeded_draw(s) for s in SEEDS]
    with make_executor("local", workers=1) as one, make_executor("local", workers=2) as two:
        assert list(one.map(seeded_draw, SEEDS)) == expected
        assert list(two.map(seeded_draw, SEEDS)) == expected


def test_dask_local_cluster_matches_local_pool() -> None:
    with make_executor("local", workers=2) as local:
        local_results = list(local.map(seeded_draw, SEEDS))
    with make_executor("dask", workers=2) as dask_executor:
        futures = [dask_executor.submit(seeded_draw, s) for s in SEEDS]
        dask_results = [f.result(timeout=60) for f in futures]
    assert dask_results == local_results


def test_killed_worker_task_is_retried(tmp_path: Path) -> None:
    marker = tmp_path / "died-once"
    with RetryingProcessPool(2) as pool:
        futures = [pool.submit(seeded_draw, s) for s in SEEDS[:3]]
        dying = pool.submit(die_once, str(marker), 7)
        futures += [pool.submit(seeded_draw, s) for s in SEEDS[3:]]
        assert dying.result(timeout=60) == 70
        assert [f.result(timeout=60) for f in futures] == [seeded_draw(s) for s in SEEDS]
        assert pool.pool_generation >= 1, "the broken pool should have been rebuilt"
    assert marker.read_text(encoding="utf-8") == "died"


def test_task_that_always_kills_its_worker_fails_after_the_retries() -> None:
    with RetryingProcessPool(1, retries=1) as pool:
        future = pool.submit(always_die, 1)
        with pytest.raises(Exception, match=r"worker processes died \d+ times"):
            future.result(timeout=60)
        assert pool.submit(seeded_draw, 3).result(timeout=60) == seeded_draw(3)
        assert pool.pool_generation == 2  # the first death and the one retry each broke a pool


def test_task_errors_are_not_retried() -> None:
    with make_executor("local", workers=1) as pool:
        with pytest.raises(ValueError, match="bad value 5"):
            pool.submit(raise_value_error, 5).result(timeout=60)
        assert isinstance(pool, RetryingProcessPool)
        assert pool.pool_generation == 0


@pytest.mark.parametrize(
    ("kind", "options", "message"),
    [
        ("threads", {}, "unknown executor 'threads'"),
        ("local", {"workers": 0}, "workers must be at least 1"),
        ("local", {"scheduler": "tcp://localhost:8786"}, "needs --executor dask"),
        ("dask", {"scheduler": "tcp://localhost:8786", "workers": 2}, "not both"),
    ],
)
def test_bad_executor_requests_are_rejected(kind: str, options: dict, message: str) -> None:
    with pytest.raises(ExecutorError, match=message):
        make_executor(kind, **options)


def test_submit_after_shutdown_is_refused() -> None:
    pool = make_executor("local", workers=1)
    pool.shutdown()
    with pytest.raises(RuntimeError, match="after shutdown"):
        pool.submit(seeded_draw, 1)


def blas_threads() -> list[int]:
    """The thread count of every BLAS loaded in this process."""
    from threadpoolctl import threadpool_info

    return [int(info["num_threads"]) for info in threadpool_info()
            if info.get("user_api") == "blas"]


def loaded_modules(names: list[str]) -> list[bool]:
    import sys

    return [name in sys.modules for name in names]


def test_local_workers_start_together_with_one_blas_thread_and_their_imports_done() -> None:
    from ecosystem.runs.worker_start import WORKER_MODULES

    with RetryingProcessPool(2) as pool:
        assert not pool.started  # no work, no processes
        threads = pool.submit(blas_threads).result(timeout=120)
        assert pool.started
        modules = pool.submit(loaded_modules, [*WORKER_MODULES, "pybullet"]).result(timeout=60)
    assert threads and set(threads) == {1}
    assert all(modules)


FORK_SERVER_SCRIPT = """
import os, sys
from ecosystem.runs.executors import RetryingProcessPool
from ecosystem.runs.worker_start import start_fork_server_early

if sys.argv[1] == "early":  # as tol does
    start_fork_server_early()
with RetryingProcessPool(1) as pool:
    server = pool.submit(os.getppid).result(timeout=120)  # a worker's parent: the fork server
    with open(f"/proc/{server}/maps", encoding="utf-8") as maps:
        libraries = maps.read()
print("pybullet" in libraries, "numpy" in libraries)
"""


def fork_server_libraries(how: str) -> list[str]:
    """Whether the fork server of a pool's worker maps pybullet and numpy (``how``: ``early``,
    as ``tol`` starts it, or as a library's pool leaves it)."""
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", FORK_SERVER_SCRIPT, how], capture_output=True,
                          text=True, timeout=300, check=True)
    return done.stdout.split()


@pytest.mark.skipif(safe_start_method() != "forkserver" or not Path("/proc/self/maps").exists(),
                    reason="a Linux fork server")
def test_tols_fork_server_has_imported_the_workers_modules_before_it_forks_them() -> None:
    assert fork_server_libraries("early") == ["True", "True"]


@pytest.mark.skipif(safe_start_method() != "forkserver" or not Path("/proc/self/maps").exists(),
                    reason="a Linux fork server")
def test_a_library_pool_leaves_the_callers_fork_server_as_it_is() -> None:
    assert fork_server_libraries("library") == ["False", "False"]


WORKER_IMPORTS_SCRIPT = """
import gc, os, sys
from ecosystem.runs.worker_start import import_worker_modules
import_worker_modules()
from threadpoolctl import threadpool_info
print(os.environ.get("OPENBLAS_NUM_THREADS"),
      sorted({i["num_threads"] for i in threadpool_info() if i.get("user_api") == "blas"}),
      "frozen" if gc.get_freeze_count() > 50_000 else "not frozen")
"""


def test_the_worker_imports_load_numpy_with_one_blas_thread_and_leave_the_environment() -> None:
    """... and freeze the modules' objects out of the collector (the fork server's children
    inherit them frozen)."""
    import subprocess
    import sys

    environment = {k: v for k, v in os.environ.items() if not k.endswith("_NUM_THREADS")}
    done = subprocess.run([sys.executable, "-c", WORKER_IMPORTS_SCRIPT], capture_output=True,
                          text=True, timeout=300, check=True, env=environment)
    assert done.stdout.strip().split(" ", 2) == ["None", "[1]", "frozen"]


def test_dask_workers_have_one_blas_thread() -> None:
    with make_executor("dask", workers=1) as executor:
        threads = executor.submit(blas_threads).result(timeout=120)
    assert threads and set(threads) == {1}


def test_the_command_process_runs_with_one_blas_thread_inside_open_executor() -> None:
    from ecosystem.runs.executors import open_executor

    before = blas_threads()
    with open_executor("local", workers=1) as executor:
        assert executor is None
        assert set(blas_threads()) == {1}
    assert blas_threads() == before


def test_main_script_hidden_hides_a_script_and_puts_it_back() -> None:
    import sys
    import types

    from ecosystem.runs.worker_start import main_script_hidden

    script = types.ModuleType("__main__")
    script.__file__ = "/somewhere/script.py"
    original = sys.modules["__main__"]
    sys.modules["__main__"] = script
    try:
        with main_script_hidden():
            assert getattr(sys.modules["__main__"], "__file__", None) is None
        assert sys.modules["__main__"] is script
    finally:
        sys.modules["__main__"] = original


def test_a_guarded_script_runs_its_own_function_on_the_pool(tmp_path) -> None:
    import os
    import subprocess
    import sys
    from pathlib import Path

    script = tmp_path / "squares.py"
    script.write_text(
        "from ecosystem.runs.executors import make_executor\n\n"
        "def square(x):\n    return x * x\n\n"
        "if __name__ == '__main__':\n"
        "    with make_executor('local', workers=2) as executor:\n"
        "        print(sum(executor.map(square, range(5))))\n"
    )
    root = Path(__file__).resolve().parents[3]
    env = {**os.environ, "PYTHONPATH": f"{root}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          env=env, timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "30"
