"""CPPN brains: one body-independent CPPN fills a direct brain for any body (paper 001).

A :class:`CppnBrain` pairs a direct spec (CPG, spline or substrate network) with the CPPN queries
that produce each of its parameters. Every direct parameter is one cell ``(query row, CPPN
output)``; :meth:`CppnBrain.express` runs all queries at once, clips the CPPN outputs to [-1, 1]
and maps them affinely onto the parameter's bounds (so a CPPN output of 0 is the middle of the
range, -1 the low and +1 the high bound). Node coordinates are hinge positions from the top-down
view, normalized by the largest |coordinate| of the body (:attr:`BrainTopology.normalized_xy`),
so the same CPPN expresses sensibly on bodies of any size.

``cppn-cpg`` (6 inputs: source (x, y, z) and target (x, y, z); 3 outputs: weight, and bias and
gain of the target node). Per hinge ``i`` the nodes are ``x_i`` at z = +1, ``y_i`` at z = -1 and
the output neuron at z = 0:

* query ``x_i -> y_i``: weight -> ``w_xy``, bias -> ``bias_y``;
* query ``y_i -> x_i``: weight -> ``w_yx``, bias -> ``bias_x``;
* query ``x_i -> out_i``: weight -> ``w_xo``, bias -> ``bias_out``, gain -> ``gain``;
* per coupled pair (a, b): query ``x_b -> x_a``: weight -> the coupling weight ``c_ab``.

``cppn-spline`` (3 inputs: hinge x, y and the knot time t_k = k/n; 1 output: a_k).

``hyperneat`` (the same 6-input, 3-output CPPN as cppn-cpg): query ``source -> target`` at the
substrate coordinates of :class:`SubstrateSpec` gives the weight (output 0); the bias of a hidden
(output) node comes from output 1 of the query from its own joint's input (hidden) node.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from brains.base import (
    Brain,
    BrainError,
    Candidate,
    Controller,
    GenomeRules,
    GenomeVariation,
    LearnerStart,
    Resampler,
    check_parameters,
)
from brains.cpg import JOINT_PARAMETERS, CpgSpec
from brains.spline import SplineSpec
from brains.substrate import SubstrateSpec
from genome.brain_genome import BrainGenome, GenomeKind
from genome.cppn import CppnConfig, CppnGenome, crossover_cppn, mutate_cppn, random_cppn
from genome.cppn_network import cppn_network

CPG_CPPN_CONFIG = CppnConfig(num_inputs=6, num_outputs=3)
"""CPPN shape for cppn-cpg and hyperneat: (x1, y1, z1, x2, y2, z2) -> (weight, bias, gain)."""

SPLINE_CPPN_CONFIG = CppnConfig(num_inputs=3, num_outputs=1)
"""CPPN shape for cppn-spline: (x, y, t) -> a."""

DirectSpec = CpgSpec | SplineSpec | SubstrateSpec

_WEIGHT, _BIAS, _GAIN = 0, 1, 2


@dataclass(frozen=True, kw_only=True, eq=False)
class CppnBrain:
    """A CPPN-encoded brain: ``direct`` is the spec it fills; BrainSpec methods delegate to it.

    ``queries`` (Q, num_inputs) are the CPPN input rows; parameter ``p`` of ``direct`` is output
    ``output_of[p]`` of query ``query_of[p]``.
    """

    brain_name: str
    direct: DirectSpec
    cppn_config: CppnConfig
    queries: np.ndarray
    query_of: np.ndarray
    output_of: np.ndarray

    @property
    def name(self) -> str:
        return self.brain_name

    def express(self, cppn: CppnGenome) -> np.ndarray:
        """The direct parameter vector this CPPN encodes for this body (within the bounds)."""
        outputs = cppn_network(cppn, self.cppn_config).activate(self.queries)
        raw = np.nan_to_num(outputs[self.query_of, self.output_of], nan=0.0)
        unit = (np.clip(raw, -1.0, 1.0) + 1.0) / 2.0
        low, high = self.direct.bounds()
        return low + unit * (high - low)

    # Brain: the genome is the CPPN, the candidates of a CPPN learner too.
    @property
    def genome_kind(self) -> GenomeKind:
        return "cppn"

    def random_genome(self, rng: np.random.Generator) -> BrainGenome:
        """A random CPPN of this brain's shape."""
        return random_cppn(self.cppn_config, rng)

    def child_genome(
        self,
        a: BrainGenome,
        b: BrainGenome,
        rng: np.random.Generator,
        fresh_rng: np.random.Generator,
        variation: GenomeVariation,
    ) -> BrainGenome:
        """NEAT crossover with probability ``crossover_probability`` (else ``a``), then one
        ``mutate_cppn`` with probability ``mutation_rate``; ``fresh_rng`` is not used."""
        first, second = self._cppn(a), self._cppn(b)
        crossing = rng.random() < variation.crossover_probability
        child = crossover_cppn(first, second, self.cppn_config, rng) if crossing else first
        if rng.random() < variation.mutation_rate:
            child = mutate_cppn(child, self.cppn_config, rng)
        return child

    def bodiless(self) -> GenomeRules:
        """This brain: a CPPN does not depend on the body it is expressed on."""
        return self

    def born_candidate(self, genome: BrainGenome) -> Candidate:
        return self._cppn(genome)

    def learned_genome(self, candidate: Candidate) -> BrainGenome:
        return self._cppn(candidate)

    def controller_for(self, candidate: Candidate) -> Controller:
        """The direct controller of the CPPN ``candidate``'s expression."""
        return self.direct.controller(self.express(self._cppn(candidate)))

    def learner_start(
        self, kind: GenomeKind, x0: Candidate | None, rng: np.random.Generator
    ) -> LearnerStart:
        """A CPPN learner evolves this brain's CPPNs (``x0``: the seed genome); a vector learner
        tunes the direct brain from ``x0`` or from a random CPPN's expression (drawn from
        ``rng``)."""
        if kind == "cppn":
            seed = None if x0 is None else self._cppn(x0)
            return LearnerStart(
                brain=self, initial=seed, cppn_config=self.cppn_config, seed_genome=seed
            )
        if x0 is None:
            x0 = self.express(random_cppn(self.cppn_config, rng))
        return self.direct.learner_start(kind, x0, rng)

    def growing(self, points: int) -> tuple[Brain, Resampler] | None:
        return None

    def _cppn(self, genome: BrainGenome | Candidate) -> CppnGenome:
        if not isinstance(genome, CppnGenome):
            raise BrainError(f"brain {self.name!r} takes a CPPN genome, not a parameter vector")
        return genome

    # BrainSpec, delegated to the direct spec (learning on expressed parameters).
    @property
    def n_parameters(self) -> int:
        return self.direct.n_parameters

    def parameter_names(self) -> tuple[str, ...]:
        return self.direct.parameter_names()

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.direct.bounds()

    def initial_parameters(self, rng: np.random.Generator | None = None) -> np.ndarray:
        return self.direct.initial_parameters(rng)

    def controller(self, parameters: np.ndarray) -> Controller:
        return self.direct.controller(check_parameters(self, parameters))


