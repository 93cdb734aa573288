"""How worker processes start: one BLAS thread each, the heavy imports done once, no script re-run.

What every worker process of a run gets, whatever starts it (the local pool of
:mod:`ecosystem.runs.executors`, or Dask's ``LocalCluster``):

* **One BLAS thread.** A world is one core's work. The brains' small matrix products gain nothing
  from BLAS threads, and OpenBLAS threads that wake and spin take the core another worker needs
  (an episode then burns more CPU than wall time). :func:`initialize_worker` has numpy load with
  :data:`BLAS_THREAD_VARIABLES` at 1 and limits every loaded BLAS to one thread with
  ``threadpoolctl``; :func:`single_blas_thread` does the same, for the duration of a block, in
  the process that runs evaluations itself or drives the learners. (Dask's nanny sets the same
  variables in the workers it starts.)
* **Imports once.** A local pool's worker has :data:`WORKER_MODULES` (numpy, scipy, PyBullet,
  the simulator, the life of an individual) loaded before its first task, so no task pays for
  them; the pool keeps its processes for the whole run. ``tol`` starts the pool's fork server as
  soon as its arguments are parsed (:func:`start_fork_server_early`), and the server imports
  them once (:func:`import_worker_modules`) beside the command's own start-up: the workers
  forked from it later have them loaded. Elsewhere (a pool made by a script or a notebook, whose
  fork server is left as the caller has it) :func:`initialize_worker` imports them.
* **Imported with one BLAS thread, out of the collector's way.** While
  :func:`import_worker_modules` imports, the :data:`BLAS_THREAD_VARIABLES` are 1, so numpy's and
  scipy's BLAS load with one thread (the variables are restored after), and Ctrl-C is ignored:
  the interrupt is the command's to handle, and a fork server that dies of it mid-import would
  print a traceback. After the imports every object alive is frozen out of the cyclic garbage
  collector (``gc.freeze``): the workers forked from the server inherit the modules without
  their collector ever traversing them (nor writing to their shared pages), and the server's own
  exit, which the command's output waits for (the server holds its stdout and stderr), skips
  the final collections of those objects (``benchmarks/bench_startup.py`` measures it).
* **Memory kept for the next world.** :func:`initialize_worker` sets the worker's allocator to
  keep what PyBullet frees (:mod:`ecosystem.sim.allocator`).
* **No re-run of the user's script.** The ``spawn`` and ``forkserver`` start methods import the
  parent's ``__main__`` file in every new process, so a script that calls the library at its top
  level, without an ``if __name__ == "__main__":`` guard, would run again in each worker (and
  multiprocessing kills such workers: ``BrokenProcessPool``). :func:`main_script_hidden` hides
  the script while processes start, so workers never import it. A pool whose first task is a
  function of the script itself (a script with its guard, as multiprocessing requires) starts
  its workers with the script, which they need to find that function.
"""

from __future__ import annotations

import functools
import gc
import importlib
import multiprocessing
import os
import signal
import sys
import threading
import types
from collections.abc import Iterator
from contextlib import contextmanager

from threadpoolctl import threadpool_limits

from ecosystem.runs.lean_cma import keep_cma_import_lean

BLAS_THREAD_VARIABLES: tuple[str, ...] = (
    "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
)
"""The environment variables that BLAS libraries read, when they load, for their thread count."""

WORKER_MODULES: tuple[str, ...] = (
    "numpy", "scipy.linalg", "ecosystem.sim.world", "ecosystem.life.evaluation",
    "ecosystem.life.individual",
)
"""What a worker needs for any task, besides PyBullet (imported without its banner)."""

FORKSERVER_PRELOAD: tuple[str, ...] = ("ecosystem.runs.worker_start",)
"""What ``tol``'s fork server imports once, for all the workers it forks: this module, which
then runs :func:`import_worker_modules` (the server's environment has
:data:`FORK_SERVER_VARIABLE`)."""

