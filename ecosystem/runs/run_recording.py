"""Run recordings (``RUN/run.rrd``) and replays of stored individuals, through Rerun.

Layout of a run recording (one ``.rrd``, written by :func:`write_run_recording` at the end of a
run, from the database alone):

* ``population/best``, ``population/mean``, ``population/median``, ``population/diversity`` and
  ``population/evaluations`` (cumulative episodes): one scalar per generation on the
  ``generation`` timeline;
* ``individuals/fitness``: every individual's fitness as points at its birth generation;
* ``lineage``: a directed graph, one node per individual (label: id and fitness, placed by
  generation and slot) and one edge per parent -> child;
* ``generations/<g>/best/...``: the episode of generation ``g``'s best individual, re-simulated
  with its learned brain (the simulator is deterministic, so it is the episode that earned the
  stored fitness), in the layout of :mod:`ecosystem.runs.recorder` (body, trajectory, joints,
  fitness, genome) and sampled at :data:`ecosystem.sim.recording.RECORDING_SAMPLE_HZ`;
  ``generations/<g>/best/learning_curve`` is its infancy curve;
* ``run/summary``: the config and the table of generations as text.

:func:`replay_individual` re-simulates one stored individual and records it the same way.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from bodies.plan import BodyPlan
from ecosystem.experiment.config import EvolveConfig, config_to_toml, parse_config
from ecosystem.experiment.store import GenerationRow, IndividualRow, RunStore, StoreError
from ecosystem.sim.outcome import Outcome
from ecosystem.sim.recording import EpisodeRecorder

if TYPE_CHECKING:
    from ecosystem.runs.recorder import RerunRecorder

NODE_SPACING = 100.0
"""Graph-view distance between lineage nodes (generations down, slots across)."""


def replay_outcome(
    row: IndividualRow, config: EvolveConfig, recorder: EpisodeRecorder | None = None
) -> tuple[BodyPlan, Outcome]:
    """Re-simulate ``row`` with its learned brain: (body plan, episode Outcome).

    With a ``recorder`` the episode is sampled at the recording rate (same physics, same fitness).
    StoreError if the individual never had a body (its development failed).
    """
    from ecosystem.life.evaluation import make_controller
    from ecosystem.life.individual import EmbodimentError, embody
    from ecosystem.sim.episode import recording_settings, run_episode

    try:
        body = embody(row.body_genome, row.learned_brain, config.brain)
    except EmbodimentError as error:
        raise StoreError(f"individual {row.id} cannot be replayed: {error}") from None
    controller = make_controller(body.brain, body.born_parameters())
    settings = config.episode
    if recorder is not None:
        settings = recording_settings(settings)
    outcome = run_episode(body.plan, controller, settings, recorder=recorder)
    return body.plan, outcome


class _PrefixedRecorder:
    """Hands the simulator's episode to a RerunRecorder under a fixed entity prefix."""

    def __init__(self, recorder: RerunRecorder, prefix: str, genome_text: str) -> None:
        self.recorder, self.prefix, self.genome_text = recorder, prefix, genome_text

    def record_episode(
        self, plan: BodyPlan, outcome: Outcome, *, link_motions: np.ndarray | None = None
    ) -> None:
        self.recorder.record_episode(plan, outcome, link_motions=link_motions,
                                     prefix=self.prefix, genome_text=self.genome_text)


def _genome_text(row: IndividualRow) -> str:
    from ecosystem.runs.recorder import genome_json_text

    return (
        f"individual {row.id} (generation {row.generation}, parents {list(row.parents)})\n\n"
        f"body genome:\n{genome_json_text(row.body_genome)}\n\n"
        f"learned brain genome:\n{genome_json_text(row.learned_brain)}\n"
    )


def replay_individual(store: RunStore, row: IndividualRow, path: str | Path) -> dict[str, Any]:
    """Re-simulate a stored individual, record it to ``path``; a JSON-able report.

    The report has ``id``, ``stored_fitness``, ``replayed_fitness``, ``same_fitness`` (exact
    equality: episodes are deterministic), ``reason``, ``rrd`` and the episode ``summary``.
    """
    from ecosystem.runs.recorder import RerunRecorder

    config = parse_config(store.config_toml, source=f"{store.directory}/config")
    existed = Path(path).exists()
    try:
        with RerunRecorder(path, recording_id=f"{store.directory.name}-individual-{row.id}") as rec:
            recorder = _PrefixedRecorder(rec, "episode", _genome_text(row))
            _, outcome = replay_outcome(row, config, recorder=recorder)
            if row.curve:
                rec.log_series("episode/learning_curve", row.curve, timeline="evaluation",
                               name="fitness")
    except BaseException as error:
        if not existed:  # a refused replay leaves no partial recording behind
            Path(path).unlink(missing_ok=True)
        if isinstance(error, StoreError) and str(store.directory) not in str(error):
            raise StoreError(f"{store.directory}: {error}") from None
        raise
    return {
        "id": row.id,
        "stored_fitness": row.fitness,
        "replayed_fitness": float(outcome.fitness),
        "same_fitness": float(outcome.fitness) == row.fitness,
        "reason": outcome.reason,
        "rrd": str(path),
        "summary": outcome.summary(),
    }


