"""Table genomes: random, per-site mutation, single-site crossover, JSON."""

from __future__ import annotations

import numpy as np
import pytest

from genome.brain_genome import brain_genome_from_json, brain_genome_to_json
from genome.errors import GenomeError
from genome.table import (
    TableGenome,
    crossover_table,
    mutate_table,
    random_table,
    table_from_dict,
    table_to_dict,
)


def test_random_tables_are_uniform_and_repeat_from_the_seed():
    a = random_table("4-zone", 4, 384, np.random.default_rng(3))
    b = random_table("4-zone", 4, 384, np.random.default_rng(3))
    assert a == b and len(a.values) == 384
    counts = np.bincount(random_table("x", 4, 40_000, np.random.default_rng(1)).array(),
                         minlength=4)
    assert np.all(np.abs(counts / 40_000 - 0.25) < 0.01)


def test_mutation_replaces_sites_at_the_rate_with_uniform_values():
    parent = TableGenome.from_array("binary", 2, np.zeros(100_000, dtype=int))
    child = mutate_table(parent, np.random.default_rng(0), rate=0.05)
    changed = np.mean(child.array() != parent.array())
    # half of the replacements draw the old value again: changed sites are pm / 2
    assert abs(changed - 0.025) < 0.002
    assert parent.array().sum() == 0  # the parent is unchanged
    assert mutate_table(parent, np.random.default_rng(0), rate=0.0) == parent


def test_single_site_crossover_takes_a_prefix_of_one_parent_and_a_suffix_of_the_other():
    a = TableGenome.from_array("binary", 2, np.zeros(50, dtype=int))
    b = TableGenome.from_array("binary", 2, np.ones(50, dtype=int))
    for seed in range(20):
        child = crossover_table(a, b, np.random.default_rng(seed)).array()
        cut = int(np.argmax(child))
        assert 1 <= cut < 50
        assert np.all(child[:cut] == 0) and np.all(child[cut:] == 1)


def test_json_round_trip_and_bad_data():
    genome = random_table("3-zone", 3, 135, np.random.default_rng(2))
    assert table_from_dict(table_to_dict(genome)) == genome
    assert brain_genome_from_json(brain_genome_to_json(genome)) == genome
    data = table_to_dict(genome)
    data["values"][7] = 3
    with pytest.raises(GenomeError, match="entry 7 is 3"):
        table_from_dict(data, "t.json")
    with pytest.raises(GenomeError, match="missing field 'layout'"):
        table_from_dict({"schema": 1, "kind": "table", "n_values": 2, "values": [0]}, "t.json")
