"""The phenotype of a CPPN genome: a feed-forward network evaluated with numpy, many rows at once.

:func:`cppn_network` builds the network exactly as ``neat.nn.FeedForwardNetwork`` would (node
order and pruning), and :meth:`CppnNetwork.activate` evaluates a batch of input rows with the
vectorized twins of neat's activations and aggregations (same input scaling and clamping).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import neat
import numpy as np

from genome.cppn_config import CppnConfig
from genome.cppn_genome import CppnGenome
from genome.errors import GenomeError

ArrayFn = Callable[[np.ndarray], np.ndarray]

_NUMPY_ACTIVATIONS: dict[str, ArrayFn] = {
    "sigmoid": lambda z: 1.0 / (1.0 + np.exp(-np.clip(5.0 * z, -60.0, 60.0))),
    "tanh": lambda z: np.tanh(np.clip(2.5 * z, -60.0, 60.0)),
    "sin": lambda z: np.sin(np.clip(5.0 * z, -60.0, 60.0)),
    "cos": lambda z: np.cos(np.clip(5.0 * z, -60.0, 60.0)),
    "gauss": lambda z: np.exp(-5.0 * np.clip(z, -3.4, 3.4) ** 2),
    "relu": lambda z: np.where(z > 0.0, z, 0.0),
    "identity": lambda z: z,
    "clamped": lambda z: np.clip(z, -1.0, 1.0),
    "abs": np.abs,
    "hat": lambda z: np.maximum(0.0, 1.0 - np.abs(z)),
    "square": np.square,
    "cube": lambda z: z**3,
}
"""Vectorized twins of neat's activations (same input scaling and clamping)."""

_NUMPY_AGGREGATIONS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "sum": lambda v: v.sum(axis=0),
    "product": lambda v: v.prod(axis=0),
    "max": lambda v: v.max(axis=0),
    "min": lambda v: v.min(axis=0),
    "mean": lambda v: v.mean(axis=0),
    "median": lambda v: np.median(v, axis=0),
    "maxabs": lambda v: np.take_along_axis(v, np.abs(v).argmax(axis=0)[None], axis=0)[0],
}


@dataclass(frozen=True, kw_only=True, eq=False)
class _NodeEval:
    node: int
    activation: ArrayFn
    aggregation: Callable[[np.ndarray], np.ndarray]
    bias: float
    response: float
    sources: tuple[int, ...]
    weights: np.ndarray
    empty_total: float
    """What the aggregation gives for no inputs (neat: ``sum([]) = 0``, ``product([]) = 1``)."""


@dataclass(frozen=True, kw_only=True, eq=False)
class CppnNetwork:
    """A feed-forward CPPN phenotype that evaluates many input rows at once."""

    num_inputs: int
    output_keys: tuple[int, ...]
    evals: tuple[_NodeEval, ...] = field(repr=False)

    def activate(self, inputs: np.ndarray) -> np.ndarray:
        """Outputs for input rows: ``inputs`` (n, num_inputs) -> (n, num_outputs)."""
        rows = np.asarray(inputs, dtype=float)
        if rows.ndim != 2 or rows.shape[1] != self.num_inputs:
            raise GenomeError(
                f"CPPN expects input rows of {self.num_inputs} values, got shape {rows.shape}"
            )
        n = rows.shape[0]
        values: dict[int, np.ndarray] = {-(i + 1): rows[:, i] for i in range(self.num_inputs)}
        zeros = np.zeros(n)
        for ev in self.evals:
            if ev.sources:
                stacked = np.stack([values[s] for s in ev.sources]) * ev.weights[:, None]
                total = ev.aggregation(stacked)
            else:
                total = np.full(n, ev.empty_total)
            values[ev.node] = ev.activation(ev.bias + ev.response * total)
        return np.stack([values.get(k, zeros) for k in self.output_keys], axis=1)


def cppn_network(genome: CppnGenome, config: CppnConfig) -> CppnNetwork:
    """The phenotype of ``genome`` (node order and pruning exactly as neat's FeedForwardNetwork)."""
    genome.check_fits(config)
    neat_config = config.shared_neat_config
    network = neat.nn.FeedForwardNetwork.create(genome.to_neat(), neat_config)
    defs = neat_config.genome_config.activation_defs
    by_function = {id(defs.get(name)): name for name in defs.functions}
    aggregation_defs = neat_config.genome_config.aggregation_function_defs
    aggregation_names = {
        id(aggregation_defs.get(name)): name for name in aggregation_defs.functions
    }
    evals = []
    for node, act, agg, bias, response, links in network.node_evals:
        evals.append(
            _NodeEval(
                node=node,
                activation=_numpy_activation(by_function[id(act)], act),
                aggregation=_numpy_aggregation(aggregation_names[id(agg)], agg),
                bias=float(bias),
                response=float(response),
                sources=tuple(int(i) for i, _ in links),
                weights=np.array([w for _, w in links], dtype=float),
                empty_total=float(agg([])),
            )
        )
    return CppnNetwork(
        num_inputs=config.num_inputs,
        output_keys=tuple(range(config.num_outputs)),
        evals=tuple(evals),
    )


def _numpy_activation(name: str, scalar: Callable[[float], float]) -> ArrayFn:
    known = _NUMPY_ACTIVATIONS.get(name)
    if known is not None:
        return known
    vectorized = np.vectorize(scalar, otypes=[float])
    return lambda z: np.asarray(vectorized(z), dtype=float)


def _numpy_aggregation(
    name: str, scalar: Callable[[Sequence[float]], float]
) -> Callable[[np.ndarray], np.ndarray]:
    known = _NUMPY_AGGREGATIONS.get(name)
    if known is not None:
        return known
    return lambda v: np.array([scalar(list(col)) for col in v.T], dtype=float)


__all__ = ["CppnNetwork", "cppn_network"]
