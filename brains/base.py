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

CPPN brains (``cppn-cpg``, ``cppn-spline``, ``hyperneat``) are a CPPN genome plus a mapping onto one
of the direct brains: :meth:`CppnBrain.express` turns a :class:`genome.cppn.CppnGenome` into the
parameter vector of the underlying direct spec.

Brains never import pybullet or rerun.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from genome.errors import TolError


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


class BrainError(TolError):
    """A brain was asked for something it cannot do (unknown name, wrong parameter length...)."""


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
