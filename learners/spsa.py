"""SPSA: simultaneous perturbation stochastic approximation (Spall 1992; paper 000, eqs. 4-6).

One iteration ``k`` asks for a pair of candidates around the current estimate ``theta_k``::

    theta_k + c_k * Delta_k,   theta_k - c_k * Delta_k,   Delta_k in {-1, +1}^p (Bernoulli)

and, told their fitness ``y+`` and ``y-``, estimates the gradient (eq. 4) and moves uphill with
the step of each coordinate clipped to the max step ``epsilon`` (eqs. 5-6)::

    g_i   = (y+ - y-) / (2 c_k Delta_ki)
    step  = a_k * g
    theta = theta + sign(step) * min(|step|, epsilon)

Choices (documented because the paper leaves them open):

* **Scaling.** ``theta`` lives in the unit box (see :mod:`learners.common`): ``c``, ``a`` and
  ``epsilon`` are fractions of each parameter's range. For a phase shift bounded by
  ``[-pi, pi]`` one unit is a full cycle, which is the paper's scale: ``c = 0.025`` is a
  perturbation of +-9 degrees, and ``a = 0.0015`` moves a phase by 10.8 degrees per 1 unit of
  fitness difference (1 cm/s in the paper: the default assumes fitness in cm/s; multiply ``a``
  by 100 for fitness in m/s).
* **Gains.** ``gains="fixed"`` (default) keeps ``a_k = a`` and ``c_k = c`` for life-long
  learning, as the paper does. ``gains="decaying"`` uses Spall's sequences
  ``a_k = a / (A + k + 1)^alpha`` and ``c_k = c / (k + 1)^gamma`` with ``alpha = 0.602``,
  ``gamma = 0.101`` and ``A = 10`` (Spall's advice: about 10 % of the expected iterations; 100
  evaluations are 50 iterations).
* **Max step.** The paper gives no value for ``epsilon``; the default ``0.05`` (18 degrees of a
  phase) lets a step be about 1.7 times the paper's typical step of 10.8 degrees.
* **Bounds.** A perturbed candidate is clipped into the box; the gradient then divides by the
  actual difference ``x+_i - x-_i`` of each coordinate (eq. 4 exactly when nothing is clipped,
  and a coordinate whose pair collapsed on a bound gets no gradient). ``theta`` is clipped into
  the box after each step.
* **Periodic parameters.** ``wrap=True`` treats every coordinate as an angle whose range is one
  full turn (a phase in ``[-pi, pi]``): candidates and ``theta`` wrap around the box (modulo 1 in
  unit coordinates) instead of being clipped, so a phase moves freely through pi = -pi and the
  gradient is always eq. 4's ``(y+ - y-) / (2 c_k Delta_ki)``.
* **Evaluations.** ``theta`` itself is never evaluated: every ``ask`` is one pair (2 evaluations,
  parallel), and ``best`` is the best candidate evaluated.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from learners.common import VectorLearner, parse_options, require

NAME = "spsa"


@dataclass(frozen=True, kw_only=True)
class SpsaOptions:
    """SPSA options; ``a``, ``c`` and ``epsilon`` are in unit-box coordinates (range fractions)."""

    a: float = 0.0015
    c: float = 0.025
    epsilon: float = 0.05
    gains: str = "fixed"
    A: float = 10.0
    alpha: float = 0.602
    gamma: float = 0.101
    wrap: bool = False

    def __post_init__(self) -> None:
        require(self.a > 0, NAME, f"a must be > 0, got {self.a}")
        require(0 < self.c <= 0.5, NAME, f"c must be in (0, 0.5], got {self.c}")
        require(self.epsilon > 0, NAME, f"epsilon must be > 0, got {self.epsilon}")
        require(
            self.gains in ("fixed", "decaying"),
            NAME,
            f"gains must be 'fixed' or 'decaying', got {self.gains!r}",
        )
        require(self.A >= 0, NAME, f"A must be >= 0, got {self.A}")
        require(self.alpha > 0 and self.gamma > 0, NAME, "alpha and gamma must be > 0")
        require(isinstance(self.wrap, bool), NAME, f"wrap must be true or false, got {self.wrap!r}")
        require(not self.wrap or self.c < 0.25, NAME,
                f"c must be < 0.25 with wrap (a pair less than half a turn apart), got {self.c}")


class SpsaLearner(VectorLearner):
    """Two-sided SPSA with a max step; each ``ask`` is the pair ``theta +- c_k Delta_k``."""

    name = NAME

    def __init__(self, *, x0: Any, bounds: Any, rng: Any, **options: Any) -> None:
        super().__init__(x0=x0, bounds=bounds, rng=rng)
        self.options = parse_options(NAME, SpsaOptions, options)
        self._theta = self._x0_unit.copy()
        self._iteration = 0

    @property
    def theta(self) -> np.ndarray:
        """The current estimate, in parameter space."""
        return self._box.from_unit(self._theta)

    def gains(self, iteration: int) -> tuple[float, float]:
        """``(a_k, c_k)`` of iteration ``k`` (0-based)."""
        o = self.options
        if o.gains == "fixed":
            return o.a, o.c
        return o.a / (o.A + iteration + 1) ** o.alpha, o.c / (iteration + 1) ** o.gamma

    def _propose(self) -> list[np.ndarray]:
        _, c_k = self.gains(self._iteration)
        delta = self._rng.integers(0, 2, size=self._theta.size) * 2.0 - 1.0
        step = c_k * delta
        return [self._into_box(self._theta + step), self._into_box(self._theta - step)]

    def _into_box(self, unit: np.ndarray) -> np.ndarray:
        """A point of unit-box coordinates put back into the box: wrapped around (``wrap``), or
        clipped to its faces."""
        return np.remainder(unit, 1.0) if self.options.wrap else np.clip(unit, 0.0, 1.0)

    def _update(self, batch: list[np.ndarray], fitness: np.ndarray) -> None:
        a_k, _ = self.gains(self._iteration)
        plus, minus = batch
        spread = plus - minus
        if self.options.wrap:  # the pair's difference on the circle: 2 c_k Delta_k exactly
            spread = np.remainder(spread + 0.5, 1.0) - 0.5
        moved = spread != 0
        gradient = np.zeros_like(self._theta)
        gradient[moved] = (fitness[0] - fitness[1]) / spread[moved]
        step = a_k * gradient
        step = np.sign(step) * np.minimum(np.abs(step), self.options.epsilon)
        self._theta = self._into_box(self._theta + step)
        self._iteration += 1
