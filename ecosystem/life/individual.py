"""One individual's life: conception record, random streams, and :func:`live` (the worker task).

An individual is *conceived* in the run's main process (:class:`Conception`: its id, its place in
the run, its parents, its :class:`~genome.genotype.Genotype` and the :class:`Development` of its
body genome into a body plan with the brain made for it, the one development of its life) and
*lives* in a worker (:func:`live`): its brain genome is expressed on that brain, it learns in
infancy (unless the run is darwinian) and the result comes back as a :class:`~ecosystem.
experiment.run_rows.IndividualRow`, which the main process commits. The genotype becomes JSON text
only there, in the row (and in an infancy checkpoint).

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

import time
from concurrent.futures import Executor
from dataclasses import dataclass, field
from enum import IntEnum
from functools import cached_property

import numpy as np

from bodies.plan import BodyPlan
from brains.base import Brain, Candidate
from ecosystem.experiment.config import BrainConfig, InfancyConfig, Inheritance
from ecosystem.experiment.run_rows import IndividualRow
from ecosystem.life.life_checkpoint import LifeCheckpoint
from ecosystem.sim.episode import EpisodeSettings
from genome.body_encoding import AnyBodyGenome
from genome.brain_genome import BrainGenome, brain_genome_to_json
from genome.errors import TolError
from genome.genotype import Genotype, genotype_to_json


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
class DevelopedBody:
    """A body plan and the brain made for it."""

    plan: BodyPlan
    brain: Brain


@dataclass(frozen=True, kw_only=True)
class DevelopmentFailure:
    """Why a body genome has no life: ``reason`` starts with the stage that failed (``develop:``
    or ``brain:``)."""

    reason: str


Development = DevelopedBody | DevelopmentFailure
"""What a body genome developed into (:func:`develop_body`)."""


def develop_body(body: AnyBodyGenome, brain: BrainConfig) -> Development:
    """Develop ``body`` into a body plan and make the configured brain for it."""
    from bodies.develop import develop
    from brains import make_brain

    try:
        plan = develop(body)
    except TolError as error:  # GenomeError, BodyError
        return DevelopmentFailure(reason=f"develop: {error}")
    try:
        return DevelopedBody(plan=plan, brain=make_brain(brain.name, plan, **brain.options))
    except TolError as error:  # BrainError
        return DevelopmentFailure(reason=f"brain: {error}")


@dataclass(frozen=True, kw_only=True)
class Conception:
    """A conceived individual, before it lives: its genotype as born, and the development of its
    body genome (made once, at conception)."""

    id: int
    generation: int
    slot: int
    parents: tuple[int, ...]
    born_at: float
    genotype: Genotype
    development: Development = field(compare=False, repr=False)

    @cached_property
    def genotype_json(self) -> tuple[str, str]:
        """The JSON texts of its body and brain genomes, as the store keeps them."""
        return genotype_to_json(self.genotype)


@dataclass(frozen=True, kw_only=True)
class LifeSettings:
    """What a worker needs to let any individual of a run live (picklable)."""

    root_seed: int
    inheritance: Inheritance
    brain: BrainConfig
    infancy: InfancyConfig
    episode: EpisodeSettings


# ----------------------------------------------------------------------- the life


@dataclass(frozen=True, kw_only=True)
class Embodiment:
    """A developed individual: its body plan, its brain, and its born brain genome."""

    plan: BodyPlan
    brain: Brain
    born: BrainGenome

    def born_parameters(self) -> Candidate:
        """What the born brain evaluates (:meth:`brains.base.Brain.born_candidate`)."""
        return self.brain.born_candidate(self.born)


class EmbodimentError(TolError):
    """An individual could not be embodied; the message starts with the stage that failed
    (``develop:`` or ``brain:``)."""


def embody(genotype: Genotype, development: Development) -> Embodiment:
    """The individual of ``genotype`` on its developed body; EmbodimentError naming the stage
    when the body did not develop or has no brain."""
    if isinstance(development, DevelopmentFailure):
        raise EmbodimentError(development.reason)
    return Embodiment(plan=development.plan, brain=development.brain, born=genotype.brain)


def live(
    conception: Conception,
    settings: LifeSettings,
    executor: Executor | None = None,
    *,
    resume: LifeCheckpoint | None = None,
    pause_at: int | None = None,
) -> IndividualRow | LifeCheckpoint:
    """Embody (on the body developed at conception), learn (infancy) and evaluate one
    individual; the row to store.

    ``executor`` runs the episodes of each learner batch in parallel (None: in this process).
    With ``pause_at`` the infancy stops at its first checkpoint holding at least that many
    evaluations and the life returns it (a :class:`~ecosystem.life.life_checkpoint.
    LifeCheckpoint`); ``resume`` goes on from one. A chain of parts gives the row of one
    uninterrupted life (:mod:`ecosystem.life.life_checkpoint`).
    """
    started = time.perf_counter() - (resume.wall_s if resume is not None else 0.0)
    try:
        body = embody(conception.genotype, conception.development)
    except EmbodimentError as error:
        return _failed(conception, str(error), started)
    descriptors = describe(body.plan)
    try:
        if settings.inheritance == "darwinian" or body.brain.n_parameters == 0:
            return _evaluated_as_born(conception, body, settings, descriptors, started)
        return _learned(conception, body, settings, descriptors, started, executor,
                        resume=resume, pause_at=pause_at)
    except TolError as error:  # SimError, BrainError, LearnerError: this body's life failed
        return _failed(conception, f"life: {type(error).__name__}: {error}", started, descriptors)


def describe(plan: BodyPlan) -> dict[str, float]:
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
        episode=settings.episode,
    )
    outcome = evaluate(task)
    fitness = float(outcome.fitness)
    return _row(
        conception,
        learned_brain=conception.genotype_json[1],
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
    *,
    resume: LifeCheckpoint | None,
    pause_at: int | None,
) -> IndividualRow | LifeCheckpoint:
    from ecosystem.life.infancy import learn_part
    from ecosystem.life.learner_setup import make_infancy_learner
    from ecosystem.life.learning import InfancyCheckpoint

    try:
        setup = make_infancy_learner(
            settings.infancy.learner,
            body.brain,
            rng=rng_for(settings.root_seed, conception.generation, conception.slot, Stream.LEARNER),
            start_rng=rng_for(
                settings.root_seed, conception.generation, conception.slot, Stream.BRAIN_INIT
            ),
            x0=body.born_parameters(),
            options=settings.infancy.options,
            evaluations=settings.infancy.evaluations,
        )
    except TolError as error:
        return _failed(conception, f"learner: {error}", started, descriptors)
    result = learn_part(
        body.plan,
        setup.brain,
        setup.learner,
        evaluations=settings.infancy.evaluations,
        episode=settings.episode,
        executor=executor,
        initial=setup.initial,
        resume=resume.infancy if resume is not None else None,
        pause_at=pause_at if pause_at is not None else settings.infancy.evaluations,
    )
    if isinstance(result, InfancyCheckpoint):
        body_json, brain_json = conception.genotype_json
        return LifeCheckpoint(
            individual_id=conception.id,
            body_json=body_json,
            brain_json=brain_json,
            infancy=result,
            wall_s=time.perf_counter() - started,
        )
    learned = setup.brain.learned_genome(result.best_parameters)
    outcome = result.best_outcome
    return _row(
        conception,
        learned_brain=brain_genome_to_json(learned),
        fitness=float(result.best_fitness),
        initial_fitness=float(result.initial_fitness),
        curve=tuple(float(v) for v in result.curve),
        reason=str(outcome.reason) if outcome is not None else "ok",
        wall_s=time.perf_counter() - started,
        descriptors=descriptors,
        terms={k: float(v) for k, v in outcome.terms.items()} if outcome is not None else {},
    )


def _failed(
    conception: Conception,
    reason: str,
    started: float,
    descriptors: dict[str, float] | None = None,
) -> IndividualRow:
    return _row(
        conception,
        learned_brain=conception.genotype_json[1],
        fitness=0.0,
        initial_fitness=0.0,
        curve=(),
        reason=reason,
        wall_s=time.perf_counter() - started,
        descriptors=descriptors or {},
        terms={},
    )


def _row(
    conception: Conception,
    *,
    learned_brain: str,
    fitness: float,
    initial_fitness: float,
    curve: tuple[float, ...],
    reason: str,
    wall_s: float,
    descriptors: dict[str, float],
    terms: dict[str, float],
) -> IndividualRow:
    body_json, brain_json = conception.genotype_json
    return IndividualRow(
        id=conception.id,
        generation=conception.generation,
        slot=conception.slot,
        parents=conception.parents,
        born_at=conception.born_at,
        finished_at=time.time(),
        body_genome=body_json,
        brain_genome=brain_json,
        evaluations=len(curve),
        learned_brain=learned_brain,
        fitness=fitness,
        initial_fitness=initial_fitness,
        curve=curve,
        reason=reason,
        wall_s=wall_s,
        descriptors=descriptors,
        terms=terms,
    )


__all__ = [
    "Conception",
    "DevelopedBody",
    "Development",
    "DevelopmentFailure",
    "Embodiment",
    "EmbodimentError",
    "LifeSettings",
    "Stream",
    "describe",
    "develop_body",
    "embody",
    "live",
    "rng_for",
]
