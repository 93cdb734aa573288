"""One individual's life: conception record, random streams, and :func:`live` (the worker task).

An individual is *conceived* in the run's main process (:class:`Conception`: its id, its place in
the run, its parents and its genotype as JSON) and *lives* in a worker (:func:`live`): its body
genome develops into a body plan, its brain genome is expressed as a brain, it learns in infancy
(unless the run is darwinian) and the result comes back as a :class:`~ecosystem.experiment.store.
IndividualRow`, which the main process commits.

**Randomness.** Every random draw of an individual comes from its own stream,
``SeedSequence(root_seed).spawn(...)[generation].spawn(...)[slot].spawn(...)[subsystem]``, built
directly as ``SeedSequence(root_seed, spawn_key=(generation, slot, subsystem))`` (the same
sequence; see :func:`rng_for`). The streams depend on nothing but the seed and the individual's
place, so a run gives the same individuals whatever the executor, the number of workers, the order
in which workers finish, or how often it was killed and resumed.

**Failure is data.** A body that does not develop (reason ``develop: ...``), a brain that cannot
be made for it (``brain: ...``, e.g. no active joint), a learner that cannot start
(``learner: ...``) or a life whose simulation or learning raises one of the packages' errors
(``life: ...``) gets fitness 0 and the reason; the run goes on. Invalid episodes (NaN, flung
bodies) are not failures of the life: the simulator gives them fitness 0 with their reason.
"""

from __future__ import annotations

import json
import time
from concurrent.futures import Executor
from dataclasses import dataclass
from enum import IntEnum
from typing import Any

import numpy as np

from ecosystem.experiment.config import (
    BrainConfig,
    EpisodeConfig,
    InfancyConfig,
    Inheritance,
    is_cppn_brain_name,
)
from ecosystem.experiment.store import IndividualRow
from genome.errors import TolError
from genome.vector import VectorGenome, vector_from_dict, vector_to_dict


class Stream(IntEnum):
    """The subsystems of one individual, each with its own random stream."""

    CONCEPTION = 0
    """Parent selection and variation (main process)."""
    BRAIN_INIT = 1
    """Fresh brain values: random initial brains, values for joints no parent had."""
    LEARNER = 2
    """The infancy learner."""


def rng_for(root_seed: int, generation: int, slot: int, stream: Stream) -> np.random.Generator:
    """The generator of ``stream`` for the individual at (``generation``, ``slot``).

    Equal to ``default_rng(SeedSequence(root_seed).spawn(g + 1)[g].spawn(s + 1)[s]
    .spawn(k + 1)[k])`` for ``g, s, k = generation, slot, stream``.
    """
    sequence = np.random.SeedSequence(root_seed, spawn_key=(generation, slot, int(stream)))
    return np.random.default_rng(sequence)


@dataclass(frozen=True, kw_only=True)
class Conception:
    """A conceived individual, before it lives. ``brain_json`` is its brain genome as born."""

    id: int
    generation: int
    slot: int
    parents: tuple[int, ...]
    born_at: float
    body_json: str
    brain_json: str


@dataclass(frozen=True, kw_only=True)
class LifeSettings:
    """What a worker needs to let any individual of a run live (picklable)."""

    root_seed: int
    inheritance: Inheritance
    brain: BrainConfig
    infancy: InfancyConfig
    episode: EpisodeConfig


# ----------------------------------------------------------------------- brain genomes

BrainGenome = Any
"""A :class:`genome.vector.VectorGenome` (direct brains) or a :class:`genome.cppn.CppnGenome`."""


def brain_to_json(genome: BrainGenome) -> str:
    """JSON text of a brain genome (``"kind": "vector"`` or ``"kind": "cppn"``)."""
    if isinstance(genome, VectorGenome):
        return json.dumps(vector_to_dict(genome))
    return json.dumps({"kind": "cppn", "cppn": genome.to_dict()})


