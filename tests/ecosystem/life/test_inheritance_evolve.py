"""Inheritance modes: what a child inherits of its parents' learning."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from brains.direct import DirectBrain
from ecosystem.experiment.run_rows import IndividualRow
from ecosystem.experiment.typed_toml import ConfigError
from ecosystem.life.inheritance import Parent, check_mode, parent_from_row, passes_on_learning
from genome.brain_genome import BrainGenome
from genome.brain_genome import brain_genome_to_json as brain_to_json
from genome.genotype import Genotype
from genome.vector import VectorGenome


@dataclasses.dataclass(frozen=True)
class FakeSpec(DirectBrain):
    """A direct brain on joints '0' and '2' (amplitude in [0, 1], phase in [-3, 3])."""

    brain_name: str = "fake"

    def parameter_names(self) -> tuple[str, ...]:
        return ("0/amplitude", "0/phase", "2/amplitude", "2/phase")

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.array([0.0, -3.0, 0.0, -3.0]), np.array([1.0, 3.0, 1.0, 3.0])

    def initial_parameters(self, rng: np.random.Generator | None = None) -> np.ndarray:
        noise = rng.random(4) if rng is not None else np.zeros(4)
        return np.array([0.5, 0.0, 0.5, 0.0]) + 0.01 * noise


def test_matched_joints_keep_the_inherited_values_and_new_joints_start_fresh() -> None:
    parent = VectorGenome.from_arrays(["0/amplitude", "0/phase", "1/amplitude"], [0.9, 5.0, 0.2])
    child = FakeSpec().express_genome(parent, np.random.default_rng(0))
    assert child.names == FakeSpec().parameter_names()
    values = child.as_dict()
    assert values["0/amplitude"] == 0.9
    assert values["0/phase"] == 3.0  # clipped into the child's bounds
    fresh = FakeSpec().initial_parameters(np.random.default_rng(0))
    assert values["2/amplitude"] == fresh[2] and values["2/phase"] == fresh[3]
    assert "1/amplitude" not in values  # the parent's joint the child lacks is dropped


def row(born: str, learned: str) -> IndividualRow:
    """A stored individual whose learned brain genome is the JSON text ``learned``."""
    return IndividualRow(
        id=1, generation=0, slot=0, parents=(), born_at=0.0, finished_at=0.0, body_genome="{}",
        brain_genome=born, learned_brain=learned, fitness=1.0, initial_fitness=0.0,
        evaluations=2, curve=(0.0, 1.0), reason="ok", wall_s=0.0, descriptors={}, terms={},
    )


def stored_parent(born: Genotype, learned: BrainGenome, mode: str) -> Parent:
    """The individual of genotype ``born`` that learned ``learned``, read back from its row as
    a parent under ``mode``."""
    stored = row(brain_to_json(born.brain), brain_to_json(learned))
    return parent_from_row(stored, born, mode)  # type: ignore[arg-type]


def test_modes_pass_on_born_or_learned_genomes() -> None:
    from bodies.library import reference_genome

    born = Genotype(body=reference_genome("gecko"),
                    brain=VectorGenome.from_arrays(["0/amplitude"], [0.25]))
    learned = VectorGenome.from_arrays(["0/amplitude"], [0.75])
    assert stored_parent(born, learned, "lamarckian") == Parent(
        id=1, genotype=Genotype(body=born.body, brain=learned), fitness=1.0)
    assert stored_parent(born, learned, "baldwinian") == Parent(id=1, genotype=born, fitness=1.0)
    assert stored_parent(born, learned, "darwinian") == Parent(id=1, genotype=born, fitness=1.0)
    assert [passes_on_learning(m) for m in ("lamarckian", "baldwinian", "darwinian")] == [
        True, False, False]
    with pytest.raises(ConfigError, match="unknown inheritance mode 'lysenko'"):
        check_mode("lysenko")


# ------------------------------------------------------------------ with real genomes and brains


def evolve_config(brain: str, learner: str, mode: str):  # type: ignore[no-untyped-def]
    from ecosystem.experiment.config import EvolveConfig, with_overrides

    return with_overrides(EvolveConfig(), {
        "experiment.inheritance": mode, "brain.name": brain, "infancy.learner": learner,
        "brain.mutation_rate": 0.0, "brain.crossover_probability": 0.0,
        "body.crossover_probability": 0.0,
    })


def direct_parent(seed: int, mode: str) -> tuple[Parent, VectorGenome]:
    """A parent of a random body with a cpg brain under ``mode``, and the brain genome it
    passes on."""
    from bodies.develop import develop
    from brains import make_brain
    from genome.body import BodyLimits, random_body

    rng = np.random.default_rng(seed)
    while True:
        body = random_body("robogen", rng, BodyLimits(max_modules=8, max_depth=3))
        plan = develop(body)
        if len(plan.active_joints) >= 2:
            break
    spec = make_brain("cpg", plan)
    names = spec.parameter_names()
    low, high = spec.bounds()
    born = VectorGenome.from_arrays(names, spec.initial_parameters(rng))
    learned = VectorGenome.from_arrays(names, low + (high - low) * rng.random(len(names)))
    expected = learned if mode == "lamarckian" else born
    return stored_parent(Genotype(body=body, brain=born), learned, mode), expected


@pytest.mark.parametrize("mode", ["lamarckian", "baldwinian"])
def test_direct_brain_child_inherits_learned_or_born_values_by_joint_name(mode: str) -> None:
    from ecosystem.life.reproduction import Breeder

    parent, expected_genome = direct_parent(4, mode)
    breeder = Breeder(config=evolve_config("cpg", "es", mode))
    expected = expected_genome.as_dict()
    matched_on_other_bodies = 0
    for slot in range(4):
        child = breeder.conceive_child([parent], individual_id=2 + slot, generation=1, slot=slot)
        assert child.parents == (parent.id, parent.id)
        child_genome = child.genotype.brain
        assert isinstance(child_genome, VectorGenome)
        genome = child_genome.as_dict()
        shared = set(genome) & set(expected)
        assert all(genome[name] == expected[name] for name in shared)
        if child.genotype.body != parent.genotype.body:  # a mutated body: mapped by joint name
            matched_on_other_bodies += len(shared)
    assert matched_on_other_bodies > 0


@pytest.mark.parametrize("mode", ["lamarckian", "baldwinian"])
def test_cppn_child_inherits_the_learned_or_born_cppn(mode: str) -> None:
    from bodies.library import reference_genome, reference_plan
    from brains import CppnBrain, make_brain
    from ecosystem.life.reproduction import Breeder
    from genome.cppn import mutate_cppn, random_cppn

    brain = make_brain("cppn-cpg", reference_plan("spider"))
    assert isinstance(brain, CppnBrain)
    config = brain.cppn_config
    rng = np.random.default_rng(2)
    born = random_cppn(config, rng)
    learned = mutate_cppn(mutate_cppn(born, config, rng), config, rng)
    assert learned != born
    parent = stored_parent(Genotype(body=reference_genome("spider"), brain=born), learned, mode)
    breeder = Breeder(config=evolve_config("cppn-cpg", "neat", mode))
    child = breeder.conceive_child([parent], individual_id=2, generation=1, slot=0)
    assert child.genotype.brain == (learned if mode == "lamarckian" else born)