FORK_SERVER_VARIABLE = "TOL_WORKER_FORK_SERVER"
"""Set (to ``1``) in the environment of the fork server that :func:`start_fork_server_early`
starts, and only there: importing this module there imports the workers' modules."""

_HIDING = threading.Lock()
"""Serializes :func:`main_script_hidden` between the threads of one process."""


@functools.cache
def import_worker_modules() -> None:
    """Import :data:`WORKER_MODULES` and PyBullet with one BLAS thread and Ctrl-C ignored (and
    ``cma`` kept lean when it is imported: :mod:`ecosystem.runs.lean_cma`), then
    freeze every object alive out of the cyclic collector (module doc); once per process (a
    worker forked from a server that did it has nothing left to do)."""
    keep_cma_import_lean()
    with _interrupts_ignored(), _one_blas_thread_environment():
        for module in WORKER_MODULES:
            importlib.import_module(module)
        from ecosystem.sim.pybullet_quiet import import_pybullet

        import_pybullet()
    gc.freeze()


@contextmanager
def _one_blas_thread_environment() -> Iterator[None]:
    saved = {name: os.environ.get(name) for name in BLAS_THREAD_VARIABLES}
    os.environ.update(dict.fromkeys(BLAS_THREAD_VARIABLES, "1"))
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


@contextmanager
def _interrupts_ignored() -> Iterator[None]:
    if threading.current_thread() is not threading.main_thread():
        yield  # only the main thread may set signal handlers
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def initialize_worker() -> None:
    """The initializer of a worker process: :data:`WORKER_MODULES` imported (nothing left to
    import in a worker forked from ``tol``'s fork server), one BLAS thread, freed memory kept."""
    from ecosystem.sim.allocator import keep_freed_memory

    import_worker_modules()
    threadpool_limits(limits=1)  # whatever loaded before the variables were set
    keep_freed_memory()


def worker_ready() -> int:
    """A no-op task: returns the worker's pid once the worker has started and initialized."""
    return os.getpid()


def start_fork_server_early() -> bool:
    """Start the fork server that local pools use now, before any pool is made, with
    :data:`FORKSERVER_PRELOAD`, where the platform has the ``forkserver`` method; whether it did.

    For ``tol``'s own process, when its command will most likely make a pool: the server imports
    the workers' modules in the background while the command starts, and the workers forked
    from it start at once. The fork server is one per process and its preload is a setting of
    the process, so a library never calls this in a caller's process. A fork server running
    already is left as it is.
    """
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return False
    from multiprocessing import forkserver

    multiprocessing.get_context("forkserver").set_forkserver_preload(list(FORKSERVER_PRELOAD))
    os.environ[FORK_SERVER_VARIABLE] = "1"
    try:
        forkserver.ensure_running()
    finally:
        del os.environ[FORK_SERVER_VARIABLE]
    return True


@contextmanager
def single_blas_thread() -> Iterator[None]:
    """Within the block, every BLAS loaded in this process uses one thread (restored after)."""
    with threadpool_limits(limits=1):
        yield


@contextmanager
def main_script_hidden() -> Iterator[None]:
    """While processes start inside the block, they do not import the parent's main script.

    ``sys.modules["__main__"]`` is replaced by an empty module when it is a script file (a
    notebook's or an interactive ``__main__`` has no file and is left alone), and put back after.
    """
    with _HIDING:
        main = sys.modules.get("__main__")
        if main is None or getattr(main, "__file__", None) is None:
            yield
            return
        sys.modules["__main__"] = types.ModuleType("__main__")
        try:
            yield
        finally:
            sys.modules["__main__"] = main


if os.environ.pop(FORK_SERVER_VARIABLE, None) == "1":  # this process is tol's fork server
    import_worker_modules()

__all__ = [
    "BLAS_THREAD_VARIABLES",
    "FORKSERVER_PRELOAD",
    "FORK_SERVER_VARIABLE",
    "WORKER_MODULES",
    "import_worker_modules",
    "initialize_worker",
    "main_script_hidden",
    "single_blas_thread",
    "start_fork_server_early",
    "worker_ready",
]
