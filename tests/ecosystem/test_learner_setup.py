"""The learner factory of infancy: seeds, pairings of learners and brains, born candidates."""

from __future__ import annotations

import numpy as np
import pytest

from bodies.library import reference_plan
from brains import make_brain
from brains.base import BrainError
from ecosystem.life.learner_setup import prepare_infancy, seed_sequence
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
