"""Simulated annealing (paper 001 compares it with RL PoWER on spline gaits).

The paper gives no schedule; the choices here:

* the current point starts at ``x0`` (the first ``ask`` evaluates it); each later ``ask`` is one
  Gaussian neighbour ``m + sigma_k * N(0, I)`` in the unit box (clipped);
* Metropolis acceptance: a better or equal neighbour is always accepted, a worse one with
  probability ``exp((f_new - f_cur) / (T_k * s))``;
* ``T_k = temperature * cooling^k`` (``k`` = evaluations after the first) is **relative**: ``s``
  is the running mean of ``|f_new - f_cur|`` over all proposals so far, so the schedule does not
  depend on the fitness unit (cm/s or m/s) -- at the start a worsening of one typical
  difference is accepted with probability ``exp(-1/temperature)``;
* the step shrinks with the temperature: ``sigma_k = max(sigma * step_decay^k, min_sigma)``.

Defaults: ``temperature = 1``, ``cooling = 0.95`` (T falls to 0.6 % after 100 evaluations, so
the last evaluations are hill climbing), ``sigma = 0.1`` of each range, ``step_decay = 0.99``,
``min_sigma = 0.01``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from learners.common import CurrentPointLearner, parse_options, require

NAME = "annealing"


@dataclass(frozen=True, kw_only=True)
class AnnealingOptions:
    """Annealing options; sigmas are fractions of each parameter's range."""

    temperature: float = 1.0
    cooling: float = 0.95
    sigma: float = 0.1
    step_decay: float = 0.99
    min_sigma: float = 0.01

    def __post_init__(self) -> None:
        require(self.temperature > 0, NAME, f"temperature must be > 0, got {self.temperature}")
        require(0 < self.cooling <= 1, NAME, f"cooling must be in (0, 1], got {self.cooling}")
        require(self.sigma > 0, NAME, f"sigma must be > 0, got {self.sigma}")
        require(0 < self.step_decay <= 1, NAME, "step_decay must be in (0, 1]")
        require(0 < self.min_sigma <= self.sigma, NAME, "min_sigma must be in (0, sigma]")


class SimulatedAnnealing(CurrentPointLearner):
    """Metropolis search with geometric cooling of a self-scaled temperature."""

    name = NAME

    def __init__(self, *, x0: Any, bounds: Any, rng: Any, **options: Any) -> None:
        super().__init__(x0=x0, bounds=bounds, rng=rng)
        self.options = parse_options(NAME, AnnealingOptions, options)
        self._step = 0
        self._mean_difference = 0.0

    @property
    def temperature(self) -> float:
        """Current relative temperature ``T_k``."""
        return self.options.temperature * self.options.cooling**self._step

    @property
    def sigma(self) -> float:
        o = self.options
        return max(o.sigma * o.step_decay**self._step, o.min_sigma)

    def _propose(self) -> list[np.ndarray]:
        return self._neighbours(self.sigma, 1)

    def _update(self, batch: list[np.ndarray], fitness: np.ndarray) -> None:
        value = float(fitness[0])
        if self._current_fitness is None:
            self._current_fitness = value
            return
        difference = value - self._current_fitness
        self._step += 1
        self._mean_difference += (abs(difference) - self._mean_difference) / self._step
        # Draw for every proposal (accepted or not) so the random stream does not depend on it.
        draw = self._rng.random()
        if difference >= 0 or draw < self._acceptance(difference):
            self._current, self._current_fitness = batch[0], value

    def _acceptance(self, difference: float) -> float:
        scale = self.temperature * self._mean_difference
        if scale <= 0:
            return 0.0
        return math.exp(difference / scale)
