"""Every brain of the registry answers the one brain interface (brains.base.Brain) alike."""

from __future__ import annotations

import numpy as np
import pytest

from bodies.library import reference_plan
from brains import BRAIN_NAMES, make_brain
from brains.base import GenomeVariation, Sensors
from genome.brain_genome import brain_genome_from_json, brain_genome_to_json

VARIATION = GenomeVariation(crossover_probability=0.5, mutation_rate=1.0, mutation_sigma=0.1)


@pytest.mark.parametrize("name", BRAIN_NAMES)
def test_a_random_genome_round_trips_and_drives_the_body(name: str) -> None:
    brain = make_brain(name, reference_plan("spider"))
    genome = brain.random_genome(np.random.default_rng(3))
    assert brain_genome_from_json(brain_genome_to_json(genome)) == genome
    controller = brain.controller_for(brain.born_candidate(genome))
    n = len(reference_plan("spider").active_joints)
    sensors = Sensors(time_s=0.0, joint_angles_rad=np.zeros(n), joint_velocities_rad_s=np.zeros(n))
    assert controller.control(1 / 60, sensors).shape == (n,)
    assert brain.learned_genome(brain.born_candidate(genome)) == genome


@pytest.mark.parametrize("name", BRAIN_NAMES)
def test_a_child_genome_is_reproducible_and_leaves_its_parents_alone(name: str) -> None:
    brain = make_brain(name, reference_plan("spider"))
    a, b = (brain.random_genome(np.random.default_rng(s)) for s in (1, 2))
    a_text, b_text = brain_genome_to_json(a), brain_genome_to_json(b)

    def child(seed: int) -> str:
        rngs = np.random.default_rng(seed), np.random.default_rng(seed + 100)
        return brain_genome_to_json(brain.child_genome(a, b, *rngs, VARIATION))

    assert child(5) == child(5)
    assert child(5) not in (a_text, b_text)  # mutation rate 1: the child differs from both
    assert (brain_genome_to_json(a), brain_genome_to_json(b)) == (a_text, b_text)


@pytest.mark.parametrize("name", BRAIN_NAMES)
def test_the_learner_start_matches_the_genome_kind(name: str) -> None:
    brain = make_brain(name, reference_plan("gecko"))
    start = brain.learner_start(brain.genome_kind, None, np.random.default_rng(0))
    keys = {"vector": {"x0", "bounds"}, "cppn": {"cppn_config"}}[brain.genome_kind]
    assert set(start.arguments()) == keys
