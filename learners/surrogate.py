"""Surrogate learner of paper 003: orthogonal design, quadratic response surface, gradient ascent.

Phases (each ``ask`` is one batch; design and probes evaluate in parallel):

1. **Design** (paper: Taguchi L25(5^4) for 4 factors at 5 levels). The learner picks an
   orthogonal array from :mod:`learners.orthogonal` (Rao-Hamming over GF(p), p prime, ``p^m``
   runs, never typed in), keeps ``n`` of its columns (one per parameter) and maps level ``l`` of
   ``p`` to ``low + l/(p-1) * (high - low)`` of the design box. The design box is the whole
   bounds by default (``span = 1``); a smaller ``span`` centers a box of that fraction of each
   range on ``x0`` (shifted to stay inside the bounds).
2. **Surface**: the full quadratic of eq. 10,
   ``theta_0 + sum_i theta_i p_i + sum_{i <= j} theta_ij p_i p_j``, fitted by least squares
   (``numpy.linalg.lstsq``) to the design's fitness.
3. **Argmax**: ``p* = argmax`` of the surface within the design box (``scipy.optimize.minimize``,
   L-BFGS-B with the analytic gradient, started from the box center and the best design run),
   asked and evaluated as one candidate.
4. **Gradient ascent** on real evaluations from the best point so far (paper 003 leaves its
   ``Direction()`` unspecified): a batch of ``2n`` central-difference probes ``c +- h e_i`` gives
   the gradient; a batch of two trial points ``c + s g/|g|`` and ``c + 2 s g/|g|`` moves ``c`` to
   the better trial if it beats ``c`` (``s`` becomes the winning length), otherwise ``s`` and
   ``h`` are halved (down to ``min_step``). Any probe better than ``c`` also becomes ``c``.
   Starts with ``h = s =`` half a level spacing; ``s`` is capped at 0.5. With noisy fitness the
   centre keeps its best measured value (no re-evaluation), as hill climbing does.

**Choosing the array, and how it degrades.** A strength-2 array aliases two-factor interactions
with the pure quadratic terms for some column choices, so the learner searches (depth first,
rank-pruned) for ``n`` columns whose quadratic model matrix has full rank
``(n+1)(n+2)/2``. Arrays are tried by increasing runs among ``levels`` (a prime; default: any of
3, 5, 7, 11, 13) with ``m = 2, 3``, and at most ``max_design_runs`` runs (default 50, half a
100-evaluation budget). Outcomes with the defaults:

* n = 2: L9(3^4); n = 3, 4: L25(5^6) (the paper's L25 for 4 factors); n = 5, 6: L49(7^8);
* more parameters than a full quadratic allows within ``max_design_runs``: the surface drops the
  interactions and becomes the **diagonal quadratic** ``theta_0 + sum theta_i p_i + theta_ii
  p_i^2`` (``2n + 1`` terms; full rank on any strength-2 array with >= 3 levels), on the smallest
  array with ``>= n`` columns: n = 7..13 -> L27(3^13), n = 14..40 -> L81(3^40),
  n = 41..121 -> L243(3^121) (above 50 runs the design exceeds ``max_design_runs``; it is never
  truncated, since a truncated array is no longer orthogonal). So the learner suits few
  parameters, as in the paper (4): a 49-parameter gecko CPG spends 243 evaluations on its
  design before the surface is fitted, more than a 100-evaluation infancy;
* ``model="diagonal"`` forces the diagonal quadratic; ``model="full"`` raises LearnerError when
  no array within ``max_design_runs`` serves it.

:attr:`SurrogateLearner.design` says which array, columns and model were chosen.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from learners.base import LearnerError
from learners.common import VectorLearner, parse_options, require
from learners.orthogonal import array_name, is_prime, orthogonal_array

NAME = "surrogate"
AUTO_LEVELS = (3, 5, 7, 11, 13)
MAX_COLUMN_SEARCH = 20000
MAX_ARRAY_RUNS = 3000


@dataclass(frozen=True, kw_only=True)
class SurrogateOptions:
    """Surrogate options; ``span`` and ``min_step`` are fractions of each parameter's range."""

    levels: int | None = None
    max_design_runs: int = 50
    model: str = "auto"
    span: float = 1.0
    min_step: float = 1e-3

    def __post_init__(self) -> None:
        require(
            self.levels is None or (is_prime(self.levels) and self.levels >= 3),
            NAME,
            f"levels must be a prime >= 3, got {self.levels}",
        )
        require(self.max_design_runs >= 9, NAME, "max_design_runs must be >= 9")
        require(
            self.model in ("auto", "full", "diagonal"),
            NAME,
            f"model must be 'auto', 'full' or 'diagonal', got {self.model!r}",
        )
        require(0 < self.span <= 1, NAME, f"span must be in (0, 1], got {self.span}")
        require(0 < self.min_step < 0.5, NAME, "min_step must be in (0, 0.5)")


