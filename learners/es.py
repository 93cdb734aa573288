"""(1+1)-ES with the 1/5 success rule (Rechenberg; paper 001 lists it among the learners tried).

One parent ``m`` with step size ``sigma`` (unit-box coordinates, so a fraction of each
parameter's range). Each ``ask`` is one offspring ``m + sigma * N(0, I)`` (clipped into the
box); it replaces the parent when its fitness is at least the parent's (``>=``: accepting equals
lets the search drift across plateaus). The very first ``ask`` is ``x0`` itself, so the parent
has a fitness.

Step-size control, the 1/5 success rule in its per-evaluation form (Kern et al. 2004)::

    sigma <- sigma * exp((success - 1/5) / (d * (1 - 1/5))),   d = sqrt(n + 1)

so sigma grows by ``exp(1/d)`` after a success and shrinks by ``exp(-1/(4 d))`` after a failure;
it is stationary at a success rate of 1/5. ``sigma`` is kept in ``[min_sigma, max_sigma]``.

Noise: the elitist parent keeps its (possibly lucky) fitness. With ``reevaluate_every = k > 0``
the parent is asked again every ``k`` offspring and its fitness becomes the mean of all its
measurements (default 0: off, the textbook algorithm).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from learners.common import VectorLearner, parse_options, require, unit_gaussian_step

NAME = "es"


@dataclass(frozen=True, kw_only=True)
class EsOptions:
    """(1+1)-ES options; sigmas are fractions of each parameter's range."""

    sigma: float = 0.1
    min_sigma: float = 1e-6
    max_sigma: float = 0.5
    reevaluate_every: int = 0

    def __post_init__(self) -> None:
        require(self.sigma > 0, NAME, f"sigma must be > 0, got {self.sigma}")
        require(
            0 < self.min_sigma <= self.sigma <= self.max_sigma,
            NAME,
            "min_sigma <= sigma <= max_sigma must hold with min_sigma > 0",
        )
        require(self.reevaluate_every >= 0, NAME, "reevaluate_every must be >= 0")


class OnePlusOneEs(VectorLearner):
    """(1+1)-ES, one offspring per ``ask``, 1/5 success rule."""

    name = NAME

    def __init__(self, *, x0: Any, bounds: Any, rng: Any, **options: Any) -> None:
        super().__init__(x0=x0, bounds=bounds, rng=rng)
        self.options = parse_options(NAME, EsOptions, options)
        self._parent = self._x0_unit.copy()
        self._parent_fitness: float | None = None
        self.sigma = self.options.sigma
        self._offspring_since_check = 0
        self._measurements = 0
        self._damping = math.sqrt(self._parent.size + 1.0)

    @property
    def parent(self) -> np.ndarray:
        """The current parent, in parameter space."""
        return self._export(self._parent)

    @property
    def parent_fitness(self) -> float | None:
        """The parent's fitness (the mean of its measurements with re-evaluation)."""
        return self._parent_fitness

    def _propose(self) -> list[np.ndarray]:
        if self._parent_fitness is None or self._reevaluation_due():
            return [self._parent.copy()]
        return [unit_gaussian_step(self._rng, self._parent, self.sigma)]

    def _reevaluation_due(self) -> bool:
        every = self.options.reevaluate_every
        return every > 0 and self._offspring_since_check >= every

    def _update(self, batch: list[np.ndarray], fitness: np.ndarray) -> None:
        candidate, value = batch[0], float(fitness[0])
        if self._parent_fitness is None or self._reevaluation_due():
            self._measurements += 1
            previous = 0.0 if self._parent_fitness is None else self._parent_fitness
            self._parent_fitness = previous + (value - previous) / self._measurements
            self._offspring_since_check = 0
            return
        success = value >= self._parent_fitness
        if success:
            self._parent, self._parent_fitness = candidate, value
            self._measurements = 1
        self._offspring_since_check += 1
        factor = math.exp((float(success) - 0.2) / (self._damping * 0.8))
        o = self.options
        self.sigma = min(max(self.sigma * factor, o.min_sigma), o.max_sigma)
