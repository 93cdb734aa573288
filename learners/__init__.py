"""Learners behind one ask/tell interface (maximizing); see :mod:`learners.base` for the contract.

``make_learner(name, x0=..., bounds=..., rng=..., **options)`` builds a learner by name;
:data:`LEARNER_NAMES` lists them in a stable order. :func:`learner_genome_kind` says what
candidates a learner proposes: ``"vector"`` learners take ``x0`` and ``bounds``, ``"cppn"``
learners (NEAT) take ``cppn_config=...`` (and optionally ``seed_genome=...``) instead;
``"table"`` learners (the lookup-table GA) take ``x0`` (a table) and integer ``bounds``
``(0, n_values - 1)`` and propose integer tables.

Learners that learn online, step by step during a life (cooperative Q-learning), follow
:class:`learners.online.OnlineLearner` instead of ask/tell (``coop-q``, made by
:mod:`learners.coop_q`).
"""

from __future__ import annotations

from typing import Any

from genome.brain_genome import GenomeKind
from learners import (  # noqa: F401  (importing registers every learner)
    annealing,
    cmaes,
    es,
    hillclimb,
    neat_learner,
    power,
    spsa,
    surrogate,
    table_ga,
)
from learners.base import REGISTRY, Best, Learner, LearnerError, load_state, save_state

LEARNER_NAMES: tuple[str, ...] = (
    "spsa",
    "power",
    "power-es",
    "es",
    "annealing",
    "hillclimb",
    "surrogate",
    "cmaes",
    "neat",
    "ga",
)
"""Every learner's registry name, in the order of the documentation."""

CPPN_LEARNERS: tuple[str, ...] = ("neat",)
"""The learners that evolve CPPN genomes."""

TABLE_LEARNERS: tuple[str, ...] = ("ga",)
"""The learners over integer lookup tables."""

VECTOR_LEARNERS: tuple[str, ...] = tuple(
    n for n in LEARNER_NAMES if n not in CPPN_LEARNERS and n not in TABLE_LEARNERS
)
"""The learners over float vectors."""

_ARGUMENTS: dict[GenomeKind, tuple[str, ...]] = {
    "vector": ("x0", "bounds", "rng"),
    "cppn": ("cppn_config", "rng"),
    "table": ("x0", "bounds", "rng"),
}


def learner_genome_kind(name: str) -> GenomeKind:
    """What ``name`` proposes: ``"cppn"`` genomes, ``"table"`` entries or ``"vector"``
    parameters; LearnerError if unknown."""
    if name not in REGISTRY:
        raise LearnerError(f"unknown learner {name!r} (known: {', '.join(LEARNER_NAMES)})")
    if name in CPPN_LEARNERS:
        return "cppn"
    return "table" if name in TABLE_LEARNERS else "vector"


def make_learner(name: str, **arguments: Any) -> Learner:
    """The learner ``name`` built from ``x0``, ``bounds``, ``rng`` and its options.

    Raises :class:`LearnerError` for an unknown name (listing the known ones), missing or
    wrong arguments, and bad options (naming the option).
    """
    kind = learner_genome_kind(name)
    required = _ARGUMENTS[kind]
    if kind != "cppn" and "cppn_config" in arguments:
        raise LearnerError(f"learner {name!r} takes x0 and bounds, not cppn_config")
    missing = [key for key in required if key not in arguments]
    if missing:
        raise LearnerError(f"learner {name!r}: missing argument {missing[0]!r}")
    return REGISTRY[name](**arguments)


__all__ = [
    "CPPN_LEARNERS",
    "LEARNER_NAMES",
    "REGISTRY",
    "TABLE_LEARNERS",
    "VECTOR_LEARNERS",
    "Best",
    "Learner",
    "LearnerError",
    "learner_genome_kind",
    "load_state",
    "make_learner",
    "save_state",
]