@dataclass(frozen=True, kw_only=True)
class Design:
    """The chosen experiment: array, columns used, model, and the design matrix in levels."""

    name: str
    levels: int
    columns: tuple[int, ...]
    model: str
    runs: np.ndarray

    @property
    def size(self) -> int:
        return int(self.runs.shape[0])


def quadratic_features(z: np.ndarray, model: str) -> np.ndarray:
    """Model matrix of eq. 10 (``"full"``) or without interactions (``"diagonal"``)."""
    z = np.atleast_2d(z)
    n = z.shape[1]
    parts = [np.ones((z.shape[0], 1)), z]
    if model == "full":
        parts += [(z[:, i] * z[:, j])[:, None] for i in range(n) for j in range(i, n)]
    else:
        parts.append(z**2)
    return np.hstack(parts)


def term_count(n: int, model: str) -> int:
    return (n + 1) * (n + 2) // 2 if model == "full" else 2 * n + 1


def _full_rank(array: np.ndarray, columns: tuple[int, ...], levels: int, model: str) -> bool:
    z = array[:, list(columns)] / (levels - 1)
    return int(np.linalg.matrix_rank(quadratic_features(z, model))) == term_count(
        len(columns), model
    )


def find_columns(array: np.ndarray, levels: int, n: int, model: str) -> tuple[int, ...] | None:
    """``n`` columns with a full-rank model matrix (depth-first, pruned), or None."""
    if model == "diagonal":
        return tuple(range(n)) if array.shape[1] >= n else None
    budget = [MAX_COLUMN_SEARCH]

    def extend(chosen: tuple[int, ...]) -> tuple[int, ...] | None:
        if len(chosen) == n:
            return chosen
        for column in range(chosen[-1] + 1 if chosen else 0, array.shape[1]):
            budget[0] -= 1
            if budget[0] < 0:
                return None
            candidate = (*chosen, column)
            if _full_rank(array, candidate, levels, model):
                found = extend(candidate)
                if found is not None:
                    return found
        return None

    return extend(())


def _candidate_arrays(levels: int | None) -> Iterator[tuple[int, int]]:
    primes = AUTO_LEVELS if levels is None else (levels,)
    pairs = [(p, m) for p in primes for m in (2, 3, 4, 5) if p**m <= MAX_ARRAY_RUNS]
    yield from sorted(pairs, key=lambda pm: pm[0] ** pm[1])


def choose_design(n: int, options: SurrogateOptions) -> Design:
    """The design of the module docstring for ``n`` parameters."""
    arrays = list(_candidate_arrays(options.levels))
    if options.model in ("auto", "full"):
        design = _full_design(n, arrays, options.max_design_runs)
        if design is not None:
            return design
        if options.model == "full":
            raise LearnerError(
                f"learner {NAME!r}: no orthogonal array of at most {options.max_design_runs} runs "
                f"serves a full quadratic in {n} parameters ({term_count(n, 'full')} terms); "
                "raise max_design_runs or use model='diagonal'"
            )
    return _diagonal_design(n, arrays)


def _full_design(n: int, arrays: list[tuple[int, int]], max_runs: int) -> Design | None:
    """The smallest array of at most ``max_runs`` runs with ``n`` full-rank columns, or None."""
    for p, m in arrays:
        runs = p**m
        if runs > max_runs or runs < term_count(n, "full"):
            continue
        array = orthogonal_array(p, m)
        if array.shape[1] < n:
            continue
        columns = find_columns(array, p, n, "full")
        if columns is not None:
            return Design(
                name=array_name(p, m),
                levels=p,
                columns=columns,
                model="full",
                runs=array[:, list(columns)],
            )
    return None


def _diagonal_design(n: int, arrays: list[tuple[int, int]]) -> Design:
    """The smallest array with at least ``n`` columns, for the diagonal quadratic."""
    for p, m in arrays:
        if (p**m - 1) // (p - 1) >= n:
            array = orthogonal_array(p, m)
            return Design(
                name=array_name(p, m),
                levels=p,
                columns=tuple(range(n)),
                model="diagonal",
                runs=array[:, :n],
            )
    raise LearnerError(f"learner {NAME!r}: no orthogonal array has {n} columns")