def brain_from_json(text: str, source: str = "<brain genome>") -> BrainGenome:
    from genome.errors import GenomeError

    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise GenomeError(f"{source}: not valid JSON ({error})") from None
    if isinstance(data, dict) and data.get("kind") == "cppn":
        from genome.cppn import CppnGenome

        return CppnGenome.from_dict(data.get("cppn") or {}, source=source)
    return vector_from_dict(data, source)


# ----------------------------------------------------------------------- the life


def episode_settings(config: EpisodeConfig) -> Any:
    """The simulator's ``EpisodeSettings`` for an episode config."""
    from ecosystem.sim.episode import EpisodeSettings

    return EpisodeSettings(
        seconds=config.seconds,
        settle_s=config.settle_s,
        timestep_s=config.timestep_s,
        steps_per_control=config.steps_per_control,
        fitness=config.fitness,
    )


@dataclass(frozen=True, kw_only=True)
class Embodiment:
    """A developed individual: its body plan, its brain, and its born brain genome."""

    plan: Any
    brain: Any
    born: BrainGenome

    def born_parameters(self) -> Any:
        """What the born brain evaluates: a parameter vector, or the CPPN genome itself."""
        if isinstance(self.born, VectorGenome):
            names = self.brain.parameter_names()
            return self.born.express(names, self.brain.initial_parameters())
        return self.born


class EmbodimentError(TolError):
    """An individual could not be embodied; the message starts with the stage that failed
    (``develop:`` or ``brain:``)."""


def embody(body_json: str, brain_json: str, brain: BrainConfig) -> Embodiment:
    """Develop the body genome and make the brain for it; EmbodimentError naming the stage."""
    from bodies.develop import develop
    from brains import make_brain
    from genome.serialize import body_from_json

    try:
        plan = develop(body_from_json(body_json, source="body genome"))
    except TolError as error:  # GenomeError, BodyError
        raise EmbodimentError(f"develop: {error}") from error
    try:
        spec = make_brain(brain.name, plan, **brain.options)
        born = brain_from_json(brain_json)
    except TolError as error:  # BrainError, GenomeError
        raise EmbodimentError(f"brain: {error}") from error
    return Embodiment(plan=plan, brain=spec, born=born)


def live(
    conception: Conception, settings: LifeSettings, executor: Executor | None = None
) -> IndividualRow:
    """Develop, learn (infancy) and evaluate one individual; the row to store.

    ``executor`` runs the episodes of each learner batch in parallel (None: in this process).
    """
    started = time.perf_counter()
    try:
        body = embody(conception.body_json, conception.brain_json, settings.brain)
    except EmbodimentError as error:
        return _failed(conception, str(error), started)
    descriptors = describe(body.plan)
    try:
        if settings.inheritance == "darwinian" or _parameter_count(body) == 0:
            return _evaluated_as_born(conception, body, settings, descriptors, started)
        return _learned(conception, body, settings, descriptors, started, executor)
    except TolError as error:  # SimError, BrainError, LearnerError: this body's life failed
        return _failed(conception, f"life: {type(error).__name__}: {error}", started, descriptors)


def _parameter_count(body: Embodiment) -> int:
    if isinstance(body.born, VectorGenome):
        return int(body.brain.n_parameters)
    return len(body.plan.active_joints)


def describe(plan: Any) -> dict[str, float]:
    """Body descriptors stored with the individual (counts, mass in kg)."""
    return {
        "modules": float(len(plan.modules)),
        "active_joints": float(len(plan.active_joints)),
        "mass_kg": float(plan.mass_kg),
        "pruned_genes": float(plan.pruned_genes),
    }


def _evaluated_as_born(
    conception: Conception,
    body: Embodiment,
    settings: LifeSettings,
    descriptors: dict[str, float],
    started: float,
) -> IndividualRow:
    from ecosystem.life.evaluation import EvaluationTask, evaluate

    task = EvaluationTask(
        plan=body.plan,
        brain=body.brain,
        parameters=body.born_parameters(),
        episode=episode_settings(settings.episode),
    )
    outcome = evaluate(task)
    fitness = float(outcome.fitness)
    return _row(
        conception,
        learned_brain=conception.brain_json,
        fitness=fitness,
        initial_fitness=fitness,
        curve=(fitness,),
        reason=str(outcome.reason),
        wall_s=time.perf_counter() - started,
        descriptors=descriptors,
        terms={k: float(v) for k, v in outcome.terms.items()},
    )


