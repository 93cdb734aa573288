"""Direct brains' side of the :class:`brains.base.Brain` interface: vector genomes by name.

A direct brain (cpg, hopf, sine, spline; also the substrate network a HyperNEAT CPPN fills) takes
a :class:`genome.vector.VectorGenome`: one value per parameter name (``"<joint name>/<param>"``).
Its candidates are parameter vectors in the spec's order. A child's genome is the uniform
crossover of its parents' genomes by name (probability ``crossover_probability``), expressed on
the child's body by name (:meth:`DirectBrain.express_genome`: joints no parent had get fresh
initial values), then Gaussian mutation of each parameter (probability ``mutation_rate``, standard
deviation ``mutation_sigma`` times its bound range, clipped into the bounds).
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
)
from brains.topology import LayoutSpec
from genome.brain_genome import BrainGenome, GenomeKind
from genome.cppn import CppnGenome
from genome.vector import VectorGenome, crossover_vector, mutate_vector

CPPN_BRAINS_HINT = "cppn-cpg, cppn-spline, hyperneat"


def as_vector_genome(genome: BrainGenome, brain_name: str) -> VectorGenome:
    """``genome`` if it is a vector genome, else BrainError naming the brain."""
    if not isinstance(genome, VectorGenome):
        raise BrainError(f"brain {brain_name!r} takes a vector genome, not a CPPN genome")
    return genome


def as_vector(candidate: Candidate, brain_name: str) -> np.ndarray:
    """``candidate`` as a float vector, else BrainError naming the brain."""
    if isinstance(candidate, CppnGenome):
        raise BrainError(f"brain {brain_name!r} takes a parameter vector, not a CPPN genome")
    return np.asarray(candidate, dtype=float).reshape(-1)


class DirectBrain(LayoutSpec):
    """The :class:`brains.base.Brain` methods of a direct brain (a mixin of its spec)."""

    def initial_parameters(self, rng: np.random.Generator | None = None) -> np.ndarray:
        raise NotImplementedError

    def controller(self, parameters: np.ndarray) -> Controller:
        raise NotImplementedError

    @property
    def genome_kind(self) -> GenomeKind:
        return "vector"

    def random_genome(self, rng: np.random.Generator) -> BrainGenome:
        return VectorGenome.from_arrays(self.parameter_names(), self.initial_parameters(rng))

    def child_genome(
        self,
        a: BrainGenome,
        b: BrainGenome,
        rng: np.random.Generator,
        fresh_rng: np.random.Generator,
        variation: GenomeVariation,
    ) -> BrainGenome:
        crossed = cross_vectors(a, b, rng, variation, self.name)
        return self.mutated_genome(self.express_genome(crossed, fresh_rng), rng, variation)

    def bodiless(self) -> GenomeRules:
        return BodilessVectors(brain_name=self.name)

    def express_genome(self, genome: VectorGenome, rng: np.random.Generator) -> VectorGenome:
        """``genome`` mapped onto this brain by name (clipped into the bounds).

        Parameters the genome lacks get the brain's fresh initial values drawn from ``rng``; the
        result holds exactly this brain's names, in its order.
        """
        names = tuple(self.parameter_names())
        fresh = np.asarray(self.initial_parameters(rng), dtype=float)
        low, high = (np.asarray(b, dtype=float) for b in self.bounds())
        return VectorGenome.from_arrays(names, np.clip(genome.express(names, fresh), low, high))

    def mutated_genome(
        self, genome: VectorGenome, rng: np.random.Generator, variation: GenomeVariation
    ) -> VectorGenome:
        """Gaussian mutation of a genome of this brain's names (see the module doc)."""
        low, high = (np.asarray(v, dtype=float) for v in self.bounds())
        names = genome.names
        sigma = {n: variation.mutation_sigma * float(high[i] - low[i]) for i, n in enumerate(names)}
        bounds = {n: (float(low[i]), float(high[i])) for i, n in enumerate(names)}
        return mutate_vector(
            genome, rng, sigma=sigma, rate=variation.mutation_rate, bounds=bounds
        )

    def born_candidate(self, genome: BrainGenome) -> Candidate:
        vector = as_vector_genome(genome, self.name)
        return vector.express(self.parameter_names(), self.initial_parameters())

    def learned_genome(self, candidate: Candidate) -> BrainGenome:
        return VectorGenome.from_arrays(self.parameter_names(), as_vector(candidate, self.name))

    def sized(self, n_parameters: int) -> DirectBrain:
        """This brain for vectors of ``n_parameters`` entries (only a spline brain resizes)."""
        return self

    def controller_for(self, candidate: Candidate) -> Controller:
        vector = as_vector(candidate, self.name)
        return self.sized(vector.size).controller(vector)

    def learner_start(
        self, kind: GenomeKind, x0: Candidate | None, rng: np.random.Generator
    ) -> LearnerStart:
        if kind != "vector":
            raise BrainError(
                f"brain {self.name!r} takes parameter vectors; a learner of CPPN genomes "
                f"needs a CPPN brain ({CPPN_BRAINS_HINT})"
            )
        start = self.initial_parameters() if x0 is None else as_vector(x0, self.name)
        brain = self.sized(start.size)  # an x0 of a grown spline brain: as many points as it has
        if start.size != brain.n_parameters:
            raise BrainError(
                f"the initial parameters have {start.size} entries but brain "
                f"{brain.name!r} has {brain.n_parameters} parameters (and bounds)"
            )
        return LearnerStart(brain=brain, initial=start, x0=start, bounds=brain.bounds())

    def growing(self, points: int) -> tuple[Brain, Resampler] | None:
        return None


def cross_vectors(
    a: BrainGenome,
    b: BrainGenome,
    rng: np.random.Generator,
    variation: GenomeVariation,
    brain_name: str,
) -> VectorGenome:
    """Crossover by name with probability ``crossover_probability`` (else ``a``)."""
    first, second = as_vector_genome(a, brain_name), as_vector_genome(b, brain_name)
    if rng.random() < variation.crossover_probability:
        return crossover_vector(first, second, rng)
    return first


@dataclass(frozen=True)
class BodilessVectors:
    """Vector genomes of a child whose body has no brain: crossed, never expressed or mutated.

    A random one is empty (there is no parameter to give a value).
    """

    brain_name: str

    def random_genome(self, rng: np.random.Generator) -> BrainGenome:
        return VectorGenome(names=(), values=())

    def child_genome(
        self,
        a: BrainGenome,
        b: BrainGenome,
        rng: np.random.Generator,
        fresh_rng: np.random.Generator,
        variation: GenomeVariation,
    ) -> BrainGenome:
        return cross_vectors(a, b, rng, variation, self.brain_name)


__all__ = ["BodilessVectors", "DirectBrain", "as_vector", "as_vector_genome", "cross_vectors"]
