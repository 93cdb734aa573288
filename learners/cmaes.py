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
* Start-up: cma is imported when a CMA-ES is made, by :func:`import_cma`, without the plotting
  and statistics modules its package loads for other uses (:data:`CMA_UNUSED_MODULES`).
"""

from __future__ import annotations

import importlib
import sys
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING, Any

import numpy as np

from learners.base import register
from learners.common import VectorLearner, parse_options, require

if TYPE_CHECKING:  # imported by import_cma, when a CMA-ES is made
    import cma

NAME = "cmaes"

CMA_UNUSED_MODULES: tuple[str, ...] = ("matplotlib", "scipy.stats")
"""What ``cma``'s package imports for uses other than ask and tell, kept out of its import.

``import cma`` loads ``matplotlib.pyplot`` (for ``cma.s``, its interactive-shell shortcuts) and
``scipy.stats`` (Kendall's tau for its surrogate models, ``cma.fitness_models``, which has its
own when scipy is missing): 1.1-1.4 s of the 2.1-2.7 s that ``tol learn gecko --brain cpg
--learner cmaes`` spent outside its learning run (``benchmarks/bench_startup.py``).
``cma.CMAEvolutionStrategy``'s ask and tell use neither; cma's plots import ``pyplot`` when
they are called.
"""


def import_cma() -> ModuleType:
    """``cma``, imported (once per process) without :data:`CMA_UNUSED_MODULES`.

    While cma imports, each of those modules that is not loaded yet is marked absent, and
    cma's warning that its plots are then unavailable is silenced; the marks are removed after,
    so any later ``import matplotlib`` or ``import scipy.stats`` loads them as usual (another
    thread importing one of them for the first time in that moment would fail). Modules already
    loaded are left to cma. A cma that cannot import without them is imported whole.
    """
    if "cma" in sys.modules:
        return sys.modules["cma"]
    try:
        with _marked_absent(CMA_UNUSED_MODULES), warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="(?i)could not import matplotlib")
            return importlib.import_module("cma")
    except ImportError:
        for name in [name for name in sys.modules if name.split(".")[0] == "cma"]:
            del sys.modules[name]  # the part of cma imported before it failed
        return importlib.import_module("cma")


@contextmanager
def _marked_absent(names: tuple[str, ...]) -> Iterator[None]:
    """Inside the block, importing one of ``names`` not loaded yet raises ImportError."""
    absent = [name for name in names if name not in sys.modules]
    for name in absent:
        sys.modules[name] = None  # type: ignore[assignment]  # the import system's "absent"
    try:
        yield
    finally:
        for name in absent:
            if sys.modules.get(name, 0) is None:
                del sys.modules[name]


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


@register(NAME)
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
        return import_cma().CMAEvolutionStrategy(list(start), self.options.sigma, settings)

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
