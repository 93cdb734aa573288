"""Importing this module imports what every worker process needs, with one BLAS thread.

It is the preload of the local pool's fork server (:mod:`ecosystem.runs.executors`): the server
imports it once when the pool is made, so every worker forked from it starts with these modules
already loaded, instead of importing them itself at its first task. Worker initializers import it
too (:func:`ecosystem.runs.worker_start.initialize_worker`), where it costs nothing after a
preload. Only worker processes and the fork server import it: in a process where numpy is not
loaded yet it sets :data:`~ecosystem.runs.worker_start.BLAS_THREAD_VARIABLES` to 1 for good.
"""

from __future__ import annotations

import importlib
import os
import sys

from ecosystem.runs.worker_start import BLAS_THREAD_VARIABLES, WORKER_MODULES


def _import_worker_modules() -> None:
    if "numpy" not in sys.modules:
        for name in BLAS_THREAD_VARIABLES:
            os.environ[name] = "1"
    for module in WORKER_MODULES:
        importlib.import_module(module)
    from ecosystem.sim.pybullet_quiet import import_pybullet

    import_pybullet()


_import_worker_modules()

__all__: list[str] = []
