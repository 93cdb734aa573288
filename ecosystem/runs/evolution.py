"""The Python entry point of a population run: :func:`run_evolution` (``ecosystem.run_evolution``).

What ``tol evolve`` does, as one call from a script or a notebook::

    from ecosystem import run_evolution
    from ecosystem.experiment.config import EvolveConfig, with_overrides

    config = with_overrides(EvolveConfig(), {"population.generations": 2})
    run = run_evolution(config, "runs/small")
    print(run.best.id, run.best.fitness)

The run directory, its database and its recording are those of ``tol evolve`` (``tol report``
and ``tol replay`` read them). Work runs through the executor of the config's ``[execution]``
section unless one is passed; the worker processes never import the calling script (see
:mod:`ecosystem.runs.worker_start`), so a script needs no ``if __name__ == "__main__":`` guard.
"""

from __future__ import annotations

import dataclasses
import os
import sys
from collections.abc import Callable, Iterator, Mapping
from concurrent.futures import Executor
from concurrent.futures.process import BrokenProcessPool
from contextlib import AbstractContextManager, contextmanager, nullcontext
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING, Any

from ecosystem.experiment.config import EvolveConfig
from ecosystem.experiment.run_rows import GenerationRow, IndividualRow
from ecosystem.experiment.store import RunStore
from ecosystem.experiment.typed_toml import ConfigError
from ecosystem.life.population import RunProgressCallback
from ecosystem.runs.viewer import Viewer, ViewerRequest
from genome.errors import TolError

if TYPE_CHECKING:
    from ecosystem.runs.run_recording import RunRecording

ConfigSource = EvolveConfig | str | os.PathLike[str]
"""An experiment: a config object, or the path of its TOML file."""


class EvolutionError(TolError):
    """:func:`run_evolution` called where it cannot run (inside a starting worker process)."""


@dataclass(frozen=True, kw_only=True)
class EvolutionRun:
    """A finished run: where it is, its final population (by id) and its best individual."""

    directory: Path
    config: EvolveConfig
    final_population: tuple[IndividualRow, ...]
    best: IndividualRow
    """Highest fitness of the final population (ties: the older)."""
    recording: Path | None
    """``RUN/run.rrd`` (grown generation by generation, as by ``tol evolve``), or None when the
    config writes no recording."""

    def summary(self) -> dict[str, Any]:
        """What ``tol report RUN --json`` prints: individuals and generations."""
        from ecosystem.experiment.store import open_run
        from ecosystem.runs.report import run_summary

        with open_run(self.directory) as store:
            return run_summary(store)


class RunReporter:
    """What :func:`run_evolution` tells its caller as a run starts, in this order; every method
    here does nothing (a caller overrides those it shows, and may raise to refuse the run)."""

    def checked(self, config: EvolveConfig) -> None:
        """The run's config, checked whole; nothing has started yet."""

    def viewer_opened(self, viewer: Viewer) -> None:
        """The viewer the recording streams to answers; the executor starts next."""

    def opened(self, directory: Path) -> None:
        """``directory`` holds the run (created, or opened to resume); evolution starts next."""


@dataclass(frozen=True, kw_only=True)
class RunRequest:
    """A run to make or resume in ``directory``, and what watches it (see :func:`run_evolution`
    for the fields)."""

    config: ConfigSource | None
    directory: Path
    overrides: Mapping[str, Any] = field(default_factory=dict)
    resume: bool = False
    source: str | None = None
    progress: RunProgressCallback | None = None
    viewer: ViewerRequest | None = None
    reporter: RunReporter = field(default_factory=RunReporter)
    recording_lock: AbstractContextManager[Any] = field(default_factory=nullcontext)
    """Held while the recording writes (runs in threads of one process share one)."""


ExecutionOpener = Callable[[EvolveConfig], AbstractContextManager[Executor | None]]
"""The executor a run's lives go to, for the run's config, open for the block."""


def run_evolution(
    config: ConfigSource | None,
    run_dir: str | os.PathLike[str],
    *,
    overrides: Mapping[str, Any] | None = None,
    resume: bool = False,
    executor: Executor | None = None,
    progress: RunProgressCallback | None = None,
    viewer: ViewerRequest | None = None,
    reporter: RunReporter | None = None,
    source: str | None = None,
) -> EvolutionRun:
    """Run the population of ``config`` in the new directory ``run_dir``; the finished run.

    ``config`` is an :class:`~ecosystem.experiment.config.EvolveConfig` or a TOML file, with
    the dotted keys of ``overrides`` set (``{"experiment.seed": 3}``); ``source`` is what its
    errors name (default: the file, or "config object"). With ``resume=True``, ``run_dir`` is
    an interrupted run and it goes on where it stopped (a kill at any moment loses at most the
    infancies' last ``execution.infancy_checkpoint_every`` evaluations); ``config`` may then be
    None (the stored one, ``overrides`` set on it) or must be the same experiment (its
    ``[execution]`` and ``[recording]`` may differ). ``executor`` runs the lives (it stays
    open: the caller owns it); None makes the one of ``config.execution`` for the run.
    ``progress`` is called after every birth; ``viewer`` is a Rerun viewer the recording
    streams to as well; ``reporter`` is told as the run starts. Errors are
    :class:`genome.errors.TolError`s (:class:`ConfigError`,
    :class:`~ecosystem.experiment.store_error.StoreError`, ...) and a refused run leaves ``run_dir``
    as it was.
    """
    _refuse_inside_a_starting_worker()
    request = RunRequest(config=config, directory=Path(run_dir), overrides=overrides or {},
                         resume=resume, source=source, progress=progress, viewer=viewer,
                         reporter=reporter or RunReporter())
    return run_requested(request, lambda checked: _executor_of(checked, executor))


