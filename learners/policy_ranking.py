"""What RL PoWER (:mod:`learners.power`) and its (10+1)-ES improvement (:mod:`learners.power_es`)
share: a ranking of the best policies, PoWER's reward-weighted exploitation step, growth.

Both learners ask for one policy at a time (the algorithms are sequential) and work in the unit
box (see :mod:`learners.common`), so ``sigma`` is a fraction of each parameter's range -- the
spline values of Revolve's RL PoWER live in ``[0, 1]``, where ``sigma = 0.8`` was defined.

* The ranking keeps the best ``ranking_size`` policies seen so far with their rewards, best
  first; a policy enters when the ranking is not full or when it beats the worst member.
* Exploitation: ``new = current + sum_j R_j (theta_j - current) / sum_j R_j`` over the ranked
  policies (the reward-weighted mean of them; it is computed as written).
* Rewards as weights: the paper's rewards (speeds) are >= 0 and are used as they are. When
  fitness can be negative, every reward is shifted by the worst fitness seen so far
  (``R_j - min(0, worst)``), so weights stay >= 0 and the rule is unchanged for >= 0 rewards;
  if all weights are 0 the policies are averaged uniformly.
* Growth of the parameter vectors: :mod:`learners.growth`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from learners.base import LearnerError
from learners.common import UnitBox, VectorLearner
from learners.growth import Growth


@dataclass(kw_only=True)
class Policy:
    """One evaluated policy in unit coordinates, with its reward and (power-es) step size."""

    unit: np.ndarray
    reward: float
    sigma: float = field(default=0.0)


def power_weights(rewards: np.ndarray, worst_seen: float) -> np.ndarray:
    """PoWER weights: rewards shifted by ``min(0, worst_seen)``; uniform if all are zero."""
    weights = np.asarray(rewards, dtype=float) - min(0.0, worst_seen)
    weights = np.maximum(weights, 0.0)
    total = weights.sum()
    if total <= 0:
        return np.full(weights.size, 1.0 / weights.size)
    return weights / total


def power_exploitation(
    current: np.ndarray, policies: list[Policy], worst_seen: float
) -> np.ndarray:
    """``current + sum_j R_j (theta_j - current) / sum_j R_j`` (normalized weights)."""
    weights = power_weights(np.array([p.reward for p in policies]), worst_seen)
    differences = np.array([p.unit for p in policies]) - current
    return current + weights @ differences


class PolicyRankingLearner(VectorLearner):
    """A sequential learner over a ranking of its best policies, whose vectors may grow."""

    def __init__(self, *, x0: Any, bounds: Any, rng: Any, growth: Growth | None) -> None:
        super().__init__(x0=x0, bounds=bounds, rng=rng)
        self._growth = growth
        self._growths = 0
        self._ranking: list[Policy] = []
        self._worst_seen = math.inf
        self._started = False
    @property
    def ranking(self) -> list[tuple[np.ndarray, float]]:
        """The ranked policies (parameter vectors, rewards), best first."""
        return [(self._box.from_unit(p.unit), p.reward) for p in self._ranking]

    def _record(self, policy: Policy, size: int) -> bool:
        """Insert ``policy`` into the ranking of at most ``size``; True if it entered."""
        self._worst_seen = min(self._worst_seen, policy.reward)
        if len(self._ranking) >= size and policy.reward <= self._ranking[-1].reward:
            return False
        self._ranking.append(policy)
        self._ranking.sort(key=lambda p: -p.reward)
        del self._ranking[size:]
        return True

    def _maybe_grow(self) -> None:
        growth = self._growth
        if growth is None or self.evaluations % growth.every_evaluations != 0:
            return
        if growth.max_growths is not None and self._growths >= growth.max_growths:
            return
        self.grow(growth.resample)

    def grow(self, resample: Callable[[np.ndarray], np.ndarray]) -> None:
        """Resample every kept vector and the bounds with ``resample`` (:mod:`learners.growth`)."""
        if self._pending is not None:
            raise LearnerError(f"learner {self.name!r}: grow() between ask() and tell()")
        old = self._box

        def longer(x: np.ndarray) -> np.ndarray:
            return np.asarray(resample(np.asarray(x, dtype=float)), dtype=float).reshape(-1)

        low, high = longer(old.low), longer(old.high)
        if low.size != high.size or low.size == 0:
            raise LearnerError(f"learner {self.name!r}: growth resample gave inconsistent bounds")
        new = UnitBox(low=np.minimum(low, high), high=np.maximum(low, high))
        self._regrid(lambda u: new.to_unit(self._checked(longer(old.from_unit(u)), new.size)))
        self._box = new
        self._growths += 1

    def _checked(self, x: np.ndarray, size: int) -> np.ndarray:
        if x.size != size:
            raise LearnerError(
                f"learner {self.name!r}: growth resample gave {x.size} values, bounds have {size}"
            )
        return x

    def _regrid(self, convert: Callable[[np.ndarray], np.ndarray]) -> None:
        for policy in self._ranking:
            policy.unit = convert(policy.unit)
