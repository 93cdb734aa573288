"""Replays of stored individuals: re-simulated with their learned brains, recorded or filmed.

The simulator is deterministic, so a replay is the episode that earned the stored fitness.

Layout of an individual in a recording with several (``RUN/run.rrd``, ``tol replay RUN
--generation G`` or ``--all``): everything under ``individuals/<id>``, in the episode layout of
:mod:`ecosystem.runs.recorder` (``individuals/<id>/world/...``, ``.../joints/...``,
``.../fitness``, ``.../genome``), plus ``individuals/<id>/learning_curve`` (its infancy, on the
``evaluation`` timeline) and ``individuals/<id>/about`` (generation, slot, parents, fitness).
Each episode plays on ``sim_time`` from 0 (its own start). ``individuals/<id>`` is placed at
(slot, generation) x :data:`CELL_M` so that a 3D view of ``individuals`` shows every recorded body
in a grid, a row per generation, walking from its own cell.

A file of one individual (``tol replay RUN --individual N``) keeps the single-episode layout under
``episode``.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from concurrent.futures import Executor
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from bodies.plan import BodyPlan
from ecosystem.experiment.config import EvolveConfig, parse_config
from ecosystem.experiment.run_rows import IndividualRow
from ecosystem.experiment.store import RunStore
from ecosystem.experiment.store_error import StoreError
from ecosystem.sim.outcome import Outcome
from ecosystem.sim.recording import EpisodeRecorder

if TYPE_CHECKING:
    from ecosystem.runs.recorder import RerunRecorder

CELL_M = 2.0
"""Distance between two individuals' cells in a 3D view of ``individuals`` (m)."""


def replay_outcome(
    row: IndividualRow, config: EvolveConfig, recorder: EpisodeRecorder | None = None,
    *, sample_hz: float | None = None,
) -> tuple[BodyPlan, Outcome]:
    """Re-simulate ``row`` with its learned brain: (body plan, episode Outcome).

    With a ``recorder`` the episode is sampled at the recording rate, with ``sample_hz`` at that
    rate (a divisor of the control rate; same physics, same fitness either way). StoreError if
    the individual never had a body (its development failed).
    """
    from dataclasses import replace

    from ecosystem.life.evaluation import make_controller
    from ecosystem.life.individual import EmbodimentError, develop_body, embody
    from ecosystem.sim.episode import recording_settings, run_episode
    from genome.errors import GenomeError
    from genome.genotype import genotype_from_json

    try:
        learned = genotype_from_json(row.body_genome, row.learned_brain, f"individual {row.id}")
        body = embody(learned, develop_body(learned.body, config.brain))
    except (GenomeError, EmbodimentError) as error:
        raise StoreError(f"individual {row.id} cannot be replayed: {error}") from None
    controller = make_controller(body.brain, body.born_parameters())
    settings = config.episode
    if sample_hz is not None:
        settings = replace(settings, sample_hz=sample_hz)
    elif recorder is not None:
        settings = recording_settings(settings)
    outcome = run_episode(body.plan, controller, settings, recorder=recorder)
    return body.plan, outcome


class PrefixedRecorder:
    """Hands the simulator's episode to a RerunRecorder under a fixed entity prefix."""

    def __init__(self, recorder: RerunRecorder, prefix: str, genome_text: str) -> None:
        self.recorder, self.prefix, self.genome_text = recorder, prefix, genome_text

    def record_episode(
        self, plan: BodyPlan, outcome: Outcome, *, link_motions: np.ndarray | None = None
    ) -> None:
        self.recorder.record_episode(plan, outcome, link_motions=link_motions,
                                     prefix=self.prefix, genome_text=self.genome_text)


def genome_text(row: IndividualRow) -> str:
    """The individual's place, parents and genomes as text."""
    from ecosystem.runs.recorder import genome_json_text

    return (
        f"individual {row.id} (generation {row.generation}, parents {list(row.parents)})\n\n"
        f"body genome:\n{genome_json_text(row.body_genome)}\n\n"
        f"learned brain genome:\n{genome_json_text(row.learned_brain)}\n"
    )


