"""Executors: where evaluation work runs (a local process pool, or Dask distributed).

All evaluation work of the ecosystem (infancy batches, population births) goes through a
:class:`concurrent.futures.Executor` made by :func:`make_executor`:

* ``kind="local"`` (default): a :class:`RetryingProcessPool`, a process pool that survives the
  death of a worker process. Workers start with the ``forkserver`` method where the platform has
  it, else ``spawn``: never plain ``fork``, which is unsafe once the parent runs threads (Rich's
  progress bar, Dask's event loop). When a worker dies (segfault, OOM kill, ``kill -9``) the pool
  breaks; the executor then builds a new pool and resubmits every task that had not finished, up
  to ``retries`` times per task. The death of the forkserver itself is the same: the pool breaks,
  the next pool starts a new forkserver; a pool that cannot start its processes is rebuilt a few
  times and then fails the task with :class:`ExecutorError`, so no worker's death hangs a run.
  The processes start together at the first submit (never for an executor that gets no work)
  and live as long as the pool; how they start (one BLAS thread, imports done once, the user's
  script not re-run, ``tol``'s fork server started early with the imports done) is
  :mod:`ecosystem.runs.worker_start`.
* ``kind="dask"``: a :class:`DaskExecutor` around ``distributed.Client(scheduler)``, or around a
  ``LocalCluster`` of ``workers`` single-threaded worker processes when no scheduler address is
  given. Tasks are submitted with ``pure=False`` (every evaluation runs, none is deduplicated) and
  ``retries=retries``; the scheduler itself reschedules the tasks of a worker that dies. Closing
  the executor closes the client and the cluster it started.

Both are context managers (``with make_executor(...) as executor:``). :func:`open_executor` is
what the commands use: the same, except that one local worker means this process (``None``).
Results never depend on the executor or on the number of workers, provided the submitted functions
are deterministic (they are in this project: every random draw comes from an explicit seed).

Running on a cluster: start a scheduler on one machine (``dask scheduler``, it prints its address,
e.g. ``tcp://10.0.0.5:8786``), then workers on the others (``dask worker tcp://10.0.0.5:8786
--nthreads 1 --nworkers auto``; each worker needs this package installed in the same version), and
pass ``--executor dask --scheduler tcp://10.0.0.5:8786``. On a SLURM cluster, dask-jobqueue's
``SLURMCluster`` submits the workers as jobs; pass its ``scheduler_address``.
"""

from __future__ import annotations

import functools
import logging
import multiprocessing
import os
import queue
import re
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from contextlib import AbstractContextManager, contextmanager, nullcontext
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

from ecosystem.runs.worker_start import (
    initialize_worker,
    main_script_hidden,
    single_blas_thread,
    worker_ready,
)
from genome.errors import TolError

if TYPE_CHECKING:
    from ecosystem.experiment.config import ExecutionConfig

ExecutorKind = Literal["local", "dask"]
EXECUTOR_KINDS: tuple[str, ...] = ("local", "dask")
DEFAULT_RETRIES = 3
"""How many times a task is resubmitted after its worker died, before its future fails."""
CONNECT_TIMEOUT_S = 5.0
"""How long a Dask scheduler address may take to answer before the command gives up."""
_ADDRESS = re.compile(r"^(tcp|tls|ws|wss|inproc)://[^\s/:]+(:\d{1,5})$")


class ExecutorError(TolError):
    """Bad executor request: unknown kind, non-positive worker count, scheduler without Dask..."""


