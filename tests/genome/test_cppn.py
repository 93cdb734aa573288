"""CPPN adapter on neat-python 2.0: values, determinism, private randomness, JSON, evaluation."""

from __future__ import annotations

import json
import pickle
import random

import neat
import numpy as np
import pytest

from genome.cppn import (
    DEFAULT_ACTIVATIONS,
    CppnConfig,
    CppnGenome,
    connection_innovation,
    crossover_cppn,
    mutate_cppn,
    random_cppn,
)
from genome.cppn_network import cppn_network
from genome.errors import GenomeError

CONFIG = CppnConfig()


def _grown(seed: int, steps: int = 25) -> CppnGenome:
    rng = np.random.default_rng(seed)
    genome = random_cppn(CONFIG, rng)
    for _ in range(steps):
        genome = mutate_cppn(genome, CONFIG, rng)
    return genome


def test_activation_set_contains_paper_functions() -> None:
    for name in ("sin", "cos", "gauss", "sigmoid", "tanh", "abs", "identity"):
        assert name in DEFAULT_ACTIVATIONS
    neat_config = CONFIG.to_neat_config()
    assert neat_config.genome_config.activation_defs.get("cos")(0.0) == 1.0
    assert neat_config.no_fitness_termination is True


def test_random_cppn_is_full_start_with_config_shape() -> None:
    genome = random_cppn(CONFIG, np.random.default_rng(0))
    assert [n.key for n in genome.nodes] == [0, 1, 2]
    assert len(genome.connections) == CONFIG.num_inputs * CONFIG.num_outputs
    assert all(n.activation in DEFAULT_ACTIVATIONS for n in genome.nodes)


def test_same_generator_state_gives_same_child() -> None:
    parent = _grown(3)
    a = mutate_cppn(parent, CONFIG, np.random.default_rng(7))
    b = mutate_cppn(parent, CONFIG, np.random.default_rng(7))
    assert a == b
    c = mutate_cppn(parent, CONFIG, np.random.default_rng(8))
    assert c != a


def test_result_does_not_depend_on_earlier_calls() -> None:
    """Node keys and innovations are history-free, so call order does not matter."""
    parent = _grown(4)
    first = mutate_cppn(parent, CONFIG, np.random.default_rng(11))
    for seed in range(20):  # unrelated work in between
        _grown(100 + seed, steps=3)
    again = mutate_cppn(parent, CONFIG, np.random.default_rng(11))
    assert first == again


def test_global_random_is_untouched() -> None:
    random.seed(1234)
    expected = [random.random() for _ in range(5)]
    random.seed(1234)
    rng = np.random.default_rng(0)
    genome = random_cppn(CONFIG, rng)
    genome = mutate_cppn(genome, CONFIG, rng)
    crossover_cppn(genome, random_cppn(CONFIG, rng), CONFIG, rng)
    assert [random.random() for _ in range(5)] == expected


def test_mutation_changes_child_not_parent_and_grows_structure() -> None:
    parent = _grown(5, steps=0)
    before = parent.to_json()
    sizes = [_grown(seed, steps=40).size for seed in range(5)]
    assert parent.to_json() == before
    assert max(nodes for nodes, _ in sizes) > CONFIG.num_outputs


def test_crossover_keeps_fitter_parents_structure() -> None:
    a, b = _grown(1), _grown(2)
    child = crossover_cppn(a, b, CONFIG, np.random.default_rng(0), key=9)
    assert child.key == 9
    child_conns = {(c.input_key, c.output_key) for c in child.connections}
    a_conns = {(c.input_key, c.output_key) for c in a.connections}
    assert child_conns <= a_conns
    assert {n.key for n in child.nodes} == {n.key for n in a.nodes}


def test_innovation_is_a_function_of_the_connection() -> None:
    genome = _grown(6)
    for conn in genome.connections:
        assert conn.innovation == connection_innovation(conn.input_key, conn.output_key)
    pairs = [(i, o) for i in range(-6, 10) for o in range(0, 10)]
    assert len({connection_innovation(i, o) for i, o in pairs}) == len(pairs)


def test_json_round_trip_and_pickle() -> None:
    genome = _grown(8)
    text = genome.to_json()
    assert json.loads(text)["schema"] == "tol-cppn/1"
    assert CppnGenome.from_json(text) == genome
    assert pickle.loads(pickle.dumps(genome)) == genome
    assert pickle.loads(pickle.dumps(CONFIG)) == CONFIG
    assert CppnGenome.from_neat(genome.to_neat()) == genome


@pytest.mark.parametrize(
    ("mangle", "message"),
    [
        (lambda d: d.update(schema="other/9"), "schema"),
        (lambda d: d.pop("nodes"), "missing field 'nodes'"),
        (lambda d: d["nodes"][0].update(bias="x"), r"nodes\[0\].*'bias'"),
        (lambda d: d["connections"][0].update(out=99), r"connections\[0\] refers to a missing"),
    ],
)
def test_bad_json_names_the_field(mangle, message) -> None:  # type: ignore[no-untyped-def]
    data = _grown(9).to_dict()
    mangle(data)
    with pytest.raises(GenomeError, match=message):
        CppnGenome.from_json(json.dumps(data), source="brain.json")


def test_genome_of_other_shape_is_rejected() -> None:
    genome = random_cppn(CppnConfig(num_inputs=3, num_outputs=1), np.random.default_rng(0))
    with pytest.raises(GenomeError, match="lacks output nodes"):
        mutate_cppn(genome, CONFIG, np.random.default_rng(0))


def test_vectorized_network_matches_neat() -> None:
    rows = np.random.default_rng(0).uniform(-1.5, 1.5, size=(40, CONFIG.num_inputs))
    for seed in range(6):
        genome = _grown(seed, steps=30)
        ours = cppn_network(genome, CONFIG).activate(rows)
        reference = neat.nn.FeedForwardNetwork.create(genome.to_neat(), CONFIG.to_neat_config())
        theirs = np.array([reference.activate(list(r)) for r in rows])
        np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=1e-12)


def test_unknown_activation_is_a_config_error() -> None:
    with pytest.raises(GenomeError, match="unknown activation 'wiggle'"):
        CppnConfig(activation_options=("sin", "wiggle"))
