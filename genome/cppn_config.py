"""CPPN genome settings: a frozen :class:`CppnConfig` and the ``neat.Config`` it stands for.

neat-python parses its configuration from INI files only: :meth:`CppnConfig.to_neat_config` writes
the INI text to a temporary file. Innovation numbers are a pure function of the connection key
(:class:`KeyedInnovationTracker`, a Cantor pairing of the two node keys), so a genome's history
does not depend on which other genomes were mutated before it.
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import neat

from genome.errors import GenomeError

DEFAULT_ACTIVATIONS: tuple[str, ...] = ("sin", "cos", "gauss", "sigmoid", "tanh", "abs", "identity")
"""The CPPN activations of paper 001 (sine, cosine, Gaussian, sigmoid) plus tanh, abs, identity."""


def cos_activation(z: float) -> float:
    """Cosine with neat's input scaling and clamping for ``sin`` (cos(5z), z clamped to ±60)."""
    z = max(-60.0, min(60.0, 5.0 * z))
    return math.cos(z)


@dataclass(frozen=True, kw_only=True)
class CppnConfig:
    """NEAT settings for CPPN genomes; :meth:`to_neat_config` turns them into a ``neat.Config``.

    Defaults: a fully connected start (every input to every output, no hidden nodes), weights and
    biases drawn from N(0, 1) and clamped to ±``weight_limit`` / ±``bias_limit``, structural
    mutation rates favouring growth (add connection 0.3, add node 0.15, delete 0.1 / 0.05),
    activations :data:`DEFAULT_ACTIVATIONS` chosen at random for every node. The population and
    speciation fields are only used by learners that run a ``neat.Population``.
    """

    num_inputs: int = 6
    num_outputs: int = 3
    num_hidden: int = 0
    initial_connection: str = "full_direct"
    activation_options: tuple[str, ...] = DEFAULT_ACTIVATIONS
    activation_mutate_rate: float = 0.1
    aggregation_options: tuple[str, ...] = ("sum",)
    weight_init_stdev: float = 1.0
    weight_limit: float = 5.0
    weight_mutate_rate: float = 0.8
    weight_mutate_power: float = 0.5
    weight_replace_rate: float = 0.1
    bias_init_stdev: float = 1.0
    bias_limit: float = 5.0
    bias_mutate_rate: float = 0.7
    bias_mutate_power: float = 0.5
    bias_replace_rate: float = 0.1
    conn_add_prob: float = 0.3
    conn_delete_prob: float = 0.1
    node_add_prob: float = 0.15
    node_delete_prob: float = 0.05
    enabled_mutate_rate: float = 0.01
    compatibility_threshold: float = 3.0
    compatibility_disjoint_coefficient: float = 1.0
    compatibility_weight_coefficient: float = 0.5
    pop_size: int = 20
    elitism: int = 1
    survival_threshold: float = 0.2
    max_stagnation: int = 20

    def __post_init__(self) -> None:
        if self.num_inputs < 1 or self.num_outputs < 1:
            raise GenomeError(
                f"CppnConfig needs num_inputs >= 1 and num_outputs >= 1, "
                f"got {self.num_inputs} and {self.num_outputs}"
            )
        known = neat.activations.ActivationFunctionSet()
        known.add("cos", cos_activation)
        for name in self.activation_options:
            if not known.is_valid(name):
                raise GenomeError(f"CppnConfig.activation_options: unknown activation {name!r}")
        if not self.activation_options:
            raise GenomeError("CppnConfig.activation_options must not be empty")

    def to_ini(self) -> str:
        """The neat-python 2.0 INI text of this configuration."""
        return _INI_TEMPLATE.format(
            c=self,
            activations=" ".join(self.activation_options),
            aggregations=" ".join(self.aggregation_options),
        )

    def to_neat_config(self) -> neat.Config:
        """A fresh ``neat.Config`` (with ``cos`` registered and an innovation tracker set)."""
        handle, path = tempfile.mkstemp(suffix=".ini", prefix="cppn-")
        try:
            with os.fdopen(handle, "w") as stream:
                stream.write(self.to_ini())
            config = neat.Config(
                neat.DefaultGenome,
                neat.DefaultReproduction,
                neat.DefaultSpeciesSet,
                neat.DefaultStagnation,
                path,
            )
        except (RuntimeError, NameError, ValueError) as error:
            raise GenomeError(f"CppnConfig does not make a valid neat config: {error}") from error
        finally:
            os.unlink(path)
        config.genome_config.add_activation("cos", cos_activation)
        config.genome_config.innovation_tracker = KeyedInnovationTracker()
        return config

    @cached_property
    def shared_neat_config(self) -> neat.Config:
        """The neat config shared by the CPPN adapter and networks (callers must not change it)."""
        return self.to_neat_config()

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state.pop("shared_neat_config", None)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)