def run_requested(request: RunRequest, execution: ExecutionOpener) -> EvolutionRun:
    """The run flow behind :func:`run_evolution` and the sweeps: check the config and the
    directory (a resumed run is opened for writing first: locked, checked whole), open the
    viewer and the executor, create the run (once the executor is up, so a bad executor leaves
    no run behind), evolve with the recording growing by each stored generation, close."""
    requested = None
    if request.config is not None:
        requested = requested_config(request.config, request.overrides, request.source)
    if request.resume:
        store = RunStore.open(request.directory, writer=True)
        try:
            config = resumed_run_config(store, requested, request.overrides)
            request.reporter.checked(config)
        except BaseException:
            store.close()
            raise
        return _run(store, config, request, execution)
    config = _new_run_config(requested, request)
    request.reporter.checked(config)
    return _run(request.directory, config, request, execution)


def _new_run_config(requested: EvolveConfig | None, request: RunRequest) -> EvolveConfig:
    """The config of a new run, its components checked, and its directory checked to be free."""
    from ecosystem.experiment.config import check_components
    from ecosystem.experiment.run_directory import check_new_run_directory

    if requested is None:
        raise ConfigError("run_evolution: a new run needs a config (None only with resume=True)")
    check_components(requested, _source_of(request.config, request.source))
    check_new_run_directory(request.directory)
    return requested


def requested_config(config: ConfigSource, overrides: Mapping[str, Any] | None = None,
                     source: str | None = None) -> EvolveConfig:
    """``config`` (loaded when a path) with the dotted keys of ``overrides`` set, validated,
    with the learners' tuned options merged in (as a run stores them); ConfigError naming the
    key."""
    from ecosystem.experiment.config import load_config, validate, with_overrides
    from ecosystem.life.learner_setup import with_learner_options

    named = _source_of(config, source)
    if not isinstance(config, EvolveConfig):
        config = load_config(os.fspath(config))
    if overrides:
        config = with_overrides(config, overrides)
    validate(config, named)
    return with_learner_options(config)


def _source_of(config: ConfigSource | None, source: str | None) -> str:
    """What errors in ``config`` name: ``source``, else its file, else "config object"."""
    if source is not None:
        return source
    if config is None or isinstance(config, EvolveConfig):
        return "config object"
    return os.fspath(config)


def resumed_run_config(store: RunStore, requested: EvolveConfig | None,
                       overrides: Mapping[str, Any]) -> EvolveConfig:
    """The config a resumed run goes on with: the stored one, with the runtime sections of
    ``requested`` (None: the stored one with ``overrides`` set); ConfigError naming the keys
    if that is another experiment."""
    stored = stored_config(store)
    if requested is None:
        if not overrides:
            return stored
        requested = requested_config(stored, overrides)
    return resumed_config(stored, requested, store.directory)


def stored_config(store: RunStore) -> EvolveConfig:
    """The experiment a run holds, with the learners' tuned options merged in (as a run made
    today stores them, so that an older run compares the same)."""
    from ecosystem.experiment.config import parse_config
    from ecosystem.life.learner_setup import with_learner_options

    return with_learner_options(
        parse_config(store.config_toml, source=f"{store.directory}/config.toml")
    )


def resumed_config(stored: EvolveConfig, requested: EvolveConfig, directory: Path) -> EvolveConfig:
    """``stored`` with the runtime sections (``[execution]``, ``[recording]``) of ``requested``;
    ConfigError naming the keys if ``requested`` is another experiment."""
    from ecosystem.experiment.config import RUNTIME_SECTIONS, identity_differences

    changed = identity_differences(stored, requested)
    if changed:
        raise ConfigError(
            f"cannot resume {directory} with a changed experiment: {'; '.join(changed)}"
        )
    return dataclasses.replace(
        stored, **{name: getattr(requested, name) for name in RUNTIME_SECTIONS}
    )