def cppn_cpg_brain(direct: CpgSpec, cppn_config: CppnConfig = CPG_CPPN_CONFIG) -> CppnBrain:
    """CPPN -> differential-oscillator CPG (queries listed in the module doc)."""
    _check_shape(cppn_config, 6, 3, "cppn-cpg")
    if direct.parametrization != "full":
        raise BrainError("cppn-cpg fills the full CPG layout; parametrization must be 'full'")
    xy = direct.topology.normalized_xy
    n = xy.shape[0]

    def node(i: int, z: float) -> list[float]:
        return [float(xy[i, 0]), float(xy[i, 1]), z]

    rows: list[list[float]] = []
    for i in range(n):
        rows.append(node(i, 1.0) + node(i, -1.0))  # 3i:   x_i -> y_i
        rows.append(node(i, -1.0) + node(i, 1.0))  # 3i+1: y_i -> x_i
        rows.append(node(i, 1.0) + node(i, 0.0))  # 3i+2: x_i -> out_i
    for a, b in direct.topology.coupled_pairs:
        rows.append(node(b, 1.0) + node(a, 1.0))  # x_b -> x_a
    cell = {
        "w_xy": (0, _WEIGHT),
        "w_yx": (1, _WEIGHT),
        "bias_y": (0, _BIAS),
        "bias_x": (1, _BIAS),
        "w_xo": (2, _WEIGHT),
        "bias_out": (2, _BIAS),
        "gain": (2, _GAIN),
    }
    query_of = [3 * i + cell[k][0] for i in range(n) for k in JOINT_PARAMETERS]
    output_of = [cell[k][1] for _ in range(n) for k in JOINT_PARAMETERS]
    pairs = len(direct.topology.coupled_pairs)
    query_of += [3 * n + p for p in range(pairs)]
    output_of += [_WEIGHT] * pairs
    return _brain("cppn-cpg", direct, cppn_config, rows, query_of, output_of)