def default_workers() -> int:
    """The number of CPU cores this process may run on (at least 1)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def safe_start_method() -> str:
    """``forkserver`` where available (fast, thread-safe), else ``spawn``."""
    methods = multiprocessing.get_all_start_methods()
    return "forkserver" if "forkserver" in methods else "spawn"


def make_executor(
    kind: str = "local",
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    retries: int = DEFAULT_RETRIES,
) -> Executor:
    """An executor of ``kind`` ``"local"`` or ``"dask"`` (see the module doc); a context manager.

    ``workers`` is the number of worker processes (default: the usable CPU cores); with a Dask
    ``scheduler`` address the cluster decides and ``workers`` must be None. ``retries`` is how
    often a task is resubmitted after its worker died.
    """
    if kind not in EXECUTOR_KINDS:
        raise ExecutorError(f"unknown executor {kind!r}; choose one of {', '.join(EXECUTOR_KINDS)}")
    if workers is not None and workers < 1:
        raise ExecutorError(f"workers must be at least 1, got {workers}")
    if retries < 0:
        raise ExecutorError(f"retries must be >= 0, got {retries}")
    if kind == "local":
        if scheduler is not None:
            raise ExecutorError("a scheduler address needs --executor dask")
        return RetryingProcessPool(workers or default_workers(), retries=retries)
    if scheduler is not None and workers is not None:
        raise ExecutorError("give either a Dask scheduler address or a number of workers, not both")
    if scheduler is not None:
        check_scheduler_address(scheduler)
    return DaskExecutor(scheduler=scheduler, workers=workers, retries=retries)


def check_scheduler_address(address: str) -> None:
    """ExecutorError unless ``address`` looks like ``tcp://HOST:PORT`` (port 1-65535)."""
    match = _ADDRESS.match(address)
    port = int(match.group(2)[1:]) if match else 0
    if match is None or not 1 <= port <= 65535:
        raise ExecutorError(
            f"Dask scheduler address {address!r} is not of the form tcp://HOST:PORT"
        )


QUEUED_AHEAD = 1
"""Tasks kept waiting beside those running when the caller picks the next task as workers
free (``task_slots``), so that a worker that frees starts the next one at once."""


def open_executor(
    kind: str = "local", *, workers: int | None = None, scheduler: str | None = None
) -> AbstractContextManager[Executor | None]:
    """The executor of a command's settings, as a context manager giving an Executor or None.

    One local worker without a scheduler runs in this process (None); otherwise
    :func:`make_executor`. Inside the block this process's BLAS uses one thread (it runs the
    episodes itself, or the learners beside the workers; see :mod:`ecosystem.runs.worker_start`).
    ExecutorError for a bad request or an unreachable Dask scheduler.
    """
    if kind == "local" and workers == 1 and scheduler is None:
        return _with_single_blas_thread(nullcontext(None))
    return _with_single_blas_thread(make_executor(kind, workers=workers, scheduler=scheduler))


def open_execution(execution: ExecutionConfig) -> AbstractContextManager[Executor | None]:
    """:func:`open_executor` of a config's ``[execution]`` section (a scheduler address decides
    the workers itself)."""
    scheduler = execution.scheduler or None
    workers = None if scheduler is not None else execution.workers
    return open_executor(execution.executor, workers=workers, scheduler=scheduler)


@contextmanager
def _with_single_blas_thread(
    executor: AbstractContextManager[Executor | None],
) -> Iterator[Executor | None]:
    with single_blas_thread(), executor as opened:
        yield opened


@dataclass(kw_only=True)
class _Task:
    """One submitted call and the future the caller holds."""

    fn: Callable[..., Any]
    args: tuple[Any, ...]
    kwargs: dict[str, Any]
    outer: Future[Any]
    failures: int = 0
    inner: Future[Any] | None = field(default=None, repr=False)