_INI_TEMPLATE = """
[NEAT]
fitness_criterion = max
fitness_threshold = 1e30
no_fitness_termination = True
pop_size = {c.pop_size}
reset_on_extinction = False

[DefaultGenome]
num_inputs = {c.num_inputs}
num_outputs = {c.num_outputs}
num_hidden = {c.num_hidden}
feed_forward = True
initial_connection = {c.initial_connection}
activation_default = random
activation_mutate_rate = {c.activation_mutate_rate}
activation_options = {activations}
aggregation_default = random
aggregation_mutate_rate = 0.0
aggregation_options = {aggregations}
bias_init_mean = 0.0
bias_init_stdev = {c.bias_init_stdev}
bias_init_type = gaussian
bias_max_value = {c.bias_limit}
bias_min_value = -{c.bias_limit}
bias_mutate_power = {c.bias_mutate_power}
bias_mutate_rate = {c.bias_mutate_rate}
bias_replace_rate = {c.bias_replace_rate}
response_init_mean = 1.0
response_init_stdev = 0.0
response_init_type = gaussian
response_max_value = 5.0
response_min_value = -5.0
response_mutate_power = 0.0
response_mutate_rate = 0.0
response_replace_rate = 0.0
weight_init_mean = 0.0
weight_init_stdev = {c.weight_init_stdev}
weight_init_type = gaussian
weight_max_value = {c.weight_limit}
weight_min_value = -{c.weight_limit}
weight_mutate_power = {c.weight_mutate_power}
weight_mutate_rate = {c.weight_mutate_rate}
weight_replace_rate = {c.weight_replace_rate}
enabled_default = True
enabled_mutate_rate = {c.enabled_mutate_rate}
enabled_rate_to_true_add = 0.0
enabled_rate_to_false_add = 0.0
compatibility_disjoint_coefficient = {c.compatibility_disjoint_coefficient}
compatibility_weight_coefficient = {c.compatibility_weight_coefficient}
conn_add_prob = {c.conn_add_prob}
conn_delete_prob = {c.conn_delete_prob}
node_add_prob = {c.node_add_prob}
node_delete_prob = {c.node_delete_prob}
single_structural_mutation = False
structural_mutation_surer = default

[DefaultSpeciesSet]
compatibility_threshold = {c.compatibility_threshold}

[DefaultStagnation]
species_fitness_func = max
max_stagnation = {c.max_stagnation}
species_elitism = 1

[DefaultReproduction]
elitism = {c.elitism}
survival_threshold = {c.survival_threshold}
min_species_size = 1
"""


def _zigzag(value: int) -> int:
    return 2 * value if value >= 0 else -2 * value - 1


def connection_innovation(input_key: int, output_key: int) -> int:
    """Innovation number of the connection ``input_key -> output_key`` (Cantor pairing)."""
    a, b = _zigzag(input_key), _zigzag(output_key)
    return (a + b) * (a + b + 1) // 2 + b + 1


class KeyedInnovationTracker(neat.InnovationTracker):  # type: ignore[misc]
    """Innovation numbers as a pure function of the connection key (no history, no counter).

    The same connection gets the same number in every genome, in every process, so crossover
    lines genes up by what they connect, and results do not depend on call order.
    """

    def get_innovation_number(
        self, input_node: int, output_node: int, mutation_type: str = "add_connection"
    ) -> int:
        return connection_innovation(input_node, output_node)


__all__ = [
    "DEFAULT_ACTIVATIONS",
    "CppnConfig",
    "KeyedInnovationTracker",
    "connection_innovation",
    "cos_activation",
]
