"""Statistics over replicate runs: median and interquartile range, curves of runs of different
lengths, and the two-sided Mann-Whitney U test with the Vargha-Delaney effect size A.

Quartiles are numpy's default (linear interpolation between order statistics). The U test is
``scipy.stats.mannwhitneyu(a, b, alternative="two-sided")`` (exact p for small samples without
ties, else the normal approximation with tie and continuity correction); ``u`` is the statistic
of the first sample, ``U_a = #(a_i > b_j) + 0.5 #(a_i = b_j)``, so that ``A = U_a / (n_a n_b)``,
the probability that a run of the first group beats one of the second (ties counting half):
0.5 is no effect; Vargha and Delaney (2000) call ``|A - 0.5|`` >= 0.06 small, >= 0.14 medium and
>= 0.21 large.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, kw_only=True)
class Spread:
    """The median and quartiles of ``n`` values (NaN when ``n`` is 0)."""

    n: int
    median: float
    q1: float
    q3: float


def spread(values: Sequence[float]) -> Spread:
    """Median and quartiles of the finite ``values`` (NaN and infinities are left out)."""
    data = np.asarray(values, dtype=float)
    data = data[np.isfinite(data)]
    if not len(data):
        return Spread(n=0, median=math.nan, q1=math.nan, q3=math.nan)
    q1, median, q3 = np.percentile(data, [25, 50, 75])
    return Spread(n=len(data), median=float(median), q1=float(q1), q3=float(q3))


def spread_json(values: Sequence[float]) -> dict[str, float]:
    """:func:`spread` as a JSON object: ``median``, ``q1``, ``q3`` and ``n``."""
    s = spread(values)
    return {"median": s.median, "q1": s.q1, "q3": s.q3, "n": s.n}


@dataclass(frozen=True, kw_only=True)
class Band:
    """Median and interquartile range across runs at each ``x``; ``n`` runs reach that ``x``."""

    x: tuple[float, ...]
    median: tuple[float, ...]
    q1: tuple[float, ...]
    q3: tuple[float, ...]
    n: tuple[int, ...]


def aggregate_curves(curves: Sequence[tuple[Sequence[float], Sequence[float]]]) -> Band:
    """The :class:`Band` of runs' curves ``(x, y)``: at every ``x`` any run has, the spread of
    the runs that have a value there. A run that stopped early (killed, or a shorter
    experiment) counts only where it has values: nothing is carried forward or filled in."""
    at: dict[float, list[float]] = {}
    for x, y in curves:
        if len(x) != len(y):
            raise ValueError(f"a curve has {len(x)} x values but {len(y)} y values")
        for xi, yi in zip(x, y, strict=True):
            at.setdefault(float(xi), []).append(float(yi))
    xs = sorted(at)
    spreads = [spread(at[x]) for x in xs]
    return Band(
        x=tuple(xs),
        median=tuple(s.median for s in spreads),
        q1=tuple(s.q1 for s in spreads),
        q3=tuple(s.q3 for s in spreads),
        n=tuple(s.n for s in spreads),
    )


def vargha_delaney_a(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray) -> float:
    """P(a run of ``a`` beats one of ``b``) + 0.5 P(tie), counted over all pairs."""
    x, y = _sample(a, "a"), _sample(b, "b")
    greater = (x[:, None] > y[None, :]).sum()
    ties = (x[:, None] == y[None, :]).sum()
    return float((greater + 0.5 * ties) / (len(x) * len(y)))


@dataclass(frozen=True, kw_only=True)
class Comparison:
    """Two samples compared: their sizes, U of the first, the two-sided p value and A."""

    n_a: int
    n_b: int
    u: float
    p: float
    a: float


def compare(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray) -> Comparison:
    """The two-sided Mann-Whitney U test of ``a`` against ``b`` and Vargha-Delaney A.

    When every value of both samples is the same, the test has nothing to rank: p is 1 and A
    0.5 (scipy would give NaN)."""
    from scipy.stats import mannwhitneyu

    x, y = _sample(a, "a"), _sample(b, "b")
    effect = vargha_delaney_a(x, y)
    if np.all(np.concatenate([x, y]) == x[0]):
        return Comparison(n_a=len(x), n_b=len(y), u=len(x) * len(y) / 2, p=1.0, a=effect)
    result = mannwhitneyu(x, y, alternative="two-sided")
    return Comparison(n_a=len(x), n_b=len(y), u=float(result.statistic),
                      p=float(result.pvalue), a=effect)


def _sample(values: Sequence[float] | np.ndarray, name: str) -> np.ndarray:
    data = np.asarray(values, dtype=float)
    if data.ndim != 1 or not len(data):
        raise ValueError(f"sample {name} must be a non-empty list of numbers")
    if not np.all(np.isfinite(data)):
        raise ValueError(f"sample {name} holds a NaN or infinite value")
    return data


__all__ = ["Band", "Comparison", "Spread", "aggregate_curves", "compare", "spread",
           "vargha_delaney_a"]
