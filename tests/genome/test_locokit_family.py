"""The LocoKit gene vocabulary through the genome and development machinery (random, mutate,
crossover, JSON, develop)."""

from __future__ import annotations

import numpy as np
import pytest

from bodies.catalog.locokit import STICK_LENGTH_LIMITS_M
from bodies.develop import develop
from genome.body import BodyLimits, iter_sites, random_body, validate_body
from genome.families import FAMILIES
from genome.families.locokit import STICK_LENGTH_M
from genome.serialize import body_from_json, body_to_json
from genome.variation import crossover_body, mutate_body

LIMITS = BodyLimits(max_modules=12, max_depth=6)


def test_locokit_is_registered_with_sticks_connectors_actuators() -> None:
    family = FAMILIES["locokit"]
    assert set(family.type_names) == {"connector", "stick", "actuator"}
    stick = family.kind("stick")
    assert [p.name for p in stick.params] == ["length_m"]
    assert (STICK_LENGTH_M.lower, STICK_LENGTH_M.upper) == STICK_LENGTH_LIMITS_M


@pytest.mark.parametrize("seed", range(8))
def test_random_mutated_and_crossed_bodies_are_valid_and_develop(seed: int) -> None:
    rng = np.random.default_rng(seed)
    a, b = random_body("locokit", rng, LIMITS), random_body("locokit", rng, LIMITS)
    for genome in (a, mutate_body(a, rng, LIMITS), crossover_body(a, b, rng, LIMITS)):
        validate_body(genome)
        assert genome.family == "locokit"
        plan = develop(genome)
        assert plan.family == "locokit"
        assert all(j.kind == "continuous" for j in plan.active_joints)
        assert body_from_json(body_to_json(genome)) == genome


def test_same_seed_same_body_and_stick_lengths_within_limits() -> None:
    one = random_body("locokit", np.random.default_rng(3), LIMITS)
    two = random_body("locokit", np.random.default_rng(3), LIMITS)
    assert one == two
    lengths = [s.gene.params[0] for s in iter_sites(one.root) if s.gene.module_type == "stick"]
    assert all(STICK_LENGTH_M.lower <= v <= STICK_LENGTH_M.upper for v in lengths)
