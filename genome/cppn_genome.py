"""CPPN genomes as values: frozen node and connection genes, neat conversion and JSON.

Input pins have neat keys ``-1 .. -num_inputs`` (input ``i`` is key ``-(i+1)``), outputs
``0 .. num_outputs-1``. A genome's JSON document carries the schema tag :data:`CPPN_SCHEMA`.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import neat

from genome.cppn_config import CppnConfig
from genome.errors import GenomeError

CPPN_SCHEMA = "tol-cppn/1"
"""Schema tag written into every CPPN genome JSON document."""


@dataclass(frozen=True, kw_only=True)
class CppnNode:
    """A neat node gene: ``activation(bias + response * aggregation(inputs))``."""

    key: int
    bias: float
    response: float
    activation: str
    aggregation: str
    time_constant: float = 1.0


@dataclass(frozen=True, kw_only=True)
class CppnConnection:
    """A neat connection gene ``input_key -> output_key``."""

    input_key: int
    output_key: int
    weight: float
    enabled: bool
    innovation: int


@dataclass(frozen=True, kw_only=True)
class CppnGenome:
    """A CPPN genome as a value: ``key`` (neat's genome id), nodes and connections sorted by key.

    Build one with :func:`random_cppn` (or :meth:`from_neat`); never changes after creation.
    """

    key: int
    nodes: tuple[CppnNode, ...]
    connections: tuple[CppnConnection, ...]

    @property
    def size(self) -> tuple[int, int]:
        """(number of nodes, number of enabled connections), as neat's ``genome.size()``."""
        return len(self.nodes), sum(1 for c in self.connections if c.enabled)

    @classmethod
    def from_neat(cls, genome: neat.DefaultGenome, key: int | None = None) -> CppnGenome:
        """Freeze a ``neat.DefaultGenome`` (its key unless ``key`` is given)."""
        nodes = tuple(
            CppnNode(
                key=int(k),
                bias=float(n.bias),
                response=float(n.response),
                activation=str(n.activation),
                aggregation=str(n.aggregation),
                time_constant=float(getattr(n, "time_constant", 1.0)),
            )
            for k, n in sorted(genome.nodes.items())
        )
        connections = tuple(
            CppnConnection(
                input_key=int(k[0]),
                output_key=int(k[1]),
                weight=float(c.weight),
                enabled=bool(c.enabled),
                innovation=int(c.innovation),
            )
            for k, c in sorted(genome.connections.items())
        )
        genome_key = int(genome.key if key is None else key)
        return cls(key=genome_key, nodes=nodes, connections=connections)

    def to_neat(self) -> neat.DefaultGenome:
        """A new, independent ``neat.DefaultGenome`` with these genes."""
        genome = neat.DefaultGenome(self.key)
        for node in self.nodes:
            gene = neat.genes.DefaultNodeGene(node.key)
            gene.bias = node.bias
            gene.response = node.response
            gene.activation = node.activation
            gene.aggregation = node.aggregation
            gene.time_constant = node.time_constant
            genome.nodes[node.key] = gene
        for conn in self.connections:
            key = (conn.input_key, conn.output_key)
            cgene = neat.genes.DefaultConnectionGene(key, innovation=conn.innovation)
            cgene.weight = conn.weight
            cgene.enabled = conn.enabled
            genome.connections[key] = cgene
        return genome

    def to_dict(self) -> dict[str, Any]:
        """JSON-able dict with a ``"schema"`` tag."""
        return {
            "schema": CPPN_SCHEMA,
            "key": self.key,
            "nodes": [
                {
                    "key": n.key,
                    "bias": n.bias,
                    "response": n.response,
                    "activation": n.activation,
                    "aggregation": n.aggregation,
                    "time_constant": n.time_constant,
                }
                for n in self.nodes
            ],
            "connections": [
                {
                    "in": c.input_key,
                    "out": c.output_key,
                    "weight": c.weight,
                    "enabled": c.enabled,
                    "innovation": c.innovation,
                }
                for c in self.connections
            ],
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "<dict>") -> CppnGenome:
        """Inverse of :meth:`to_dict`; raises GenomeError naming ``source`` and the bad field."""
        if not isinstance(data, Mapping):
            raise GenomeError(f"{source}: a CPPN genome must be a JSON object")
        if data.get("schema") != CPPN_SCHEMA:
            raise GenomeError(
                f"{source}: field 'schema' must be {CPPN_SCHEMA!r}, got {data.get('schema')!r}"
            )
        key = _field(data, "key", int, source)
        nodes = tuple(
            _node_from_dict(n, f"{source}: nodes[{i}]")
            for i, n in enumerate(_field(data, "nodes", list, source))
        )
        connections = tuple(
            _connection_from_dict(c, f"{source}: connections[{i}]")
            for i, c in enumerate(_field(data, "connections", list, source))
        )
        node_keys = [n.key for n in nodes]
        if len(set(node_keys)) != len(node_keys):
            raise GenomeError(f"{source}: field 'nodes' has duplicate node keys")
        known = set(node_keys)
        for i, conn in enumerate(connections):
            dangling_input = conn.input_key >= 0 and conn.input_key not in known
            if conn.output_key not in known or dangling_input:
                raise GenomeError(
                    f"{source}: connections[{i}] refers to a missing node "
                    f"({conn.input_key} -> {conn.output_key})"
                )
        return cls(
            key=key,
            nodes=tuple(sorted(nodes, key=lambda n: n.key)),
            connections=tuple(sorted(connections, key=lambda c: (c.input_key, c.output_key))),
        )

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), sort_keys=True)

    @classmethod
    def from_json(cls, text: str, source: str = "<string>") -> CppnGenome:
        try:
            data = json.loads(text)
        except json.JSONDecodeError as error:
            raise GenomeError(f"{source}: not valid JSON: {error}") from error
        return cls.from_dict(data, source)

    def check_fits(self, config: CppnConfig) -> None:
        """Raise GenomeError unless this genome has the config's outputs and known activations."""
        keys = {n.key for n in self.nodes}
        missing = [k for k in range(config.num_outputs) if k not in keys]
        if missing:
            raise GenomeError(
                f"CPPN genome {self.key} lacks output nodes {missing} "
                f"(config has {config.num_outputs} outputs)"
            )
        for conn in self.connections:
            if conn.input_key < -config.num_inputs:
                raise GenomeError(
                    f"CPPN genome {self.key} uses input {conn.input_key}, config has "
                    f"{config.num_inputs} inputs"
                )
        for node in self.nodes:
            if node.activation not in config.activation_options:
                raise GenomeError(
                    f"CPPN genome {self.key} node {node.key} has activation {node.activation!r} "
                    f"outside the config's options {config.activation_options}"
                )

    def distance(self, other: CppnGenome, config: CppnConfig) -> float:
        """neat's genetic distance (speciation) between two genomes."""
        neat_config = config.shared_neat_config
        return float(self.to_neat().distance(other.to_neat(), neat_config.genome_config))