def individual_prefix(individual_id: int) -> str:
    return f"individuals/{individual_id}"


def individual_title(row: IndividualRow) -> str:
    """A tab name: ``#17 gen 3 fitness 1.23``."""
    return f"#{row.id} gen {row.generation} fitness {row.fitness:.2f}"


@dataclass(frozen=True)
class Replay:
    """A replayed episode as a recorder receives it (``problem`` when there is none): what a
    worker process hands back to the one that records."""

    plan: BodyPlan | None
    outcome: Outcome | None
    link_motions: np.ndarray | None
    problem: str | None = None


class _Capture:
    """Keeps the link motions of the episode the simulator hands over."""

    def __init__(self) -> None:
        self.link_motions: np.ndarray | None = None

    def record_episode(
        self, plan: BodyPlan, outcome: Outcome, *, link_motions: np.ndarray | None = None
    ) -> None:
        self.link_motions = link_motions


def replayed(row: IndividualRow, config: EvolveConfig) -> Replay:
    """Re-simulate ``row`` at the recording rate (in any process: the result pickles)."""
    capture = _Capture()
    try:
        plan, outcome = replay_outcome(row, config, recorder=capture)
    except StoreError as error:
        return Replay(None, None, None, problem=str(error))
    return Replay(plan, outcome, capture.link_motions)


def replayed_all(rows: Sequence[IndividualRow], config: EvolveConfig,
                 executor: Executor | None = None) -> list[Replay]:
    """:func:`replayed` for every row, in parallel through ``executor`` when given."""
    if executor is None or len(rows) <= 1:
        return [replayed(row, config) for row in rows]
    return list(executor.map(replayed, rows, [config] * len(rows)))


def log_individual(
    recorder: RerunRecorder, row: IndividualRow, config: EvolveConfig,
    replay: Replay | None = None,
) -> tuple[str, ...] | None:
    """Log ``row`` into ``recorder`` under ``individuals/<id>`` (module doc), from ``replay``
    (re-simulated here without it); its joint names, or None when it cannot be replayed (then
    only a note is logged)."""
    import rerun as rr

    from ecosystem.runs.recorder import joint_names

    prefix = individual_prefix(row.id)
    recorder.stream.log(prefix, rr.Transform3D(
        translation=[row.slot * CELL_M, row.generation * CELL_M, 0.0]), static=True)
    parents = ", ".join(f"#{p}" for p in row.parents) or "none (random)"
    recorder.log_text(f"{prefix}/about", (
        f"# individual {row.id}\n\ngeneration {row.generation}, slot {row.slot}, parents "
        f"{parents}\n\nstored fitness **{row.fitness:.6g}** ({row.reason}), "
        f"{row.evaluations} evaluations in infancy"))
    replay = replayed(row, config) if replay is None else replay
    if replay.plan is None or replay.outcome is None:
        recorder.log_text(f"{prefix}/fitness", f"not replayable: {replay.problem}")
        return None
    outcome = replay.outcome
    recorder.record_episode(replay.plan, outcome, link_motions=replay.link_motions,
                            prefix=prefix, genome_text=genome_text(row))
    if row.curve:
        recorder.log_series(f"{prefix}/learning_curve", row.curve, timeline="evaluation",
                            name=f"individual {row.id}")
    return joint_names(outcome)


def _store_config(store: RunStore) -> EvolveConfig:
    return parse_config(store.config_toml, source=f"{store.directory}/config")


@contextmanager
def _refused_leaves_nothing(path: Path, store: RunStore) -> Iterator[None]:
    """A replay that fails removes the file it started (a file that was there stays) and names
    the run in its StoreError."""
    existed = path.exists()
    try:
        yield
    except BaseException as error:
        if not existed:
            path.unlink(missing_ok=True)
        if isinstance(error, StoreError) and str(store.directory) not in str(error):
            raise StoreError(f"{store.directory}: {error}") from None
        raise


