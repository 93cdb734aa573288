"""Importing this module imports what every worker process needs, BLAS with one thread.

It is the preload of ``tol``'s fork server (:func:`ecosystem.runs.worker_start.
start_fork_server_early`): the server imports it once, so every worker forked from it starts
with these modules loaded instead of importing them at its first task. Worker initializers
import it too (:func:`ecosystem.runs.worker_start.initialize_worker`), where it costs nothing
after a preload. Only worker processes and the fork server import it. While it imports, the
BLAS thread variables (:data:`~ecosystem.runs.worker_start.BLAS_THREAD_VARIABLES`) are 1, so
numpy's and scipy's BLAS load with one thread (the variables are restored after), and Ctrl-C is
ignored: the interrupt is the command's to handle, and a fork server that dies of it mid-import
would print a traceback. After the imports every object alive is frozen out of the cyclic
garbage collector (``gc.freeze``): the workers forked from the server inherit the modules
without their collector ever traversing them (nor writing to their shared pages), and the
server's own exit, which the command's output waits for (the server holds its stdout and
stderr), skips the final collections of those objects (the output closed 0.36 s after the
command's exit, now 0.07 s: ``benchmarks/bench_startup.py``, on a host at half speed).
"""

from __future__ import annotations

import gc
import importlib
import os
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

from ecosystem.runs.lean_cma import keep_cma_import_lean
from ecosystem.runs.worker_start import BLAS_THREAD_VARIABLES, WORKER_MODULES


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


def _import_worker_modules() -> None:
    keep_cma_import_lean()
    with _interrupts_ignored(), _one_blas_thread_environment():
        for module in WORKER_MODULES:
            importlib.import_module(module)
        from ecosystem.sim.pybullet_quiet import import_pybullet

        import_pybullet()
    gc.freeze()


_import_worker_modules()

__all__: list[str] = []
