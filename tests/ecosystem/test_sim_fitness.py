"""Fitness terms (paper 001 speed) and the validity checks."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from ecosystem.sim.errors import SimError
from ecosystem.sim.fitness import invalid_reason, speed_terms, trajectory_fitness

LIMITS: dict[str, Any] = {"period_s": 1 / 60, "flung_speed_m_s": 5.0,
                            "flung_height_m": 2.0, "exploding_joint_speed_rad_s": 100.0}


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


@pytest.mark.parametrize(
    ("state", "reason"),
    [
        ({}, "ok"),
        ({"base_step_m": math.nan}, "nan"),
        ({"joints_finite": False}, "nan"),
        ({"max_joint_speed_rad_s": math.inf}, "nan"),
        ({"base_step_m": 0.1}, "flung"),
        ({"base_height_m": 2.5}, "flung"),
        ({"max_joint_speed_rad_s": 150.0}, "exploding"),
    ],
)
def test_invalid_states_are_named(state: dict[str, float | bool], reason: str) -> None:
    values: dict[str, Any] = {
        "base_step_m": 0.01, "base_height_m": 0.05, "max_joint_speed_rad_s": 5.0, **state
    }
    assert invalid_reason(**values, **LIMITS) == reason
