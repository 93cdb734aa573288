"""Stochastic hill climbing: the baseline of paper 003 (and of Kohl and Stone 2004).

The current point ``m`` starts at ``x0`` (the first ``ask`` evaluates it). Each later ``ask``
is a batch of ``neighbours`` random neighbours ``m + sigma * N(0, I)`` (unit-box coordinates,
clipped into the box; several neighbours per ask evaluate in parallel). The best neighbour
replaces ``m`` if it is strictly better: no step-size adaptation, no acceptance of worse points,
which is what makes it the baseline. Defaults: ``sigma = 0.05`` of each range, one neighbour.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from learners.common import CurrentPointLearner, parse_options, require

NAME = "hillclimb"


@dataclass(frozen=True, kw_only=True)
class HillClimbOptions:
    """Hill-climbing options; ``sigma`` is a fraction of each parameter's range."""

    sigma: float = 0.05
    neighbours: int = 1

    def __post_init__(self) -> None:
        require(self.sigma > 0, NAME, f"sigma must be > 0, got {self.sigma}")
        require(self.neighbours >= 1, NAME, f"neighbours must be >= 1, got {self.neighbours}")


class HillClimber(CurrentPointLearner):
    """Stochastic hill climbing with Gaussian neighbours and strict improvement."""

    name = NAME

    def __init__(self, *, x0: Any, bounds: Any, rng: Any, **options: Any) -> None:
        super().__init__(x0=x0, bounds=bounds, rng=rng)
        self.options = parse_options(NAME, HillClimbOptions, options)

    def _propose(self) -> list[np.ndarray]:
        return self._neighbours(self.options.sigma, self.options.neighbours)

    def _update(self, batch: list[np.ndarray], fitness: np.ndarray) -> None:
        index = int(np.argmax(fitness))
        value = float(fitness[index])
        if self._current_fitness is None or value > self._current_fitness:
            self._current, self._current_fitness = batch[index], value