class RetryingProcessPool(Executor):
    """A process pool that rebuilds itself when a worker dies and resubmits the unfinished tasks.

    ``submit`` returns a future of its own; it completes with the task's result or exception. A
    task that raises is not retried (the error is the task's); a task whose pool broke (a worker
    process died, :class:`~concurrent.futures.process.BrokenProcessPool`) is resubmitted to a new
    pool up to ``retries`` times, after which its future fails with that error.
    """

    def __init__(self, workers: int, *, retries: int = DEFAULT_RETRIES) -> None:
        if workers < 1:
            raise ExecutorError(f"workers must be at least 1, got {workers}")
        self.workers = workers
        self.retries = retries
        self.pool_generation = 0
        """How many times the pool was rebuilt after a worker died."""
        self._context = multiprocessing.get_context(safe_start_method())
        self._lock = threading.RLock()
        self._pool = self._new_pool()
        self._started = False
        """Whether the current pool's processes are up (they start at the first submit)."""
        self._broken: queue.SimpleQueue[tuple[_Task, int] | None] = queue.SimpleQueue()
        self._shutdown = False
        self._supervisor = threading.Thread(
            target=self._resubmit_broken, name="RetryingProcessPool-supervisor", daemon=True
        )
        self._supervisor.start()

    def _new_pool(self) -> ProcessPoolExecutor:
        self._started = False
        return ProcessPoolExecutor(
            max_workers=self.workers, mp_context=self._context, initializer=initialize_worker
        )

    def _start_processes(self, first: Callable[..., Any]) -> None:
        """Start all processes of the current pool at once and wait until each has imported
        what episodes need (:mod:`ecosystem.runs.worker_start`); BrokenProcessPool if one dies.

        One no-op task per worker: each submit finds no idle process and starts one, with the
        main script hidden, so the processes are all there before the first real task. When
        the ``first`` function submitted is the main script's own, the workers need the script
        (which then has its ``if __name__ == "__main__":`` guard, as multiprocessing requires),
        and it is not hidden.
        """
        own = getattr(first, "__module__", None) == "__main__"
        with nullcontext() if own else main_script_hidden():
            ready = [self._pool.submit(worker_ready) for _ in range(self.workers)]
        for future in ready:
            future.result()
        self._started = True

    def task_slots(self) -> int:
        """How many tasks to keep in flight: one per worker and :data:`QUEUED_AHEAD`."""
        return self.workers + QUEUED_AHEAD

    @property
    def started(self) -> bool:
        """Whether the current pool's processes are running (they start at the first submit)."""
        return self._started

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future[Any]:
        with self._lock:
            if self._shutdown:
                raise RuntimeError("cannot schedule new futures after shutdown")
            task = _Task(fn=fn, args=args, kwargs=kwargs, outer=Future())
            task.outer.add_done_callback(lambda outer: self._cancel_inner(task, outer))
            self._launch(task)
        return task.outer

    def _launch(self, task: _Task) -> None:
        """Submit ``task`` to the current pool, rebuilding it while it is broken or cannot start
        its processes (a dead forkserver makes ``submit`` itself fail); after ``retries``
        failed rebuilds the task's future fails with an ExecutorError, never a hang."""
        error: BaseException | None = None
        for attempt in range(self.retries + 1):
            with self._lock:
                try:
                    if not self._started:
                        self._start_processes(task.fn)
                    inner = self._pool.submit(task.fn, *task.args, **task.kwargs)
                except (BrokenProcessPool, OSError, EOFError) as failure:
                    error = failure
                    self._rebuild(self.pool_generation)
                else:
                    generation = self.pool_generation
                    task.inner = inner
                    inner.add_done_callback(
                        functools.partial(self._on_inner_done, task, generation)
                    )
                    return
            time.sleep(0.05 * (attempt + 1))
        _settle(task.outer, error=ExecutorError(f"cannot start worker processes ({error!r})"))

    def _on_inner_done(self, task: _Task, generation: int, inner: Future[Any]) -> None:
        if task.outer.done():
            return
        if inner.cancelled():
            task.outer.cancel()
            return
        error = inner.exception()
        if isinstance(error, BrokenProcessPool) and task.failures < self.retries:
            task.failures += 1
            self._broken.put((task, generation))  # resubmitted by the supervisor thread
        elif isinstance(error, BrokenProcessPool):
            _settle(task.outer, error=ExecutorError(
                f"worker processes died {task.failures + 1} times while running one task "
                "(out of memory? killed?); the run can be resumed"
            ))
        elif error is not None:
            _settle(task.outer, error=error)
        else:
            _settle(task.outer, result=inner.result())

    def _resubmit_broken(self) -> None:
        """Supervisor thread: rebuild the broken pool once and resubmit its unfinished tasks."""
        while (item := self._broken.get()) is not None:
            task, generation = item
            with self._lock:
                if self._shutdown:
                    _settle(task.outer, error=RuntimeError("executor shut down before the retry"))
                    continue
                self._rebuild(generation)
            try:
                self._launch(task)
            except Exception as error:  # the supervisor never dies: the task fails instead
                _settle(task.outer, error=error)

    def _rebuild(self, broken_generation: int) -> None:
        """Replace the pool if it is still the one of ``broken_generation``."""
        with self._lock:
            if broken_generation != self.pool_generation:
                return
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = self._new_pool()
            self.pool_generation += 1

    @staticmethod
    def _cancel_inner(task: _Task, outer: Future[Any]) -> None:
        if outer.cancelled() and task.inner is not None:
            task.inner.cancel()

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        with self._lock:
            if self._shutdown:
                return
            self._shutdown = True
            pool = self._pool
        self._broken.put(None)
        pool.shutdown(wait=wait, cancel_futures=cancel_futures)
        if wait:
            self._supervisor.join()


