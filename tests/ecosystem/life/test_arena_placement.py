"""Placement of newborns: uniform within the disc, away from the others, inside the walls."""

from __future__ import annotations

import numpy as np

from ecosystem.life.arena.birth_placement import place, point_in_disc


def test_points_lie_in_the_disc_with_uniform_density() -> None:
    rng = np.random.default_rng(0)
    points = np.array([point_in_disc(rng, (1.0, -1.0), 2.0) for _ in range(20_000)])
    r = np.hypot(points[:, 0] - 1.0, points[:, 1] + 1.0)
    assert r.max() <= 2.0
    # uniform over the area: a quarter of the points within half the radius
    assert abs(np.mean(r <= 1.0) - 0.25) < 0.015


def test_a_placement_keeps_its_clearance_and_stays_inside() -> None:
    rng = np.random.default_rng(1)
    occupied = np.array([[0.0, 0.0], [0.5, 0.5]])
    for _ in range(200):
        p = place(rng, centre_xy=(0.0, 0.0), radius_m=2.0, occupied_xy=occupied,
                  clearance_m=0.6, half_size_m=1.5)
        assert p is not None
        assert np.min(np.hypot(*(occupied - (p.x_m, p.y_m)).T)) >= 0.6
        assert max(abs(p.x_m), abs(p.y_m)) <= 1.5 - 0.4
        assert 0.0 <= p.yaw_rad < 2 * np.pi


def test_no_placement_when_the_disc_is_full() -> None:
    rng = np.random.default_rng(2)
    grid = np.array([[x, y] for x in np.linspace(-1, 1, 9) for y in np.linspace(-1, 1, 9)])
    assert place(rng, centre_xy=(0.0, 0.0), radius_m=1.0, occupied_xy=grid,
                 clearance_m=0.5, half_size_m=4.0) is None


def test_placement_is_a_function_of_the_generator() -> None:
    a = place(np.random.default_rng(7), centre_xy=(0.0, 0.0), radius_m=2.0,
              occupied_xy=np.zeros((0, 2)), clearance_m=0.5, half_size_m=4.0)
    b = place(np.random.default_rng(7), centre_xy=(0.0, 0.0), radius_m=2.0,
              occupied_xy=np.zeros((0, 2)), clearance_m=0.5, half_size_m=4.0)
    assert a == b