def _run(target: RunStore | Path, config: EvolveConfig, request: RunRequest,
         execution: ExecutionOpener) -> EvolutionRun:
    """Open the viewer and the executor, create the run (``target`` a new directory) or take
    the opened one, evolve; the store is closed whatever happens."""
    from ecosystem.experiment.config import config_to_toml
    from ecosystem.life.population import best_of

    store = target if isinstance(target, RunStore) else None
    try:
        with _viewer_of(request, config) as viewer_url, execution(config) as running:
            if store is None:
                assert isinstance(target, Path)
                store = RunStore.create(target, config_toml=config_to_toml(config))
            else:
                store.write_config_copy()  # in case a kill came between the database and copy
            request.reporter.opened(request.directory)
            with request.recording_lock:
                recording = growing_recording(store, config, running, viewer_url)
            final = _evolve(config, store, running, request, recording)
    finally:
        if store is not None:
            store.close()
    return EvolutionRun(directory=store.directory, config=config,
                        final_population=tuple(sorted(final, key=lambda row: row.id)),
                        best=best_of(final),
                        recording=None if recording is None else recording.path)


@contextmanager
def _viewer_of(request: RunRequest, config: EvolveConfig) -> Iterator[str | None]:
    """The URL of the viewer ``request`` asks for, open for the block (None: no viewer);
    ViewerError when the run writes no recording to stream."""
    if request.viewer is None:
        yield None
        return
    from ecosystem.runs.viewer import ViewerError, open_viewer

    if not config.recording.rrd:
        raise ViewerError("a viewer shows the run recording, which this run turns off "
                          "(recording.rrd = false)")
    with open_viewer(request.viewer) as viewer:
        request.reporter.viewer_opened(viewer)
        yield viewer.url


def growing_recording(store: RunStore, config: EvolveConfig, executor: Executor | None,
                      viewer_url: str | None = None) -> RunRecording | None:
    """The run recording that grows with every stored generation (None when ``recording.rrd``
    is off), caught up with what the store holds (a resumed run records what a kill left
    unrecorded; :mod:`ecosystem.runs.run_recording`); ``viewer_url`` also streams it."""
    if not config.recording.rrd:
        return None
    from ecosystem.runs.run_recording import RunRecording

    recording = RunRecording(store, config, viewer_url=viewer_url, executor=executor)
    recording.catch_up()
    return recording


def _evolve(config: EvolveConfig, store: RunStore, executor: Executor | None,
            request: RunRequest, recording: RunRecording | None) -> list[IndividualRow]:
    """The population of ``config`` evolved (or resumed) in ``store`` with the project's
    breeder and lives (:func:`ecosystem.life.population.evolve`); the final population."""
    from ecosystem.life.individual import live
    from ecosystem.life.population import evolve
    from ecosystem.life.reproduction import Breeder

    def generation_stored(row: GenerationRow) -> None:
        assert recording is not None
        with request.recording_lock:
            recording.generation_stored(row)

    try:
        return evolve(config, store, conceiver=Breeder(config=config), live=live,
                      executor=executor, progress=request.progress,
                      on_generation=None if recording is None else generation_stored)
    except BrokenProcessPool as error:  # only a caller's pool: ours retries
        raise EvolutionError(
            f"the worker processes of the executor passed died ({error}); a pool that "
            "re-imports the main script in its workers cannot run a script without "
            "`if __name__ == \"__main__\":` (ecosystem.runs.executors.make_executor "
            "can); the run can be resumed"
        ) from None


@contextmanager
def _executor_of(config: EvolveConfig, executor: Executor | None) -> Iterator[Executor | None]:
    """The caller's executor (left open), or the one of ``config.execution`` (closed after)."""
    from ecosystem.runs.executors import open_execution
    from ecosystem.runs.worker_start import single_blas_thread

    if executor is not None:
        with single_blas_thread():
            yield executor
        return
    with open_execution(config.execution) as opened:
        yield opened


def _refuse_inside_a_starting_worker() -> None:
    """EvolutionError when a worker process, while it starts, runs the parent's script again
    (an executor that imports ``__main__`` in its workers, e.g. a plain ``spawn`` pool)."""
    frame: FrameType | None = sys._getframe(1)
    while frame is not None:  # the script's top level runs as __mp_main__ in such a worker
        if frame.f_code.co_name == "<module>" and frame.f_globals.get("__name__") == (
            "__mp_main__"
        ):
            break
        frame = frame.f_back
    if frame is not None:
        raise EvolutionError(
            "run_evolution was called by a worker process importing the main script; the "
            "executor passed re-runs scripts in its workers: use ecosystem.runs.executors."
            "make_executor, or put the call under `if __name__ == \"__main__\":`"
        )


__all__ = [
    "ConfigSource",
    "EvolutionError",
    "EvolutionRun",
    "ExecutionOpener",
    "RunReporter",
    "RunRequest",
    "growing_recording",
    "requested_config",
    "resumed_config",
    "resumed_run_config",
    "run_evolution",
    "run_requested",
    "stored_config",
]
