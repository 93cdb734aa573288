"""Learner contract: ask/tell, maximizing, explicit randomness, saveable state.

Every learner:

* is built by :func:`learners.make_learner` (from its entry in :data:`learners.REGISTRY`) from
  ``x0`` (initial vector), ``bounds`` ((low, high) arrays of the same length as ``x0``), an
  ``np.random.Generator`` and learner-specific keyword options;
* ``ask()`` returns a batch (list) of candidates: float vectors inside the bounds (the NEAT
  learner returns :class:`genome.cppn.CppnGenome` objects instead);
* ``tell(candidates, fitness)`` takes the same candidates, in order, with one fitness each
  (higher is better);
* ``best`` is the best :class:`Best` told so far (``None`` before the first tell);
* is a plain picklable object: :func:`save_state` / :func:`load_state` round-trip it (including its
  random state) so an infancy can resume in the middle.

Learners never see bodies, brains or simulators.
"""

from __future__ import annotations

import pickle
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from genome.errors import TolError


class LearnerError(TolError):
    """Bad learner input: unknown name, bounds of the wrong length, bad option..."""


@dataclass(frozen=True)
class Best:
    parameters: Any
    fitness: float


class Learner(Protocol):
    name: str

    def ask(self) -> list[Any]: ...

    def tell(self, candidates: Sequence[Any], fitness: Sequence[float]) -> None: ...

    @property
    def best(self) -> Best | None: ...


def check_bounds(x0: np.ndarray, bounds: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, ...]:
    """Validate ``x0`` and ``bounds``; returns float arrays (x0 clipped into bounds, low, high)."""
    x = np.asarray(x0, dtype=float).reshape(-1)
    low = np.asarray(bounds[0], dtype=float).reshape(-1)
    high = np.asarray(bounds[1], dtype=float).reshape(-1)
    if low.size != x.size or high.size != x.size:
        raise LearnerError(
            f"bounds have length {low.size}/{high.size} but the initial vector has {x.size}"
        )
    if np.any(low > high):
        raise LearnerError("bounds: some lower bound exceeds its upper bound")
    return np.clip(x, low, high), low, high


def save_state(learner: Learner) -> bytes:
    return pickle.dumps(learner)


def load_state(state: bytes) -> Learner:
    learner: Learner = pickle.loads(state)
    return learner
