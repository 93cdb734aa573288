"""What every Dask worker that runs the project's tasks sets up, registered by
:class:`~ecosystem.runs.executors.DaskExecutor` as a worker plugin (so workers that join the
cluster later get it too): an allocator that keeps the memory of closed worlds
(:mod:`ecosystem.sim.allocator`). Dask's nanny already gives its workers one BLAS thread."""

from __future__ import annotations

from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin


class SimulatingWorker(WorkerPlugin):
    """A Dask worker plugin: the worker process keeps freed memory for the next world."""

    name = "triangle-of-life-simulating-worker"

    def setup(self, worker: Any) -> None:
        from ecosystem.runs.lean_cma import keep_cma_import_lean
        from ecosystem.sim.allocator import keep_freed_memory

        keep_freed_memory()
        keep_cma_import_lean()


__all__ = ["SimulatingWorker"]