def write_run_recording(store: RunStore, config: EvolveConfig, path: str | Path) -> Path:
    """Write the run recording of everything stored in ``store`` (layout in the module doc)."""
    from ecosystem.runs.recorder import RerunRecorder

    path = Path(path)
    generations = store.generations()
    rows = {row.id: row for row in store.individuals()}
    recording_id = f"{config.experiment.name}-{config.experiment.seed}-{store.directory.name}"
    partial = path.with_name(f".{path.name}.partial")  # a kill never leaves half a recording
    with RerunRecorder(partial, recording_id=recording_id) as recorder:
        _log_statistics(recorder, generations)
        _log_individuals(recorder, list(rows.values()))
        _log_lineage(recorder, list(rows.values()))
        recorder.log_text("run/summary", _summary_text(config, generations))
        if config.recording.best_episodes:
            for generation in generations:
                _log_best_episode(recorder, config, generation, rows[generation.best_id])
    partial.replace(path)
    return path


def _log_statistics(recorder: RerunRecorder, generations: list[GenerationRow]) -> None:
    if not generations:
        return
    steps = np.array([g.generation for g in generations], dtype=np.int64)
    for name in ("best", "mean", "median", "diversity", "evaluations"):
        values = [float(getattr(g, name)) for g in generations]
        recorder.log_series(f"population/{name}", values, timeline="generation", steps=steps,
                            name=name)


def _log_individuals(recorder: RerunRecorder, rows: list[IndividualRow]) -> None:
    import rerun as rr

    if not rows:
        return
    recorder.stream.send_columns(
        "individuals/fitness",
        indexes=[rr.TimeColumn("generation", sequence=np.array([r.generation for r in rows]))],
        columns=rr.Scalars.columns(scalars=np.array([r.fitness for r in rows], dtype=float)),
    )
    recorder.stream.log("individuals/fitness", rr.SeriesPoints(names="individual"), static=True)


def _log_lineage(recorder: RerunRecorder, rows: list[IndividualRow]) -> None:
    import rerun as rr

    if not rows:
        return
    recorder.stream.log(
        "lineage",
        rr.GraphNodes(
            node_ids=[str(r.id) for r in rows],
            labels=[f"{r.id}: {r.fitness:.2f}" for r in rows],
            positions=[(r.slot * NODE_SPACING, r.generation * NODE_SPACING) for r in rows],
        ),
        rr.GraphEdges(
            edges=[(str(p), str(r.id)) for r in rows for p in dict.fromkeys(r.parents)],
            graph_type="directed",
        ),
        static=True,
    )


def _log_best_episode(
    recorder: RerunRecorder, config: EvolveConfig, generation: GenerationRow, row: IndividualRow
) -> None:
    prefix = f"generations/{generation.generation}/best"
    try:
        replay_outcome(row, config, recorder=_PrefixedRecorder(recorder, prefix, _genome_text(row)))
    except StoreError as error:
        recorder.log_text(prefix, f"not replayable: {error}")
        return
    if row.curve:
        recorder.log_series(f"{prefix}/learning_curve", row.curve, timeline="evaluation",
                            name=f"individual {row.id}")


def _summary_text(config: EvolveConfig, generations: list[GenerationRow]) -> str:
    lines = ["| generation | births | evaluations | best | mean | median | diversity | best id |",
             "|---|---|---|---|---|---|---|---|"]
    lines += [
        f"| {g.generation} | {g.births} | {g.evaluations} | {g.best:.3f} | {g.mean:.3f} | "
        f"{g.median:.3f} | {g.diversity:.3f} | {g.best_id} |"
        for g in generations
    ]
    return "\n".join(["## config", "```toml", config_to_toml(config), "```", "## generations",
                      *lines])


__all__ = ["replay_individual", "replay_outcome", "write_run_recording"]
