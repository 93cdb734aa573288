"""How worker processes start: one BLAS thread each, the heavy imports done once, no script re-run.

Three things every worker process of a run gets, whatever starts it (the local pool of
:mod:`ecosystem.runs.executors`, or Dask's ``LocalCluster``):

* **One BLAS thread.** A world is one core's work. The brains' small matrix products gain nothing
  from BLAS threads, and OpenBLAS threads that wake and spin take the core another worker needs
  (an episode then burns more CPU than wall time). :func:`initialize_worker` sets
  :data:`BLAS_THREAD_VARIABLES` to 1 before numpy loads in the worker and limits every loaded
  BLAS to one thread with ``threadpoolctl``; :func:`single_blas_thread` does the same, for the
  duration of a block, in the process that runs evaluations itself or drives the learners.
  (Dask's nanny sets the same variables in the workers it starts.)
* **Imports once.** :func:`initialize_worker` imports :data:`WORKER_MODULES` (numpy, scipy,
  PyBullet, the simulator, the life of an individual) when the process starts, so no task pays
  for them; the pool keeps its processes for the whole run.
* **No re-run of the user's script.** The ``spawn`` and ``forkserver`` start methods import the
  parent's ``__main__`` file in every new process, so a script that calls the library at its top
  level, without an ``if __name__ == "__main__":`` guard, would run again in each worker (and
  multiprocessing kills such workers: ``BrokenProcessPool``). :func:`main_script_hidden` hides
  the script while processes start, so workers never import it. A pool whose first task is a
  function of the script itself (a script with its guard, as multiprocessing requires) starts
  its workers with the script, which they need to find that function.
"""

from __future__ import annotations

import importlib
import os
import sys
import threading
import types
from collections.abc import Iterator
from contextlib import contextmanager

from threadpoolctl import threadpool_limits

BLAS_THREAD_VARIABLES: tuple[str, ...] = (
    "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
)
"""The environment variables that BLAS libraries read, when they load, for their thread count."""

WORKER_MODULES: tuple[str, ...] = (
    "numpy", "scipy.linalg", "ecosystem.sim.world", "ecosystem.life.evaluation",
    "ecosystem.life.individual",
)
"""What a worker imports when it starts, besides PyBullet (imported without its banner)."""

_HIDING = threading.Lock()
"""Serializes :func:`main_script_hidden` between the threads of one process."""


def initialize_worker(modules: tuple[str, ...] = WORKER_MODULES) -> None:
    """The initializer of a worker process: one BLAS thread, then ``modules`` imported."""
    if "numpy" not in sys.modules:
        for name in BLAS_THREAD_VARIABLES:
            os.environ[name] = "1"
    for module in modules:
        importlib.import_module(module)
    from ecosystem.sim.pybullet_quiet import import_pybullet

    import_pybullet()
    threadpool_limits(limits=1)  # whatever loaded before the variables were set


def worker_ready() -> int:
    """A no-op task: returns the worker's pid once the worker has started and initialized."""
    return os.getpid()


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


__all__ = [
    "BLAS_THREAD_VARIABLES",
    "WORKER_MODULES",
    "initialize_worker",
    "main_script_hidden",
    "single_blas_thread",
    "worker_ready",
]
