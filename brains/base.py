"""Brain contract: a spec (parameters + topology from a body) makes a fresh controller per episode.

* A :class:`BrainSpec` is immutable. It knows the body's active joints (in
  :attr:`bodies.plan.BodyPlan.active_joints` order), the length and meaning of its flat parameter
  vector (:meth:`BrainSpec.parameter_names`, a stable documented order), the bounds of every
  entry, and a sensible initial vector.
* :meth:`BrainSpec.controller` turns a parameter vector into a new :class:`Controller`, which
  holds all mutable state (oscillator states, time) for exactly one episode.
* ``Controller.control(dt_s, sensors)`` advances the controller by ``dt_s`` seconds and returns the
  joint targets (radians for position-controlled joints; for continuous-rotation joints the target
  angle, unwrapped), one per active joint, as a float array. It is vectorized over joints.

Every brain of :func:`brains.make_brain` is a :class:`Brain`: besides the spec it answers, for
any kind of brain, the questions its callers have, so that none of them tests what kind it is:

* what genome it takes (:attr:`Brain.genome_kind`, ``"vector"`` or ``"cppn"``; JSON in
  :mod:`genome.brain_genome`), how to make one at random (:meth:`Brain.random_genome`) and how a
  child's genome comes from its parents' (:meth:`Brain.child_genome`, :meth:`Brain.bodiless`);
* what the born brain evaluates (:meth:`Brain.born_candidate`), how a candidate becomes a
  controller (:meth:`Brain.controller_for`) and a genome again (:meth:`Brain.learned_genome`);
* what an infancy learner starts from (:meth:`Brain.learner_start`: ``x0`` and bounds for a
  vector learner, the CPPN config and a seed genome for a CPPN learner).

Direct brains (cpg, hopf, sine, spline) implement it in :class:`brains.direct.DirectBrain`; CPPN
brains (``cppn-cpg``, ``cppn-spline``, ``hyperneat``) in :class:`brains.cppn_mapping.CppnBrain`,
a CPPN genome expressed into the parameter vector of a direct spec.

Brains never import pybullet or rerun.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from genome.brain_genome import BrainGenome, GenomeKind
from genome.cppn import CppnConfig, CppnGenome
from genome.errors import TolError

Candidate = np.ndarray | CppnGenome
"""What a learner proposes and an episode evaluates: a parameter vector, or a CPPN genome."""

Resampler = Callable[[np.ndarray], np.ndarray]
"""A growth step of a brain's parameter vector (e.g. one more spline point per joint)."""


@dataclass(frozen=True, kw_only=True)
class Sensors:
    """What a controller may read at a control step (all arrays in active-joint order)."""

    time_s: float
    joint_angles_rad: np.ndarray
    joint_velocities_rad_s: np.ndarray


@runtime_checkable
class Controller(Protocol):
    """Per-episode brain state; ``control`` returns one target per active joint."""

    def control(self, dt_s: float, sensors: Sensors) -> np.ndarray: ...


