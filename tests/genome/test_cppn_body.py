"""CPPN body genomes: layout, reproducible variation that keeps genomes valid, JSON round trip,
bad documents named."""

from __future__ import annotations

import json

import numpy as np
import pytest

from genome.body import BodyLimits
from genome.body_encoding import any_body_from_json, any_body_to_json, random_body_genome
from genome.cppn_body import (
    CppnBodyGenome,
    body_cppn_config,
    body_cppn_layout,
    cppn_body_to_dict,
    crossover_cppn_body,
    mutate_cppn_body,
    random_cppn_body,
)
from genome.errors import GenomeError

LIMITS = BodyLimits(max_modules=15, max_depth=6)


def test_layouts_name_every_child_type_plus_none_rotation_size_and_params() -> None:
    robogen = body_cppn_layout("robogen")
    assert robogen.module_types == ("brick", "active_hinge")
    assert robogen.num_outputs == 1 + 2 + 1 + 1  # none, types, rotation, size (no params)
    yamor = body_cppn_layout("yamor")
    assert yamor.module_types == ("yamor",)
    assert body_cppn_config("robogen").num_inputs == 4


def test_same_generator_state_same_genomes_and_parents_unchanged() -> None:
    a = random_cppn_body("robogen", np.random.default_rng(1), LIMITS)
    assert a == random_cppn_body("robogen", np.random.default_rng(1), LIMITS)
    b = random_cppn_body("robogen", np.random.default_rng(2), LIMITS)
    before = (any_body_to_json(a), any_body_to_json(b))
    child = crossover_cppn_body(a, b, np.random.default_rng(3))
    assert child == crossover_cppn_body(a, b, np.random.default_rng(3))
    assert mutate_cppn_body(child, np.random.default_rng(4)) == mutate_cppn_body(
        child, np.random.default_rng(4)
    )
    assert (any_body_to_json(a), any_body_to_json(b)) == before
    assert child.limits == LIMITS and child.family == "robogen"


@pytest.mark.parametrize("family", ["robogen", "yamor"])
def test_variation_keeps_genomes_valid_and_json_round_trips(family: str) -> None:
    rng = np.random.default_rng(5)
    genomes = [random_cppn_body(family, rng, LIMITS) for _ in range(4)]
    for step in range(30):
        a, b = genomes[step % 4], genomes[(step + 1) % 4]
        child = mutate_cppn_body(crossover_cppn_body(a, b, rng), rng)
        child.check()
        text = any_body_to_json(child)
        assert any_body_from_json(text) == child
        genomes[step % 4] = child


def test_tree_and_cppn_documents_share_one_reader() -> None:
    rng = np.random.default_rng(0)
    tree = random_body_genome("tree", "robogen", rng, LIMITS)
    cppn = random_body_genome("cppn", "robogen", rng, LIMITS)
    assert any_body_from_json(any_body_to_json(tree)) == tree
    assert isinstance(any_body_from_json(any_body_to_json(cppn)), CppnBodyGenome)
    with pytest.raises(GenomeError, match="unknown body encoding 'grammar'"):
        random_body_genome("grammar", "robogen", rng, LIMITS)


def _document() -> dict:
    return cppn_body_to_dict(random_cppn_body("robogen", np.random.default_rng(7), LIMITS))


def _without_output(data: dict, key: int) -> dict:
    cppn = data["cppn"]
    cppn["nodes"] = [n for n in cppn["nodes"] if n["key"] != key]
    cppn["connections"] = [c for c in cppn["connections"] if c["out"] != key]
    return data


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: _without_output(d, 3), r"body.json: CPPN genome 0 lacks output nodes \[3\]"),
        (lambda d: {**d, "kind": "grammar"}, "body.json: field 'kind' must be 'body' or"),
        (lambda d: {**d, "family": "lego"}, "body.json: field 'family'"),
        (lambda d: {**d, "max_modules": 0}, "body.json: field 'max_modules' must be an integer"),
        (lambda d: {k: v for k, v in d.items() if k != "cppn"}, "body.json: missing field 'cppn'"),
    ],
)
def test_bad_documents_raise_one_error_naming_source_and_field(edit, message: str) -> None:
    with pytest.raises(GenomeError, match=message):
        any_body_from_json(json.dumps(edit(_document())), source="body.json")