def replay_individual(store: RunStore, row: IndividualRow, path: str | Path) -> dict[str, Any]:
    """Re-simulate a stored individual, record it to ``path``; a JSON-able report.

    The report has ``id``, ``stored_fitness``, ``replayed_fitness``, ``same_fitness`` (exact
    equality: episodes are deterministic), ``reason``, ``rrd`` and the episode ``summary``.
    """
    from ecosystem.runs.recorder import RerunRecorder

    config = _store_config(store)
    path = Path(path)
    with _refused_leaves_nothing(path, store), RerunRecorder(
        path, recording_id=f"{store.directory.name}-individual-{row.id}"
    ) as rec:
        _, outcome = replay_outcome(row, config,
                                    recorder=PrefixedRecorder(rec, "episode", genome_text(row)))
        if row.curve:
            rec.log_series("episode/learning_curve", row.curve, timeline="evaluation",
                           name="fitness")
    return replay_report(row, outcome, rrd=path)


def replay_report(row: IndividualRow, outcome: Outcome, **paths: Path) -> dict[str, Any]:
    """The JSON-able report of a replay; ``paths``: the files written (``rrd``, ``mp4``)."""
    return {
        "id": row.id,
        "stored_fitness": row.fitness,
        "replayed_fitness": float(outcome.fitness),
        "same_fitness": float(outcome.fitness) == row.fitness,
        "reason": outcome.reason,
        **{name: str(path) for name, path in paths.items()},
        "summary": outcome.summary(),
    }


def replay_individuals(
    store: RunStore, rows: Sequence[IndividualRow], path: str | Path, *, name: str,
    executor: Executor | None = None,
) -> dict[str, Any]:
    """Re-simulate ``rows`` into one file at ``path``, one entity per individual (module doc),
    opening on a tab per individual; a JSON-able report (``rrd``, ``ids``, ``not_replayable``)."""
    from ecosystem.runs.blueprints import individuals_blueprint
    from ecosystem.runs.recorder import RerunRecorder

    config = _store_config(store)
    path = Path(path)
    shown: list[tuple[str, str, Sequence[str]]] = []
    missing: list[int] = []
    with _refused_leaves_nothing(path, store), RerunRecorder(
        path, recording_id=f"{store.directory.name}-{name}", episode_layout=False
    ) as rec:
        log_view_coordinates(rec)
        for row, replay in zip(rows, replayed_all(rows, config, executor), strict=True):
            joints = log_individual(rec, row, config, replay)
            if joints is None:
                missing.append(row.id)
            else:
                shown.append((individual_prefix(row.id), individual_title(row), joints))
        rec.send_blueprint(individuals_blueprint(shown))
    return {"rrd": str(path), "ids": [row.id for row in rows], "not_replayable": missing}


def log_view_coordinates(recorder: RerunRecorder) -> None:
    import rerun as rr

    recorder.stream.log("individuals", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)


def rows_of_generation(store: RunStore, generation: int | None) -> list[IndividualRow]:
    """The individuals born in ``generation`` (all of them for None), by id; StoreError naming
    the run when there are none."""
    rows: Iterable[IndividualRow] = store.individuals()
    if generation is not None:
        rows = [row for row in rows if row.generation == generation]
    found = sorted(rows, key=lambda row: row.id)
    if not found:
        what = "individuals" if generation is None else f"individuals of generation {generation}"
        raise StoreError(f"{store.directory}: the run has no {what}")
    return found


__all__ = [
    "CELL_M",
    "PrefixedRecorder",
    "Replay",
    "genome_text",
    "individual_prefix",
    "individual_title",
    "log_individual",
    "log_view_coordinates",
    "replay_individual",
    "replay_individuals",
    "replay_outcome",
    "replay_report",
    "replayed",
    "replayed_all",
    "rows_of_generation",
]