class BrainSpec(Protocol):
    """A brain for one body: parameter layout, bounds, and a controller factory."""

    @property
    def name(self) -> str:
        """Registry name (``"cpg"``, ``"hopf"``...); read-only, so specs can be frozen."""
        ...

    @property
    def n_parameters(self) -> int: ...

    def parameter_names(self) -> tuple[str, ...]:
        """Name of each entry, ``"<joint name>/<param>"`` (e.g. ``"0.2/phase"``); stable order."""
        ...

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) arrays of length ``n_parameters``."""
        ...

    def initial_parameters(self, rng: np.random.Generator | None = None) -> np.ndarray:
        """A starting vector; deterministic when ``rng`` is None."""
        ...

    def controller(self, parameters: np.ndarray) -> Controller:
        """A fresh controller; raises :class:`BrainError` if the vector has the wrong length."""
        ...


@dataclass(frozen=True, kw_only=True)
class GenomeVariation:
    """How a child's brain genome varies: probabilities, and the Gaussian step of direct brains.

    ``mutation_sigma`` is a fraction of each parameter's bound range (direct brains only).
    """

    crossover_probability: float
    mutation_rate: float
    mutation_sigma: float


@dataclass(frozen=True, kw_only=True)
class LearnerStart:
    """What an infancy learner starts from, as :meth:`Brain.learner_start` gives it.

    ``brain`` is the brain the learner's candidates are for (a CPPN brain tuned by a vector
    learner hands over its direct brain), ``initial`` the born candidate (None: the learner's
    first). A vector learner gets ``x0`` and ``bounds``; a CPPN learner ``cppn_config`` and
    optionally ``seed_genome``.
    """

    brain: Brain
    initial: Candidate | None
    x0: np.ndarray | None = None
    bounds: tuple[np.ndarray, np.ndarray] | None = None
    cppn_config: CppnConfig | None = None
    seed_genome: CppnGenome | None = None

    def arguments(self) -> dict[str, Any]:
        """The keyword arguments of ``learners.make_learner`` (those that are set)."""
        named = {
            "x0": self.x0,
            "bounds": self.bounds,
            "cppn_config": self.cppn_config,
            "seed_genome": self.seed_genome,
        }
        return {key: value for key, value in named.items() if value is not None}


class GenomeRules(Protocol):
    """How a brain's genomes are made and varied."""

    def random_genome(self, rng: np.random.Generator) -> BrainGenome:
        """A random genome (a random born brain)."""
        ...

    def child_genome(
        self,
        a: BrainGenome,
        b: BrainGenome,
        rng: np.random.Generator,
        fresh_rng: np.random.Generator,
        variation: GenomeVariation,
    ) -> BrainGenome:
        """A child's genome from parents ``a`` and ``b``: crossover, then mutation.

        ``rng`` draws the variation; ``fresh_rng`` fresh values (joints no parent had).
        """
        ...


class Brain(BrainSpec, GenomeRules, Protocol):
    """The one brain interface: a spec for one body, its genome, and what learners need."""

    @property
    def genome_kind(self) -> GenomeKind: ...

    def bodiless(self) -> GenomeRules:
        """The genome rules for a child whose body has no brain (nothing to express on)."""
        ...

    def born_candidate(self, genome: BrainGenome) -> Candidate:
        """What the brain born with ``genome`` evaluates on this body."""
        ...

    def learned_genome(self, candidate: Candidate) -> BrainGenome:
        """The genome of a (learned) candidate, as a child inherits it."""
        ...

    def controller_for(self, candidate: Candidate) -> Controller:
        """A fresh controller running ``candidate``."""
        ...

    def learner_start(
        self, kind: GenomeKind, x0: Candidate | None, rng: np.random.Generator
    ) -> LearnerStart:
        """The start of a learner over ``kind`` candidates, from ``x0`` or from this brain.

        ``rng`` draws a random start where one is needed (a CPPN brain tuned by a vector
        learner starts from a random CPPN's expression). BrainError for a kind it cannot give.
        """
        ...

    def growing(self, points: int) -> tuple[Brain, Resampler] | None:
        """This brain with ``points`` values per joint and the step adding one (None: fixed)."""
        ...


class BrainError(TolError):
    """A brain was asked for something it cannot do (unknown name, wrong parameter length...)."""


def wrap_angle(angle_rad: np.ndarray) -> np.ndarray:
    """Angles (rad) wrapped into [-pi, pi)."""
    return np.remainder(angle_rad + math.pi, 2.0 * math.pi) - math.pi


def check_parameters(spec: BrainSpec, parameters: np.ndarray) -> np.ndarray:
    """Return ``parameters`` as a float vector, or raise BrainError naming the expected length."""
    vector = np.asarray(parameters, dtype=float).reshape(-1)
    if vector.size != spec.n_parameters:
        raise BrainError(
            f"brain {spec.name!r} expects {spec.n_parameters} parameters, got {vector.size}"
        )
    if not np.all(np.isfinite(vector)):
        raise BrainError(f"brain {spec.name!r} parameters contain NaN or infinity")
    return vector
