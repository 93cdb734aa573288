"""Genotypes: a body genome and a brain genome of any kinds, as one value, and the two JSON texts
a store keeps of it."""

from __future__ import annotations

import numpy as np
import pytest

from genome.body import BodyLimits, random_body
from genome.brain_genome import BrainGenome
from genome.cppn import random_cppn
from genome.cppn_body import body_cppn_config, random_cppn_body
from genome.errors import GenomeError
from genome.genotype import Genotype, genotype_from_json, genotype_to_json
from genome.table import random_table
from genome.vector import VectorGenome

LIMITS = BodyLimits(max_modules=10, max_depth=4)


def _brains(rng: np.random.Generator) -> list[BrainGenome]:
    return [
        VectorGenome.from_arrays(["0/amplitude", "0/phase"], rng.random(2)),
        random_cppn(body_cppn_config("robogen"), rng),
        random_table("4-zone", 4, 12, rng),
    ]


@pytest.mark.parametrize("brain_kind", [0, 1, 2], ids=["vector", "cppn", "table"])
@pytest.mark.parametrize("encoding", ["tree", "cppn"])
def test_every_kind_of_genotype_round_trips_through_its_json_texts(
    encoding: str, brain_kind: int
) -> None:
    rng = np.random.default_rng(5)
    body = (random_body("robogen", rng, LIMITS) if encoding == "tree"
            else random_cppn_body("robogen", rng, LIMITS))
    genotype = Genotype(body=body, brain=_brains(rng)[brain_kind])
    body_json, brain_json = genotype_to_json(genotype)
    again = genotype_from_json(body_json, brain_json)
    assert again == genotype
    assert genotype_to_json(again) == (body_json, brain_json)


def test_a_bad_text_names_the_source_and_which_genome() -> None:
    rng = np.random.default_rng(1)
    body_json, brain_json = genotype_to_json(
        Genotype(body=random_body("robogen", rng, LIMITS), brain=_brains(rng)[0]))
    with pytest.raises(GenomeError, match="individual 7 body: not valid JSON"):
        genotype_from_json("{", brain_json, "individual 7")
    with pytest.raises(GenomeError, match="individual 7 brain"):
        genotype_from_json(body_json, '{"kind": "table"}', "individual 7")
