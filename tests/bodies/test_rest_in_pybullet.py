"""Developed bodies build in PyBullet (``ecosystem.sim.build``) and rest with their joints at zero.

Reference bodies are built standing in their development pose and must stay put from the first
step. A random body need not be statically stable in its development pose (a limb may stick out
over the edge), so it first settles (``SETTLE_S``) and must then rest: over 5 s its base moves less
than 1 cm, and the episode ends "ok" (no NaN, no explosion)."""

from __future__ import annotations

import numpy as np
import pytest

from bodies.develop import develop
from bodies.library import reference_plan
from bodies.plan import BodyPlan
from ecosystem.sim.episode import EpisodeSettings, run_episode
from genome.body import BodyLimits, random_body

REST_S = 5.0
SETTLE_S = 2.0
TOLERANCE_M = 0.01


class HoldAtZero:
    """A controller that keeps every servo at angle 0."""

    def __init__(self, n_joints: int) -> None:
        self.targets = np.zeros(n_joints)

    def control(self, dt_s: float, sensors: object) -> np.ndarray:
        return self.targets


def _drift_m(plan: BodyPlan, settle_s: float) -> tuple[str, float]:
    settings = EpisodeSettings(seconds=REST_S, settle_s=settle_s, sample_hz=10.0)
    outcome = run_episode(plan, HoldAtZero(len(plan.active_joints)), settings)
    positions = outcome.base_positions_m
    return outcome.reason, float(np.max(np.linalg.norm(positions - positions[0], axis=1)))


@pytest.mark.parametrize("name", ["gecko", "spider", "snake", "yamor-i", "yamor-t", "yamor-h"])
def test_reference_bodies_rest_from_the_first_step(name: str) -> None:
    reason, drift = _drift_m(reference_plan(name), settle_s=0.0)
    assert reason == "ok"
    assert drift < TOLERANCE_M


@pytest.mark.parametrize("family", ["robogen", "yamor"])
def test_random_bodies_build_and_rest(family: str) -> None:
    rng = np.random.default_rng(17)
    for _ in range(5):
        plan = develop(random_body(family, rng, BodyLimits(max_modules=15)))
        reason, drift = _drift_m(plan, settle_s=SETTLE_S)
        assert reason == "ok"
        assert drift < TOLERANCE_M, f"{len(plan.modules)} modules drifted {drift:.4f} m"


@pytest.mark.slow
@pytest.mark.parametrize("family", ["robogen", "yamor"])
def test_many_random_bodies_rest(family: str) -> None:
    rng = np.random.default_rng(1234)
    for _ in range(40):
        plan = develop(random_body(family, rng, BodyLimits(max_modules=20)))
        reason, drift = _drift_m(plan, settle_s=SETTLE_S)
        assert reason == "ok"
        assert drift < TOLERANCE_M, f"{len(plan.modules)} modules drifted {drift:.4f} m"