class FittedSurface:
    """A fitted quadratic in design coordinates ``z in [-1, 1]^n``."""

    def __init__(self, z: np.ndarray, y: np.ndarray, model: str) -> None:
        self.model = model
        self.n = z.shape[1]
        self.coefficients, *_ = np.linalg.lstsq(quadratic_features(z, model), y, rcond=None)

    def value(self, z: np.ndarray) -> float:
        return float((quadratic_features(z, self.model) @ self.coefficients)[0])

    def gradient(self, z: np.ndarray) -> np.ndarray:
        n, theta = self.n, self.coefficients
        grad = theta[1 : n + 1].copy()
        if self.model == "diagonal":
            return grad + 2.0 * theta[n + 1 :] * z
        pairs = itertools.combinations_with_replacement(range(n), 2)
        for coefficient, (i, j) in zip(theta[n + 1 :], pairs, strict=True):
            if i == j:
                grad[i] += 2.0 * coefficient * z[i]
            else:
                grad[i] += coefficient * z[j]
                grad[j] += coefficient * z[i]
        return grad

    def argmax(self, starts: list[np.ndarray]) -> np.ndarray:
        from scipy.optimize import minimize  # here: 0.14 s (-X importtime) of importing learners

        bounds = [(-1.0, 1.0)] * self.n
        best_z, best_value = starts[0], -np.inf
        for start in starts:
            result = minimize(
                lambda z: -self.value(z),
                start,
                jac=lambda z: -self.gradient(z),
                method="L-BFGS-B",
                bounds=bounds,
            )
            z = np.clip(result.x, -1.0, 1.0)
            if self.value(z) > best_value:
                best_z, best_value = z, self.value(z)
        return best_z


class SurrogateLearner(VectorLearner):
    """Orthogonal design -> quadratic response surface -> argmax -> gradient ascent."""

    name = NAME

    def __init__(self, *, x0: Any, bounds: Any, rng: Any, **options: Any) -> None:
        super().__init__(x0=x0, bounds=bounds, rng=rng)
        self.options = parse_options(NAME, SurrogateOptions, options)
        self.design = choose_design(self.dimension, self.options)
        span = self.options.span
        self._design_low = np.clip(self._x0_unit - span / 2, 0.0, 1.0 - span)
        spacing = span / (self.design.levels - 1)
        self._probe = spacing / 2
        self._step = spacing / 2
        self._phase = "design"
        self._center: np.ndarray | None = None
        self._center_fitness = -np.inf
        self._gradient: np.ndarray | None = None
        self._surface: FittedSurface | None = None

    @property
    def phase(self) -> str:
        """``"design"``, ``"argmax"``, ``"probe"`` or ``"line"`` (the next batch's role)."""
        return self._phase

    def _to_design(self, u: np.ndarray) -> np.ndarray:
        return 2.0 * (u - self._design_low) / self.options.span - 1.0

    def _from_design(self, z: np.ndarray) -> np.ndarray:
        return np.clip(self._design_low + (z + 1.0) / 2.0 * self.options.span, 0.0, 1.0)

    def _propose(self) -> list[np.ndarray]:
        if self._phase == "design":
            z = 2.0 * self.design.runs / (self.design.levels - 1) - 1.0
            return [self._from_design(row) for row in z]
        if self._phase == "argmax":
            return [self._argmax_candidate()]
        assert self._center is not None
        if self._phase == "probe":
            eye = np.eye(self.dimension) * self._probe
            return [np.clip(self._center + sign * e, 0.0, 1.0) for e in eye for sign in (1, -1)]
        assert self._gradient is not None
        direction = self._gradient / np.linalg.norm(self._gradient)
        return [np.clip(self._center + k * self._step * direction, 0.0, 1.0) for k in (1, 2)]

    def _argmax_candidate(self) -> np.ndarray:
        assert self._surface is not None and self._center is not None
        starts = [np.zeros(self.dimension), np.clip(self._to_design(self._center), -1, 1)]
        return self._from_design(self._surface.argmax(starts))

    def _update(self, batch: list[np.ndarray], fitness: np.ndarray) -> None:
        improved = self._adopt_best(batch, fitness)
        if self._phase == "design":
            z = np.array([self._to_design(u) for u in batch])
            self._surface = FittedSurface(z, fitness, self.design.model)
            self._phase = "argmax"
        elif self._phase == "argmax":
            self._phase = "probe"
        elif self._phase == "probe":
            self._gradient = self._probe_gradient(batch, fitness)
            self._phase = "probe" if self._gradient is None else "line"
            if self._gradient is None:
                self._shrink()
        else:
            if improved:
                index = int(np.argmax(fitness))
                self._step = min(self._step * (index + 1), 0.5)
            else:
                self._shrink()
            self._phase = "probe"

    def _adopt_best(self, batch: list[np.ndarray], fitness: np.ndarray) -> bool:
        index = int(np.argmax(fitness))
        if fitness[index] > self._center_fitness:
            self._center, self._center_fitness = batch[index], float(fitness[index])
            return True
        return False

    def _probe_gradient(self, batch: list[np.ndarray], fitness: np.ndarray) -> np.ndarray | None:
        plus, minus = np.array(batch[0::2]), np.array(batch[1::2])
        spread = np.diag(plus - minus)
        gradient = np.where(
            spread > 0, (fitness[0::2] - fitness[1::2]) / np.where(spread > 0, spread, 1.0), 0.0
        )
        return gradient if np.linalg.norm(gradient) > 0 else None

    def _shrink(self) -> None:
        floor = self.options.min_step
        self._step = max(self._step / 2, floor)
        self._probe = max(self._probe / 2, floor)
