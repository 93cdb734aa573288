"""RL PoWER (Kober and Peters; paper 001), following the paper's description and the Revolve
implementation; the ranking, the exploitation step and growth are :mod:`learners.policy_ranking`.

* the first ``ask`` is the initial policy ``x0`` itself ("the initial policy is then evaluated");
* a ranking keeps the best ``ranking_size = 10`` policies seen so far with their rewards;
* exploitation: the PoWER step over the ranking, from ``current``, the previous exploitation
  result;
* exploration: ``new + N(0, sigma^2 I)``, clipped into the unit box; ``sigma`` (a fraction of
  each parameter's range) starts at 0.8 and is multiplied by 0.98 after every evaluation
  (Revolve's values);
* ``growth=Growth(...)`` grows the parameter vectors during learning (:mod:`learners.growth`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from learners.common import parse_options, require, unit_gaussian_step
from learners.growth import Growth, require_growth
from learners.policy_ranking import Policy, PolicyRankingLearner, power_exploitation

NAME = "power"


@dataclass(frozen=True, kw_only=True)
class PowerOptions:
    """RL PoWER options (``sigma`` is a fraction of each parameter's range)."""

    ranking_size: int = 10
    sigma: float = 0.8
    sigma_decay: float = 0.98
    growth: Growth | None = None

    def __post_init__(self) -> None:
        require(self.ranking_size >= 1, NAME, "ranking_size must be >= 1")
        require(self.sigma > 0, NAME, f"sigma must be > 0, got {self.sigma}")
        require(0 < self.sigma_decay <= 1, NAME, "sigma_decay must be in (0, 1]")
        require_growth(self.growth, NAME)


class PowerLearner(PolicyRankingLearner):
    """RL PoWER: reward-weighted ranking of the best k policies plus decaying Gaussian noise."""

    name = NAME

    def __init__(self, *, x0: Any, bounds: Any, rng: Any, **options: Any) -> None:
        parsed = parse_options(NAME, PowerOptions, options)
        super().__init__(x0=x0, bounds=bounds, rng=rng, growth=parsed.growth)
        self.options = parsed
        self._current = self._x0_unit.copy()
        self.sigma = parsed.sigma

    def _propose(self) -> list[np.ndarray]:
        if not self._started:
            return [self._current.copy()]
        self._current = np.clip(
            power_exploitation(self._current, self._ranking, self._worst_seen), 0.0, 1.0
        )
        return [unit_gaussian_step(self._rng, self._current, self.sigma)]

    def _update(self, batch: list[np.ndarray], fitness: np.ndarray) -> None:
        if self._started:
            self.sigma *= self.options.sigma_decay
        self._started = True
        self._record(Policy(unit=batch[0], reward=float(fitness[0])), self.options.ranking_size)
        self._maybe_grow()

    def _regrid(self, convert: Callable[[np.ndarray], np.ndarray]) -> None:
        super()._regrid(convert)
        self._current = convert(self._current)
