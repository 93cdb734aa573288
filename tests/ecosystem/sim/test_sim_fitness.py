"""Fitness terms (paper 001 speed)."""

from __future__ import annotations

import numpy as np
import pytest

from ecosystem.sim.errors import SimError
from ecosystem.sim.fitness import speed_terms, trajectory_fitness


def test_speed_is_planar_displacement_in_cm_per_s() -> None:
    path = np.array([[1.0, 1.0, 0.1], [5.0, 9.0, 3.0], [4.0, 5.0, 0.5]])
    terms = speed_terms(path, duration_s=10.0)
    assert (terms["dx_m"], terms["dy_m"], terms["displacement_m"]) == pytest.approx((3, 4, 5))
    assert terms["speed_cm_s"] == pytest.approx(100 * 5 / 10)
    assert trajectory_fitness("speed", path, 10.0, "ok")[0] == pytest.approx(50.0)
    assert trajectory_fitness("speed", path, 10.0, "flung")[0] == 0.0
    assert speed_terms(path[:1], 0.0)["speed_cm_s"] == 0.0
    with pytest.raises(SimError, match="unknown fitness 'x'"):
        trajectory_fitness("x", path, 1.0, "ok")