def cppn_spline_brain(
    direct: SplineSpec, cppn_config: CppnConfig = SPLINE_CPPN_CONFIG
) -> CppnBrain:
    """CPPN (x, y, t_k) -> a_k for every joint and knot."""
    _check_shape(cppn_config, 3, 1, "cppn-spline")
    xy = direct.topology.normalized_xy
    k = direct.n_points
    rows = [[float(x), float(y), t / k] for x, y in xy for t in range(k)]
    size = len(rows)
    return _brain("cppn-spline", direct, cppn_config, rows, list(range(size)), [0] * size)


def hyperneat_brain(direct: SubstrateSpec, cppn_config: CppnConfig = CPG_CPPN_CONFIG) -> CppnBrain:
    """CPPN queried at the substrate coordinates (weights: output 0, biases: output 1)."""
    _check_shape(cppn_config, 6, 3, "hyperneat")
    inputs, hidden, outputs = direct.node_coordinates()
    n = hidden.shape[0]
    rows = [[*inputs[k], *hidden[j]] for j in range(n) for k in range(n + 1)]
    rows += [[*hidden[k], *outputs[j]] for j in range(n) for k in range(n)]
    in_rows = n * (n + 1)
    query_of = list(range(in_rows))
    query_of += [j * (n + 1) + j for j in range(n)]  # bias_hidden j: input j -> hidden j
    query_of += [in_rows + r for r in range(n * n)]
    query_of += [in_rows + j * n + j for j in range(n)]  # bias_out j: hidden j -> output j
    output_of = [_WEIGHT] * in_rows + [_BIAS] * n + [_WEIGHT] * (n * n) + [_BIAS] * n
    return _brain("hyperneat", direct, cppn_config, rows, query_of, output_of)


def _check_shape(config: CppnConfig, inputs: int, outputs: int, name: str) -> None:
    if config.num_inputs != inputs or config.num_outputs != outputs:
        raise BrainError(
            f"{name} needs a CPPN with {inputs} inputs and {outputs} outputs, the config has "
            f"{config.num_inputs} and {config.num_outputs}"
        )


def _brain(
    name: str,
    direct: DirectSpec,
    config: CppnConfig,
    rows: list[list[float]],
    query_of: list[int],
    output_of: list[int],
) -> CppnBrain:
    if len(query_of) != direct.n_parameters:
        raise AssertionError(f"{name}: {len(query_of)} cells for {direct.n_parameters} parameters")
    return CppnBrain(
        brain_name=name,
        direct=direct,
        cppn_config=config,
        queries=np.asarray(rows, dtype=float).reshape(-1, config.num_inputs),
        query_of=np.asarray(query_of, dtype=int),
        output_of=np.asarray(output_of, dtype=int),
    )


__all__ = [
    "CPG_CPPN_CONFIG",
    "SPLINE_CPPN_CONFIG",
    "CppnBrain",
    "cppn_cpg_brain",
    "cppn_spline_brain",
    "hyperneat_brain",
]
