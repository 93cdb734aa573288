"""CPPN growth: random CPPN bodies develop within limits, without overlaps, deterministically."""

from __future__ import annotations

import numpy as np
import pytest

from bodies.cppn_growth import grow_tree, random_mobile_cppn_body
from bodies.develop import develop
from bodies.geometry import overlapping_module_pairs
from genome.body import BodyLimits, count_modules, subtree_depth
from genome.cppn_body import random_cppn_body

LIMITS = BodyLimits(max_modules=20, max_depth=10)


def test_one_thousand_random_genomes_develop_within_limits_and_without_overlap() -> None:
    rng = np.random.default_rng(2024)
    sizes = []
    for _ in range(1000):
        genome = random_cppn_body("robogen", rng, LIMITS)
        tree = grow_tree(genome)
        plan = develop(genome)
        assert plan.pruned_genes == 0  # growth left nothing for development to prune
        assert len(plan.modules) == count_modules(tree.root) <= LIMITS.max_modules
        assert subtree_depth(tree.root) <= LIMITS.max_depth
        sizes.append(len(plan.modules))
    assert min(sizes) == 1 and max(sizes) == LIMITS.max_modules
    assert len(set(sizes)) >= 15  # a spread of sizes, not a pile at the limit


@pytest.mark.parametrize("family", ["robogen", "yamor"])
def test_grown_modules_never_interpenetrate(family: str) -> None:
    rng = np.random.default_rng(11)
    for _ in range(40):
        plan = develop(random_cppn_body(family, rng, LIMITS))
        assert overlapping_module_pairs(plan) == []


def test_development_is_deterministic() -> None:
    genome = random_cppn_body("yamor", np.random.default_rng(3), LIMITS)
    assert develop(genome) == develop(genome)
    assert grow_tree(genome) == grow_tree(genome)


def test_mobile_draws_have_an_active_joint_and_report_their_count() -> None:
    rng = np.random.default_rng(9)
    for _ in range(30):
        genome, draws = random_mobile_cppn_body("robogen", rng, LIMITS)
        assert develop(genome).active_joints and draws >= 1


def test_a_smaller_limit_caps_growth() -> None:
    small = BodyLimits(max_modules=3, max_depth=1)
    rng = np.random.default_rng(4)
    for _ in range(50):
        tree = grow_tree(random_cppn_body("robogen", rng, small))
        assert count_modules(tree.root) <= 3 and subtree_depth(tree.root) <= 1