def _field(data: Mapping[str, Any], name: str, kind: type, source: str) -> Any:
    if name not in data:
        raise GenomeError(f"{source}: missing field {name!r}")
    value = data[name]
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, kind) or (kind is not bool and isinstance(value, bool)):
        raise GenomeError(f"{source}: field {name!r} must be {kind.__name__}, got {value!r}")
    if kind is float and not math.isfinite(data[name]):
        raise GenomeError(f"{source}: field {name!r} must be finite, got {value!r}")
    return value


def _node_from_dict(data: Any, source: str) -> CppnNode:
    if not isinstance(data, Mapping):
        raise GenomeError(f"{source}: must be an object")
    key = _field(data, "key", int, source)
    if key < 0:
        raise GenomeError(f"{source}: field 'key' must be >= 0 (negative keys are inputs)")
    return CppnNode(
        key=key,
        bias=_field(data, "bias", float, source),
        response=_field(data, "response", float, source),
        activation=_field(data, "activation", str, source),
        aggregation=_field(data, "aggregation", str, source),
        time_constant=_field(data, "time_constant", float, source)
        if "time_constant" in data
        else 1.0,
    )


def _connection_from_dict(data: Any, source: str) -> CppnConnection:
    if not isinstance(data, Mapping):
        raise GenomeError(f"{source}: must be an object")
    return CppnConnection(
        input_key=_field(data, "in", int, source),
        output_key=_field(data, "out", int, source),
        weight=_field(data, "weight", float, source),
        enabled=_field(data, "enabled", bool, source),
        innovation=_field(data, "innovation", int, source),
    )


__all__ = ["CPPN_SCHEMA", "CppnConnection", "CppnGenome", "CppnNode"]
