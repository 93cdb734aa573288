"""Improved RL PoWER (paper 001, sec. 2.4): the (10+1)-ES view of RL PoWER; the ranking, the
exploitation step and growth are :mod:`learners.policy_ranking`.

* population = the ranking (the best ``ranking_size = 10``), elitist ``(k + 1)`` replacement:
  a child enters when the population is not full or when it beats the worst member, which it
  then replaces;
* two parents, each the fitter of two members drawn at random (binary tournament; the second
  tournament draws from the members other than the first parent);
* 2-parent crossover: the PoWER exploitation step restricted to the two parents (their
  reward-weighted mean, with the same shift of negative rewards);
* self-adaptive mutation with one global step size per individual:
  ``sigma' = sigma * exp(tau * N(0, 1))`` with ``sigma`` the geometric mean of the parents' and
  ``tau = 1 / sqrt(n)`` by default, then ``child + sigma' * N(0, I)``; the child carries
  ``sigma'`` (clamped to ``[min_sigma, 0.8]``). Default start ``sigma = 0.2`` (a fraction of
  each parameter's range): with self-adaptation and elitism a start of 0.8 spends the first
  evaluations on random search;
* ``growth=Growth(...)`` grows the parameter vectors during learning (:mod:`learners.growth`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from learners.common import parse_options, require, unit_gaussian_step
from learners.growth import Growth, require_growth
from learners.policy_ranking import Policy, PolicyRankingLearner, power_exploitation

NAME = "power-es"


@dataclass(frozen=True, kw_only=True)
class PowerEsOptions:
    """Improved RL PoWER options (``sigma`` is a fraction of each parameter's range)."""

    ranking_size: int = 10
    sigma: float = 0.2
    tau: float | None = None
    min_sigma: float = 1e-4
    max_sigma: float = 0.8
    growth: Growth | None = None

    def __post_init__(self) -> None:
        require(self.ranking_size >= 2, NAME, "ranking_size must be >= 2")
        require(
            0 < self.min_sigma <= self.sigma <= self.max_sigma,
            NAME,
            "min_sigma <= sigma <= max_sigma must hold with min_sigma > 0",
        )
        require(self.tau is None or self.tau > 0, NAME, "tau must be > 0")
        require_growth(self.growth, NAME)


class PowerEsLearner(PolicyRankingLearner):
    """Improved RL PoWER: (10+1)-ES, binary tournaments, 2-parent crossover, self-adaptive sigma."""

    name = NAME

    def __init__(self, *, x0: Any, bounds: Any, rng: Any, **options: Any) -> None:
        parsed = parse_options(NAME, PowerEsOptions, options)
        super().__init__(x0=x0, bounds=bounds, rng=rng, growth=parsed.growth)
        self.options = parsed
        self._child_sigma = parsed.sigma

    def _tau(self) -> float:
        return self.options.tau if self.options.tau is not None else 1.0 / math.sqrt(self.dimension)

    def _tournament(self, members: list[Policy]) -> Policy:
        if len(members) == 1:
            return members[0]
        i, j = self._rng.choice(len(members), size=2, replace=False)
        a, b = members[int(i)], members[int(j)]
        return a if a.reward >= b.reward else b

    def _propose(self) -> list[np.ndarray]:
        if not self._started:
            self._child_sigma = self.options.sigma
            return [self._x0_unit.copy()]
        first = self._tournament(self._ranking)
        others = [p for p in self._ranking if p is not first] or [first]
        second = self._tournament(others)
        parents = [first, second]
        mean = power_exploitation(first.unit, parents, self._worst_seen)
        sigma = math.sqrt(first.sigma * second.sigma) * math.exp(
            self._tau() * self._rng.standard_normal()
        )
        o = self.options
        self._child_sigma = min(max(sigma, o.min_sigma), o.max_sigma)
        return [unit_gaussian_step(self._rng, mean, self._child_sigma)]

    def _update(self, batch: list[np.ndarray], fitness: np.ndarray) -> None:
        self._started = True
        child = Policy(unit=batch[0], reward=float(fitness[0]), sigma=self._child_sigma)
        self._record(child, self.options.ranking_size)
        self._maybe_grow()