def _learned(
    conception: Conception,
    body: Embodiment,
    settings: LifeSettings,
    descriptors: dict[str, float],
    started: float,
    executor: Executor | None,
) -> IndividualRow:
    from ecosystem.life.infancy import learn

    initial = body.born_parameters()
    try:
        learner = make_infancy_learner(body, initial, settings, conception)
    except TolError as error:
        return _failed(conception, f"learner: {error}", started, descriptors)
    result = learn(
        body.plan,
        body.brain,
        learner,
        evaluations=settings.infancy.evaluations,
        episode=episode_settings(settings.episode),
        executor=executor,
        initial=initial,
    )
    learned = learned_genome(body, result.best_parameters)
    outcome = result.best_outcome
    return _row(
        conception,
        learned_brain=brain_to_json(learned),
        fitness=float(result.best_fitness),
        initial_fitness=float(result.initial_fitness),
        curve=tuple(float(v) for v in result.curve),
        reason=str(outcome.reason) if outcome is not None else "ok",
        wall_s=time.perf_counter() - started,
        descriptors=descriptors,
        terms={k: float(v) for k, v in outcome.terms.items()} if outcome is not None else {},
    )


def make_infancy_learner(
    body: Embodiment, initial: Any, settings: LifeSettings, conception: Conception
) -> Any:
    """The configured learner, started from the born brain, on the individual's LEARNER stream.

    Its options are infancy's tuned defaults for the (learner, brain) pair, overridden by
    ``infancy.options``.
    """
    from ecosystem.life.infancy import default_options
    from learners import make_learner

    rng = rng_for(settings.root_seed, conception.generation, conception.slot, Stream.LEARNER)
    options = {
        **default_options(settings.infancy.learner, settings.brain.name),
        **settings.infancy.options,
    }
    if isinstance(body.born, VectorGenome):
        return make_learner(
            settings.infancy.learner, x0=initial, bounds=body.brain.bounds(), rng=rng, **options
        )
    return make_learner(
        settings.infancy.learner,
        rng=rng,
        cppn_config=body.brain.cppn_config,
        seed_genome=initial,
        **options,
    )


def learned_genome(body: Embodiment, best_parameters: Any) -> BrainGenome:
    """The learned brain as a genome: named values for a direct brain, the CPPN for a CPPN one."""
    if isinstance(body.born, VectorGenome):
        return VectorGenome.from_arrays(body.brain.parameter_names(), best_parameters)
    return best_parameters


def _failed(
    conception: Conception,
    reason: str,
    started: float,
    descriptors: dict[str, float] | None = None,
) -> IndividualRow:
    return _row(
        conception,
        learned_brain=conception.brain_json,
        fitness=0.0,
        initial_fitness=0.0,
        curve=(),
        reason=reason,
        wall_s=time.perf_counter() - started,
        descriptors=descriptors or {},
        terms={},
    )


def _row(conception: Conception, **life: Any) -> IndividualRow:
    return IndividualRow(
        id=conception.id,
        generation=conception.generation,
        slot=conception.slot,
        parents=conception.parents,
        born_at=conception.born_at,
        finished_at=time.time(),
        body_genome=conception.body_json,
        brain_genome=conception.brain_json,
        evaluations=len(life["curve"]),
        **life,
    )


__all__ = [
    "BrainGenome",
    "Conception",
    "Embodiment",
    "EmbodimentError",
    "LifeSettings",
    "Stream",
    "brain_from_json",
    "brain_to_json",
    "describe",
    "embody",
    "episode_settings",
    "is_cppn_brain_name",
    "learned_genome",
    "live",
    "make_infancy_learner",
    "rng_for",
]
