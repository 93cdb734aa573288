"""The learner registry: one entry per learner, saying what candidates it takes and how it is made.

Every list of learners and every dispatch on a learner's name is derived from :data:`REGISTRY`:
:data:`LEARNER_NAMES`, the learners by candidate kind (:data:`VECTOR_LEARNERS`,
:data:`CPPN_LEARNERS`, :data:`TABLE_LEARNERS`), :func:`learner_genome_kind` and
:func:`make_learner`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from genome.brain_genome import GenomeKind
from learners.annealing import SimulatedAnnealing
from learners.base import Learner, LearnerError
from learners.cmaes import CmaEsLearner
from learners.es import OnePlusOneEs
from learners.hillclimb import HillClimber
from learners.neat_learner import NeatLearner
from learners.power import PowerLearner
from learners.power_es import PowerEsLearner
from learners.spsa import SpsaLearner
from learners.surrogate import SurrogateLearner
from learners.table_ga import TableGA

LearnerFactory = Callable[..., Learner]
"""Makes a learner from its keyword arguments (:func:`make_learner`) and options."""


@dataclass(frozen=True, kw_only=True)
class LearnerEntry:
    """One learner: its name, the candidates it proposes and takes, and its factory.

    ``candidates`` is ``"vector"`` (float vectors; made from ``x0`` and ``bounds``), ``"cppn"``
    (CPPN genomes; made from ``cppn_config``, optionally ``seed_genome``) or ``"table"`` (integer
    lookup tables; made from ``x0``, a table, and integer ``bounds`` ``(0, n_values - 1)``).
    """

    name: str
    candidates: GenomeKind
    make: LearnerFactory


REGISTRY: dict[str, LearnerEntry] = {
    entry.name: entry
    for entry in (
        LearnerEntry(name=SpsaLearner.name, candidates="vector", make=SpsaLearner),
        LearnerEntry(name=PowerLearner.name, candidates="vector", make=PowerLearner),
        LearnerEntry(name=PowerEsLearner.name, candidates="vector", make=PowerEsLearner),
        LearnerEntry(name=OnePlusOneEs.name, candidates="vector", make=OnePlusOneEs),
        LearnerEntry(name=SimulatedAnnealing.name, candidates="vector", make=SimulatedAnnealing),
        LearnerEntry(name=HillClimber.name, candidates="vector", make=HillClimber),
        LearnerEntry(name=SurrogateLearner.name, candidates="vector", make=SurrogateLearner),
        LearnerEntry(name=CmaEsLearner.name, candidates="vector", make=CmaEsLearner),
        LearnerEntry(name=NeatLearner.name, candidates="cppn", make=NeatLearner),
        LearnerEntry(name=TableGA.name, candidates="table", make=TableGA),
    )
}
"""Every ask/tell learner by name, in the order of the documentation."""


def _named(candidates: GenomeKind) -> tuple[str, ...]:
    return tuple(name for name, entry in REGISTRY.items() if entry.candidates == candidates)


LEARNER_NAMES: tuple[str, ...] = tuple(REGISTRY)
"""Every learner's registry name, in the order of the documentation."""

VECTOR_LEARNERS: tuple[str, ...] = _named("vector")
"""The learners over float vectors."""

CPPN_LEARNERS: tuple[str, ...] = _named("cppn")
"""The learners that evolve CPPN genomes."""

TABLE_LEARNERS: tuple[str, ...] = _named("table")
"""The learners over integer lookup tables."""

_ARGUMENTS: dict[GenomeKind, tuple[str, ...]] = {
    "vector": ("x0", "bounds", "rng"),
    "cppn": ("cppn_config", "rng"),
    "table": ("x0", "bounds", "rng"),
}
"""The arguments every learner of a candidate kind requires."""


def learner_entry(name: str) -> LearnerEntry:
    """The registry entry of learner ``name``; LearnerError (listing the known ones) if unknown."""
    if name not in REGISTRY:
        raise LearnerError(f"unknown learner {name!r} (known: {', '.join(LEARNER_NAMES)})")
    return REGISTRY[name]


def learner_genome_kind(name: str) -> GenomeKind:
    """What ``name`` proposes: ``"cppn"`` genomes, ``"table"`` entries or ``"vector"``
    parameters; LearnerError if unknown."""
    return learner_entry(name).candidates


def make_learner(name: str, **arguments: Any) -> Learner:
    """The learner ``name`` built from its arguments (:class:`LearnerEntry`), ``rng`` and its
    options.

    Raises :class:`LearnerError` for an unknown name (listing the known ones), missing or
    wrong arguments, and bad options (naming the option).
    """
    entry = learner_entry(name)
    if entry.candidates != "cppn" and "cppn_config" in arguments:
        raise LearnerError(f"learner {name!r} takes x0 and bounds, not cppn_config")
    missing = [key for key in _ARGUMENTS[entry.candidates] if key not in arguments]
    if missing:
        raise LearnerError(f"learner {name!r}: missing argument {missing[0]!r}")
    return entry.make(**arguments)

