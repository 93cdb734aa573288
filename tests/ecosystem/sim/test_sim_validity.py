"""The validity rules: every way a robot's state turns invalid is named."""

from __future__ import annotations

import math

import pytest

from ecosystem.sim.validity import EXPLODING, FLUNG, NAN, OK, ValidityRules

RULES = ValidityRules(max_joint_speed_rad_s=100.0, max_base_travel_m=0.5, max_base_height_m=2.0)


@pytest.mark.parametrize(
    ("angles", "velocities", "reason"),
    [
        ([0.1, -0.2], [5.0, -7.0], OK),
        ([], [], OK),
        ([math.nan, 0.0], [0.0, 0.0], NAN),
        ([0.0, 0.0], [0.0, math.inf], NAN),
        ([0.0, 0.0], [1.0, -150.0], EXPLODING),
    ],
)
def test_joint_states_are_named(angles: list[float], velocities: list[float], reason: str) -> None:
    assert RULES.joints(angles, velocities) == reason


@pytest.mark.parametrize(
    ("position", "reason"),
    [
        ((0.3, 0.3, 0.1), OK),
        ((0.4, 0.4, 0.1), FLUNG),
        ((0.0, 0.0, 2.5), FLUNG),
        ((math.nan, 0.0, 0.1), NAN),
        ((0.0, 0.0, math.nan), NAN),
        ((math.inf, 0.0, 0.1), NAN),
    ],
)
def test_base_states_are_named(position: tuple[float, float, float], reason: str) -> None:
    assert RULES.base(position, (0.0, 0.0, 0.1)) == reason


def test_targets_with_a_nan_are_named() -> None:
    assert RULES.targets([0.1, 0.2]) == OK
    assert RULES.targets([0.1, math.nan]) == NAN
