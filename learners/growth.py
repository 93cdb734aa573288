"""Growing parameter vectors during learning: the schedule of the PoWER learners' growth.

For spline brains the number of control points grows during learning (Revolve: from 3 points,
one more every N evaluations). Learners may not import brains, so the option
``growth=Growth(every_evaluations=N, resample=f)`` of ``power`` and ``power-es`` takes a
picklable callable ``f`` that maps a parameter vector to the longer vector of the next stage
(e.g. ``brains.spline.SplineResampler``, which adds one control point to each of the body's
joints). After every ``N``-th evaluation the learner resamples its current policy, its ranking
or population and its bounds (``low`` and ``high`` are resampled by ``f`` too, which keeps
per-joint constant bounds constant) and asks for longer vectors from then on; ``max_growths``
limits the stages. The same step is callable directly:
:meth:`learners.policy_ranking.PolicyRankingLearner.grow`. ``best`` stays the best vector
actually evaluated (of the length it had then).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from learners.base import LearnerError
from learners.common import require


@dataclass(frozen=True, kw_only=True)
class Growth:
    """Schedule of parameter-vector growth: resample every ``every_evaluations`` evaluations."""

    every_evaluations: int
    resample: Callable[[np.ndarray], np.ndarray]
    max_growths: int | None = None

    def __post_init__(self) -> None:
        if self.every_evaluations < 1:
            raise LearnerError(
                f"growth: every_evaluations must be >= 1, got {self.every_evaluations}"
            )
        if not callable(self.resample):
            raise LearnerError("growth: resample must be callable")


def require_growth(growth: object, learner: str) -> None:
    """LearnerError naming ``learner`` unless its option ``growth`` is a :class:`Growth` or None."""
    require(growth is None or isinstance(growth, Growth), learner,
            "growth must be a learners.growth.Growth")
