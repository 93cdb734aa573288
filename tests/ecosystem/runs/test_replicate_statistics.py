"""Statistics over replicate runs on known samples: U and A by hand and against scipy, spreads,
and curves of runs of different lengths."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import mannwhitneyu, norm

from ecosystem.runs.replicate_statistics import aggregate_curves, compare, spread, vargha_delaney_a


def test_separated_samples_by_hand() -> None:
    # every a below every b: U_a = 0, A = 0; exact p = 2 / C(6, 3) = 0.1
    result = compare([1.0, 2.0, 3.0], [4.0, 5.0, 6.0])
    assert (result.n_a, result.n_b, result.u, result.a) == (3, 3, 0.0, 0.0)
    assert result.p == pytest.approx(0.1)
    mirrored = compare([4.0, 5.0, 6.0], [1.0, 2.0, 3.0])
    assert (mirrored.u, mirrored.a) == (9.0, 1.0)
    assert mirrored.p == pytest.approx(0.1)


def test_tied_samples_by_hand() -> None:
    a, b = [1.0, 2.0, 2.0, 3.0], [2.0, 3.0, 4.0]
    # pairs a > b plus half the ties: 1 -> 0; 2 -> 0.5 (twice); 3 -> 1 + 0.5: U_a = 2.5 of 12
    result = compare(a, b)
    assert result.u == 2.5
    assert result.a == pytest.approx(2.5 / 12)
    # normal approximation: mean 6, tie-corrected variance 12/12 (8 - (24 + 6) / 42), continuity
    z = (abs(2.5 - 6.0) - 0.5) / math.sqrt(8.0 - 30.0 / 42.0)
    assert result.p == pytest.approx(2.0 * norm.sf(z), rel=1e-9)
    assert result.p == pytest.approx(0.26638, abs=1e-5)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_u_and_a_agree_with_scipy_on_random_samples(seed: int) -> None:
    rng = np.random.default_rng(seed)
    a = np.round(rng.normal(0.0, 1.0, size=30), 1)  # rounded: ties happen
    b = np.round(rng.normal(0.4, 1.0, size=25), 1)
    result = compare(a, b)
    reference = mannwhitneyu(a, b, alternative="two-sided")
    assert result.u == pytest.approx(float(reference.statistic))
    assert result.p == pytest.approx(float(reference.pvalue))
    assert result.a == pytest.approx(result.u / (30 * 25))
    assert vargha_delaney_a(b, a) == pytest.approx(1.0 - result.a)


def test_identical_constant_samples_are_no_effect() -> None:
    result = compare([2.0, 2.0], [2.0, 2.0, 2.0])
    assert (result.p, result.a, result.u) == (1.0, 0.5, 3.0)


def test_empty_or_nan_samples_are_refused() -> None:
    with pytest.raises(ValueError, match="sample b"):
        compare([1.0], [])
    with pytest.raises(ValueError, match="NaN"):
        vargha_delaney_a([1.0, math.nan], [2.0])


def test_spread_quartiles_and_missing_values() -> None:
    s = spread([4.0, 1.0, 3.0, 2.0, math.nan])
    assert (s.n, s.median, s.q1, s.q3) == (4, 2.5, 1.75, 3.25)
    empty = spread([])
    assert empty.n == 0 and math.isnan(empty.median)


def test_curves_of_different_lengths_count_only_where_runs_have_values() -> None:
    long = ([1, 2, 3, 4], [1.0, 2.0, 3.0, 4.0])
    medium = ([1, 2, 3], [3.0, 4.0, 5.0])
    short = ([1, 2], [5.0, 6.0])
    band = aggregate_curves([long, medium, short])
    assert band.x == (1.0, 2.0, 3.0, 4.0)
    assert band.n == (3, 3, 2, 1)
    assert band.median == (3.0, 4.0, 4.0, 4.0)  # x = 3: (3, 5); x = 4: the long run alone
    assert band.q1 == (2.0, 3.0, 3.5, 4.0)
    assert band.q3 == (4.0, 5.0, 4.5, 4.0)


def test_curves_on_different_x_values_are_merged_by_x() -> None:
    band = aggregate_curves([([0, 10], [1.0, 2.0]), ([5, 10], [3.0, 4.0])])
    assert band.x == (0.0, 5.0, 10.0) and band.n == (1, 1, 2)
    assert band.median == (1.0, 3.0, 3.0)
    with pytest.raises(ValueError, match="2 x values but 1"):
        aggregate_curves([([0, 1], [1.0])])


def test_spread_as_json_gives_median_quartiles_and_count() -> None:
    from ecosystem.runs.replicate_statistics import spread_json

    assert spread_json([1.0, 2.0, 3.0, 4.0, 5.0]) == {"median": 3.0, "q1": 2.0, "q3": 4.0, "n": 5}
