"""The learner factory of infancy: seeds, pairings of learners and brains, born candidates, the
tuned options and the config that records them."""

from __future__ import annotations

import numpy as np
import pytest

from bodies.library import reference_plan
from brains import make_brain
from brains.base import BrainError
from ecosystem.experiment.config import EvolveConfig, config_to_toml, parse_config, with_overrides
from ecosystem.life.learner_setup import (
    TUNED_OPTIONS,
    learner_options,
    prepare_infancy,
    seed_sequence,
    with_learner_options,
)
from genome.cppn import CppnGenome


def first_candidates(seed: int | np.random.SeedSequence) -> np.ndarray:
    setup = prepare_infancy("spsa", make_brain("cpg", reference_plan("gecko")), seed=seed)
    return np.asarray(setup.learner.ask(), dtype=float)


def test_child_seed_sequences_give_different_learner_streams() -> None:
    first, second = np.random.SeedSequence(7).spawn(2)  # same entropy, spawn keys (0,) and (1,)
    assert not np.array_equal(first_candidates(first), first_candidates(second))


def test_the_same_seed_gives_the_same_learner_and_the_caller_sequence_is_not_advanced() -> None:
    child = np.random.SeedSequence(7).spawn(2)[1]
    np.testing.assert_array_equal(first_candidates(child), first_candidates(child))
    assert child.n_children_spawned == 0
    np.testing.assert_array_equal(first_candidates(3), first_candidates(3))


def test_an_int_seed_is_the_seed_sequence_of_that_int() -> None:
    assert seed_sequence(5).generate_state(4).tolist() == (
        np.random.SeedSequence(5).generate_state(4).tolist()
    )


def test_a_cppn_learner_on_a_cppn_brain_evolves_cppns() -> None:
    brain = make_brain("cppn-cpg", reference_plan("gecko"))
    setup = prepare_infancy("neat", brain, seed=1, options={"population_size": 4})
    assert setup.brain is brain and setup.initial is None
    assert all(isinstance(c, CppnGenome) for c in setup.learner.ask())


def test_a_vector_learner_on_a_cppn_brain_tunes_its_direct_brain() -> None:
    brain = make_brain("cppn-cpg", reference_plan("gecko"))
    setup = prepare_infancy("es", brain, seed=1)
    assert setup.brain.genome_kind == "vector"
    assert isinstance(setup.initial, np.ndarray) and setup.initial.size == brain.n_parameters


def test_a_cppn_learner_needs_a_cppn_brain() -> None:
    with pytest.raises(BrainError, match="needs a CPPN brain"):
        prepare_infancy("neat", make_brain("cpg", reference_plan("gecko")), seed=1)


def test_learner_options_are_the_tuned_ones_overridden_by_the_given() -> None:
    assert learner_options("es", "cpg") == TUNED_OPTIONS[("es", "cpg")]
    assert learner_options("es", "cpg", {"sigma": 0.3, "max_sigma": 0.4}) == {
        "sigma": 0.3, "max_sigma": 0.4,
    }
    assert learner_options("neat", "cppn-cpg", {"population_size": 4}) == {"population_size": 4}


def test_the_infancy_learner_gets_the_tuned_options() -> None:
    brain = make_brain("cpg", reference_plan("gecko"))
    for learner in ("es", "power"):
        setup = prepare_infancy(learner, brain, seed=1)
        assert setup.learner.options.sigma == TUNED_OPTIONS[(learner, "cpg")]["sigma"]


def test_a_config_records_the_options_its_infancies_use() -> None:
    config = with_overrides(EvolveConfig(), {"infancy.learner": "power-es"})
    resolved = with_learner_options(config)
    assert resolved.infancy.options == TUNED_OPTIONS[("power-es", "cpg")]
    assert with_learner_options(resolved) == resolved
    overridden = with_overrides(config, {"infancy.options": {"sigma": 0.3}})
    assert with_learner_options(overridden).infancy.options == {"sigma": 0.3}
    assert parse_config(config_to_toml(resolved)) == resolved
