"""CMA-ES (Hansen) through the ``cma`` package: the strong baseline (Revolve2 learns CPGs with it).

* Searches the unit box (so ``sigma`` is a fraction of each parameter's range; default 0.25,
  the same as Revolve2's sigma 0.5 on parameters in ``[-1, 1]``), starting at ``x0``, with cma's
  ``bounds=[0, 1]`` (its default BoundTransform keeps every candidate feasible).
* Each ``ask`` is one generation of ``popsize`` candidates (cma's default ``4 + 3 ln n`` unless
  given), evaluated in parallel; ``tell`` passes the negated fitness (cma minimizes).
* Randomness: cma's ``randn`` option is a picklable wrapper of the learner's Generator and its
  ``seed`` is NaN, so cma never seeds or draws from numpy's global state; the whole learner
  pickles (``save_state``) and resumes bit for bit.
* Life-long use: cma's convergence tests (``tolfun``, ``tolx``, ...) are left on; when one fires
  the learner restarts a fresh CMA-ES with the initial ``sigma`` at the best point so far
  (a restart without population growth) and counts it in :attr:`CmaEsLearner.restarts`.
* cma is imported when the first CMA-ES is made, so a process that makes none does not load it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from learners.common import VectorLearner, parse_options, require

if TYPE_CHECKING:  # imported when the first CMA-ES is made
    import cma

NAME = "cmaes"


@dataclass(frozen=True, kw_only=True)
class CmaEsOptions:
    """CMA-ES options; ``sigma`` is a fraction of each parameter's range."""

    sigma: float = 0.25
    popsize: int | None = None

    def __post_init__(self) -> None:
        require(0 < self.sigma <= 1, NAME, f"sigma must be in (0, 1], got {self.sigma}")
        require(self.popsize is None or self.popsize >= 2, NAME, "popsize must be >= 2")


class GeneratorNormal:
    """``randn(*shape)`` for cma, drawing from a private :class:`numpy.random.Generator`."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


class CmaEsLearner(VectorLearner):
    """CMA-ES in the unit box; one generation per ``ask``."""

    name = NAME

    def __init__(self, *, x0: Any, bounds: Any, rng: Any, **options: Any) -> None:
        super().__init__(x0=x0, bounds=bounds, rng=rng)
        self.options = parse_options(NAME, CmaEsOptions, options)
        self.restarts = 0
        self._best_unit = self._x0_unit.copy()
        self._es = self._new_strategy(self._x0_unit)

    def _new_strategy(self, start: np.ndarray) -> cma.CMAEvolutionStrategy:
        import cma

        settings: dict[str, Any] = {
            "bounds": [0.0, 1.0],
            "randn": GeneratorNormal(self._rng),
            "seed": np.nan,
            "verbose": -9,
            "verb_log": 0,
            "verb_disp": 0,
        }
        if self.options.popsize is not None:
            settings["popsize"] = self.options.popsize
        return cma.CMAEvolutionStrategy(list(start), self.options.sigma, settings)

    @property
    def popsize(self) -> int:
        return int(self._es.popsize)

    def _propose(self) -> list[np.ndarray]:
        if self._es.stop():
            self.restarts += 1
            self._es = self._new_strategy(self._best_unit)
        return [np.asarray(x, dtype=float) for x in self._es.ask()]

    def _update(self, batch: list[np.ndarray], fitness: np.ndarray) -> None:
        index = int(np.argmax(fitness))
        best = self.best
        if best is not None and fitness[index] >= best.fitness:
            self._best_unit = batch[index].copy()
        self._es.tell(batch, [-float(f) for f in fitness])