def _connect_client(distributed: Any, scheduler: str) -> Any:
    """A client of the scheduler at ``scheduler``; ExecutorError within
    :data:`CONNECT_TIMEOUT_S` if nothing answers there."""
    try:
        return distributed.Client(scheduler, timeout=CONNECT_TIMEOUT_S)
    except Exception as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise ExecutorError(
            f"cannot reach the Dask scheduler {scheduler} within {CONNECT_TIMEOUT_S:g} s "
            f"({reason})"
        ) from None


def _settle(future: Future[Any], *, result: Any = None, error: BaseException | None = None) -> None:
    """Complete ``future`` unless the caller cancelled it meanwhile."""
    if not future.set_running_or_notify_cancel():
        return
    if error is not None:
        future.set_exception(error)
    else:
        future.set_result(result)


class DaskExecutor(Executor):
    """Dask distributed behind the ``concurrent.futures`` interface; owns its client and cluster.

    With ``scheduler`` (an address like ``tcp://HOST:8786``) it connects to a running cluster;
    without, it starts a ``LocalCluster`` of ``workers`` processes with one thread each. Tasks run
    with ``pure=False`` and ``retries=retries``.
    """

    def __init__(
        self,
        *,
        scheduler: str | None = None,
        workers: int | None = None,
        retries: int = DEFAULT_RETRIES,
        processes: bool = True,
    ) -> None:
        import distributed  # heavy import, only when Dask is asked for

        self.cluster: Any = None
        if scheduler is None:
            with main_script_hidden():  # the worker processes start here
                self.cluster = self._local_cluster(distributed, workers, processes)
            self.client: Any = distributed.Client(self.cluster)
        else:
            self.client = _connect_client(distributed, scheduler)
        from ecosystem.runs.dask_worker_setup import SimulatingWorker

        self.client.register_plugin(SimulatingWorker())
        self._executor: Executor = self.client.get_executor(pure=False, retries=retries)
        self._closed = False

    @staticmethod
    def _local_cluster(distributed: Any, workers: int | None, processes: bool) -> Any:
        return distributed.LocalCluster(
                n_workers=workers or default_workers(),
                threads_per_worker=1,
                processes=processes,
                dashboard_address=None,
                silence_logs=logging.ERROR,  # no shutdown chatter on the user's stderr
            )

    def task_slots(self) -> int | None:
        """How many tasks to keep in flight: one per worker thread connected now and
        :data:`QUEUED_AHEAD` (None while no worker is connected)."""
        threads = int(sum(self.client.nthreads().values()))
        return threads + QUEUED_AHEAD if threads > 0 else None

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future[Any]:
        return self._executor.submit(fn, *args, **kwargs)

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        if self._closed:
            return
        self._closed = True
        self._executor.shutdown(wait=wait and not cancel_futures)
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


__all__ = [
    "CONNECT_TIMEOUT_S",
    "DEFAULT_RETRIES",
    "EXECUTOR_KINDS",
    "QUEUED_AHEAD",
    "DaskExecutor",
    "ExecutorError",
    "ExecutorKind",
    "RetryingProcessPool",
    "check_scheduler_address",
    "default_workers",
    "make_executor",
    "open_execution",
    "open_executor",
    "safe_start_method",
]
