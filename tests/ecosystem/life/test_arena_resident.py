"""A resident of the arena holds its genotype as a value; JSON only in its stored row."""

from __future__ import annotations

from ecosystem.life.inheritance import passed_on
from genome.brain_genome import brain_genome_to_json
from genome.genotype import genotype_to_json
from tests.ecosystem.arena_fakes import GENOTYPE, resident
from tests.ecosystem.evolve_fakes import fake_brain

LEARNED = fake_brain([0.5, -0.25, 1.0])


def test_a_child_inherits_the_learned_brain_only_when_learning_is_inherited() -> None:
    r = resident(1)
    r.learned = LEARNED
    assert passed_on(r.genotype, r.learned, "lamarckian").brain == LEARNED
    assert passed_on(r.genotype, r.learned, "lamarckian").body == GENOTYPE.body
    assert passed_on(r.genotype, r.learned, "baldwinian") == GENOTYPE
    assert passed_on(r.genotype, r.learned, "darwinian") == GENOTYPE


def test_before_it_has_learned_a_resident_passes_on_its_genotype_as_conceived() -> None:
    r = resident(1)
    assert passed_on(r.genotype, r.learned, "lamarckian") == GENOTYPE


def test_its_stored_row_holds_the_genotype_and_the_learned_brain_as_json() -> None:
    r = resident(2)
    body_json, brain_json = genotype_to_json(GENOTYPE)
    row = r.record()
    assert (row.body_genome, row.brain_genome, row.learned_brain) == (body_json, brain_json,
                                                                      brain_json)
    r.learned = LEARNED
    assert r.record().learned_brain == brain_genome_to_json(LEARNED)
    assert r.genotype == GENOTYPE  # learning never changes the genotype it was conceived with
