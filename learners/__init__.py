"""Learners behind one ask/tell interface (maximizing); see :mod:`learners.base` for the contract.

``make_learner(name, x0=..., bounds=..., rng=..., **options)`` builds a learner by name from its
entry in :data:`REGISTRY` (:mod:`learners.registry`), which says what candidates it proposes
(:func:`learner_genome_kind`): ``"vector"`` learners take ``x0`` and ``bounds``, ``"cppn"``
learners (NEAT) take ``cppn_config=...`` (and optionally ``seed_genome=...``) instead;
``"table"`` learners (the lookup-table GA) take ``x0`` (a table) and integer ``bounds``
``(0, n_values - 1)`` and propose integer tables. :data:`LEARNER_NAMES` lists them in a stable
order.

Learners that learn online, step by step during a life (cooperative Q-learning), follow
:class:`learners.online.OnlineLearner` instead of ask/tell (``coop-q``, made by
:mod:`learners.coop_q`).
"""

from __future__ import annotations

from learners.base import Best, Learner, LearnerError, load_state, save_state
from learners.registry import (
    CPPN_LEARNERS,
    LEARNER_NAMES,
    REGISTRY,
    TABLE_LEARNERS,
    VECTOR_LEARNERS,
    LearnerEntry,
    learner_entry,
    learner_genome_kind,
    make_learner,
)

__all__ = [
    "CPPN_LEARNERS",
    "LEARNER_NAMES",
    "REGISTRY",
    "TABLE_LEARNERS",
    "VECTOR_LEARNERS",
    "Best",
    "Learner",
    "LearnerEntry",
    "LearnerError",
    "learner_entry",
    "learner_genome_kind",
    "load_state",
    "make_learner",
    "save_state",
]
