"""The surrogate framework's stages on paper 003's four factors: the L25 design, the surface
fit, its argmax."""

from __future__ import annotations

import itertools

import numpy as np

from learners.surrogate import FittedSurface, SurrogateOptions, choose_design, quadratic_features


def test_four_factors_get_an_l25_whose_every_column_pair_holds_each_level_pair_once() -> None:
    design = choose_design(4, SurrogateOptions())
    assert design.name == "L25(5^6)" and design.levels == 5 and design.model == "full"
    runs = design.runs
    assert runs.shape == (25, 4)
    for a, b in itertools.combinations(range(4), 2):
        pairs = sorted(zip(runs[:, a].tolist(), runs[:, b].tolist(), strict=True))
        assert pairs == sorted(itertools.product(range(5), repeat=2))


def _known_surface(z: np.ndarray) -> np.ndarray:
    z = np.atleast_2d(z)
    centre = np.array([0.3, -0.5, 0.1, 0.6])
    d = z - centre
    return 2.0 - (d**2 * [1.0, 2.0, 0.5, 1.5]).sum(axis=1) + 0.4 * d[:, 0] * d[:, 1]


def test_least_squares_recovers_a_known_quadratic_exactly_from_the_design() -> None:
    design = choose_design(4, SurrogateOptions())
    z = 2.0 * design.runs / (design.levels - 1) - 1.0
    surface = FittedSurface(z, _known_surface(z), "full")
    probe = np.random.default_rng(0).uniform(-1, 1, size=(50, 4))
    np.testing.assert_allclose(quadratic_features(probe, "full") @ surface.coefficients,
                               _known_surface(probe), atol=1e-10)


def test_argmax_of_a_known_surface_inside_and_on_the_box() -> None:
    design = choose_design(4, SurrogateOptions())
    z = 2.0 * design.runs / (design.levels - 1) - 1.0
    surface = FittedSurface(z, _known_surface(z), "full")
    best = surface.argmax([np.zeros(4)])
    # 2 - sum(w d^2) + 0.4 d0 d1 is concave (w0 w1 > 0.04) and stationary at d = 0
    np.testing.assert_allclose(best, [0.3, -0.5, 0.1, 0.6], atol=1e-5)
    shifted = FittedSurface(z, _known_surface(z - np.array([1.0, 0.0, 0.0, 0.0])), "full")
    assert shifted.argmax([np.zeros(4)])[0] == 1.0  # the maximum lies beyond the box: clipped
