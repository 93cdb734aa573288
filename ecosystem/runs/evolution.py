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
from collections.abc import Iterator
from concurrent.futures import Executor
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING, Any

from ecosystem.experiment.config import EvolveConfig
from ecosystem.experiment.run_rows import IndividualRow
from ecosystem.experiment.store import RunStore
from ecosystem.experiment.typed_toml import ConfigError
from ecosystem.life.population import GenerationCallback, RunProgressCallback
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


def run_evolution(
    config: ConfigSource | None,
    run_dir: str | os.PathLike[str],
    *,
    executor: Executor | None = None,
    resume: bool = False,
    progress: RunProgressCallback | None = None,
) -> EvolutionRun:
    """Run the population of ``config`` in the new directory ``run_dir``; the finished run.

    ``config`` is an :class:`~ecosystem.experiment.config.EvolveConfig` or a TOML file. With
    ``resume=True``, ``run_dir`` is an interrupted run and it goes on where it stopped (a kill
    at any moment loses at most the infancies' last ``execution.infancy_checkpoint_every``
    evaluations); ``config`` may then be None (the stored one) or must be the same experiment
    (its ``[execution]`` and ``[recording]`` may differ). ``executor`` runs the lives (it stays
    open: the caller owns it); None makes the one of ``config.execution`` for the run.
    ``progress`` is called after every birth. Errors are :class:`genome.errors.TolError`s
    (:class:`ConfigError`, :class:`~ecosystem.experiment.store.StoreError`, ...) and a refused
    run leaves ``run_dir`` as it was.
    """
    _refuse_inside_a_starting_worker()
    directory = Path(run_dir)
    if resume:
        store = RunStore.open(directory, writer=True)
        try:
            checked = _resumed_config(store, config)
        except BaseException:
            store.close()
            raise
        return _run(store, checked, executor, progress)
    checked = checked_config(config)
    from ecosystem.experiment.run_directory import check_new_run_directory

    check_new_run_directory(directory)
    return _run(directory, checked, executor, progress)


def checked_config(config: ConfigSource | None) -> EvolveConfig:
    """``config`` loaded (a path) and checked whole, with the learners' tuned options merged in
    (as a run stores them); ConfigError naming the key."""
    from ecosystem.experiment.config import check_components, load_config, validate
    from ecosystem.life.learner_setup import with_learner_options

    if config is None:
        raise ConfigError("run_evolution: a new run needs a config (None only with resume=True)")
    source = "config object"
    if not isinstance(config, EvolveConfig):
        source = os.fspath(config)
        config = load_config(source)
    validate(config, source)
    check_components(config, source)
    return with_learner_options(config)


def _resumed_config(store: RunStore, config: ConfigSource | None) -> EvolveConfig:
    """The stored config, with the runtime sections of ``config`` (None: as stored)."""
    stored = stored_config(store)
    if config is None:
        return stored
    return resumed_config(stored, checked_config(config), store.directory)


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


def evolve_stored_run(
    config: EvolveConfig,
    store: RunStore,
    executor: Executor | None,
    *,
    progress: RunProgressCallback | None = None,
    on_generation: GenerationCallback | None = None,
) -> list[IndividualRow]:
    """The population of ``config`` evolved (or resumed) in ``store`` with the project's
    breeder and lives (:func:`ecosystem.life.population.evolve`); the final population."""
    from ecosystem.life.individual import live
    from ecosystem.life.population import evolve
    from ecosystem.life.reproduction import Breeder

    return evolve(config, store, conceiver=Breeder(config=config), live=live, executor=executor,
                  progress=progress, on_generation=on_generation)


def growing_recording(store: RunStore, config: EvolveConfig, executor: Executor | None,
                      live_url: str | None = None) -> RunRecording | None:
    """The run recording that grows with every stored generation (None when ``recording.rrd``
    is off), caught up with what the store holds (a resumed run records what a kill left
    unrecorded; :mod:`ecosystem.runs.run_recording`); ``live_url`` also streams it."""
    if not config.recording.rrd:
        return None
    from ecosystem.runs.run_recording import RunRecording

    recording = RunRecording(store, config, live_url=live_url, executor=executor)
    recording.catch_up()
    return recording


def _run(
    target: RunStore | Path,
    config: EvolveConfig,
    executor: Executor | None,
    progress: RunProgressCallback | None,
) -> EvolutionRun:
    """Open the executor, create the run (``target`` a new directory) or take the opened one,
    evolve, recording each generation as it is stored; the store is closed whatever happens."""
    from ecosystem.experiment.config import config_to_toml
    from ecosystem.life.population import best_of

    store = target if isinstance(target, RunStore) else None
    try:
        with _executor_of(config, executor) as running:
            if store is None:
                assert isinstance(target, Path)
                store = RunStore.create(target, config_toml=config_to_toml(config))
            else:
                store.write_config_copy()  # in case a kill came between the database and copy
            recording = growing_recording(store, config, running)
            try:
                final = evolve_stored_run(config, store, running, progress=progress,
                                          on_generation=None if recording is None
                                          else recording.generation_stored)
            except BrokenProcessPool as error:  # only a caller's pool: ours retries
                raise EvolutionError(
                    f"the worker processes of the executor passed died ({error}); a pool that "
                    "re-imports the main script in its workers cannot run a script without "
                    "`if __name__ == \"__main__\":` (ecosystem.runs.executors.make_executor "
                    "can); the run can be resumed"
                ) from None
    finally:
        if store is not None:
            store.close()
    return EvolutionRun(directory=store.directory, config=config,
                        final_population=tuple(sorted(final, key=lambda row: row.id)),
                        best=best_of(final),
                        recording=None if recording is None else recording.path)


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
    "checked_config",
    "evolve_stored_run",
    "growing_recording",
    "resumed_config",
    "run_evolution",
    "stored_config",
]
