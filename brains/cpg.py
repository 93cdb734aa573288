"""Differential-oscillator CPG (paper 001, as in Revolve): an x/y neuron pair per active hinge.

Per hinge ``i`` (state ``x_i, y_i``) and time scale ``Omega = 2*pi*frequency_hz``::

    dx_i/dt = Omega * (w_yx_i * y_i + bias_x_i + sum_j c_ij * x_j)
    dy_i/dt = Omega * (w_xy_i * x_i + bias_y_i)
    u_i     = clip(gain_i * (w_xo_i * x_i - bias_out_i), -1, 1)   # output neuron, bounded
    target  = u_i mapped to the joint range (0 -> 0 rad, +1 -> upper, -1 -> lower limit)

In the scaled time ``tau = Omega * t`` these are exactly the paper's equations; ``Omega`` only says
what one unit of weight means: with ``w_yx = 1, w_xy = -1`` a hinge oscillates at
``frequency_hz`` (``sqrt(-w_yx * w_xy) * frequency_hz`` in general). If ``w_yx`` and ``w_xy``
have opposite signs the pair oscillates; with equal signs it diverges, and the state then
saturates at ±``state_limit`` (so the joint stops at a bound rather than the numbers exploding).

Coupling: every pair (a, b) of :attr:`BrainTopology.coupled_pairs` (hinges at most 2 modules
apart) has one weight ``c``: ``x_b`` drives ``x_a`` with ``+c`` and ``x_a`` drives ``x_b`` with
``-c`` (antisymmetric, as in Revolve2). With ``w_yx = -w_xy`` the whole matrix is then
skew-symmetric: coupling shifts phases and frequencies but cannot make the state grow.

Integration is exact: the system is linear, ``ds/dt = M s + m``, so one control step of ``dt`` is
``s <- E s + e`` with ``[E e] = expm(dt * [[M, m], [0, 0]])`` (scipy), computed once per ``dt``.

Parameter vector (stable order; ``J`` active joints, ``P`` coupled pairs), names use Joint.name:

* ``7 * i + k`` for joint ``i`` and ``k`` in :data:`JOINT_PARAMETERS`:
  ``"<joint>/w_yx"`` [-1, 1] default 1, ``"<joint>/w_xy"`` [-1, 1] default -1,
  ``"<joint>/bias_x"``, ``"<joint>/bias_y"`` [-1, 1] default 0,
  ``"<joint>/w_xo"`` [-1, 1] default 1, ``"<joint>/bias_out"`` [-1, 1] default 0,
  ``"<joint>/gain"`` [0, 2] default 1;
* ``7 * J + p`` for pair ``p = (a, b)``: ``"<joint a>/coupling:<joint b>"`` [-1, 1] default 0.

``parametrization="compact"`` (Revolve2's CPG) keeps only ``"<joint>/w"`` in [-1, 1] per joint,
default 1, with ``w_yx = w, w_xy = -w`` (always an oscillator), biases 0, ``w_xo = gain = 1``,
then the couplings as above: ``J + P`` parameters instead of ``7 J + P``.

Every oscillator starts at ``(x, y) = (0, initial_amplitude)``, so the default brain starts at
the rest pose and swings each joint over ``initial_amplitude`` (0.5) of its range at 1 Hz.
``initial_parameters(rng)`` adds uniform noise of ±25 % of each half bound width (coupling
weights in ±0.25, oscillators still oscillating), which breaks the phase symmetry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np
from scipy.linalg import expm

from brains.base import BrainError, Sensors, check_parameters
from brains.direct import DirectBrain
from brains.topology import BrainTopology, JointRangeMap, ParameterLayout

Parametrization = Literal["full", "compact"]

JOINT_PARAMETERS: tuple[str, ...] = ("w_yx", "w_xy", "bias_x", "bias_y", "w_xo", "bias_out", "gain")
"""Per-joint parameter names, in vector order."""

_JOINT_BOUNDS: dict[str, tuple[float, float, float]] = {
    # name: (low, high, default)
    "w_yx": (-1.0, 1.0, 1.0),
    "w_xy": (-1.0, 1.0, -1.0),
    "bias_x": (-1.0, 1.0, 0.0),
    "bias_y": (-1.0, 1.0, 0.0),
    "w_xo": (-1.0, 1.0, 1.0),
    "bias_out": (-1.0, 1.0, 0.0),
    "gain": (0.0, 2.0, 1.0),
    "w": (-1.0, 1.0, 1.0),  # compact: w_yx = w, w_xy = -w
}
_COUPLING_BOUNDS = (-1.0, 1.0, 0.0)
INITIAL_NOISE_FRACTION = 0.25


@dataclass(frozen=True, kw_only=True)
class CpgSpec(DirectBrain):
    """Differential-oscillator CPG for one body (see the module doc for the equations).

    ``frequency_hz`` is the time scale (a unit-weight pair's frequency), ``initial_amplitude`` the
    starting ``y`` of every oscillator, ``state_limit`` the saturation of the neuron states.
    """

    topology: BrainTopology
    frequency_hz: float = 1.0
    initial_amplitude: float = 0.5
    state_limit: float = 10.0
    parametrization: Parametrization = "full"
    brain_name: str = "cpg"

    def __post_init__(self) -> None:
        if self.parametrization not in ("full", "compact"):
            raise BrainError(
                f"cpg: parametrization must be 'full' or 'compact', got {self.parametrization!r}"
            )
        if not (self.frequency_hz > 0.0 and math.isfinite(self.frequency_hz)):
            raise BrainError(f"cpg: frequency_hz must be > 0, got {self.frequency_hz}")
        if not self.state_limit > 0.0:
            raise BrainError(f"cpg: state_limit must be > 0, got {self.state_limit}")

    @cached_property
    def layout(self) -> ParameterLayout:
        keys = JOINT_PARAMETERS if self.parametrization == "full" else ("w",)
        names = self.topology.joint_names
        entries = [(f"{joint}/{key}", *_JOINT_BOUNDS[key]) for joint in names for key in keys]
        entries += [
            (f"{names[a]}/coupling:{names[b]}", *_COUPLING_BOUNDS)
            for a, b in self.topology.coupled_pairs
        ]
        return ParameterLayout.from_entries(entries)

    def initial_parameters(self, rng: np.random.Generator | None = None) -> np.ndarray:
        if rng is None:
            return self.layout.default_vector()
        return self.layout.perturbed(rng, INITIAL_NOISE_FRACTION)

    def full_parameters(self, parameters: np.ndarray) -> np.ndarray:
        """This spec's parameters in the full layout (compact ones expanded; a copy)."""
        vector = check_parameters(self, parameters).copy()
        if self.parametrization == "full":
            return vector
        n = self.topology.n_joints
        per_joint = np.tile([_JOINT_BOUNDS[k][2] for k in JOINT_PARAMETERS], (n, 1))
        per_joint[:, 0] = vector[:n]
        per_joint[:, 1] = -vector[:n]
        return np.concatenate([per_joint.ravel(), vector[n:]])

    def system(self, parameters: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(M, m) of ``ds/dt = M s + m`` for state ``s = [x_0..x_{J-1}, y_0..y_{J-1}]`` (1/s)."""
        return self._system(self.full_parameters(parameters))

    def _system(self, vector: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`system` of a vector already in the full layout."""
        n = self.topology.n_joints
        per_joint = vector[: 7 * n].reshape(n, 7)
        coupling = vector[7 * n :]
        matrix = np.zeros((2 * n, 2 * n))
        idx = np.arange(n)
        matrix[idx, n + idx] = per_joint[:, 0]  # w_yx: y_i -> x_i
        matrix[n + idx, idx] = per_joint[:, 1]  # w_xy: x_i -> y_i
        if coupling.size:
            pairs = np.asarray(self.topology.coupled_pairs, dtype=int).reshape(-1, 2)
            np.add.at(matrix, (pairs[:, 0], pairs[:, 1]), coupling)
            np.add.at(matrix, (pairs[:, 1], pairs[:, 0]), -coupling)
        offset = np.concatenate([per_joint[:, 2], per_joint[:, 3]])
        omega = 2.0 * math.pi * self.frequency_hz
        return omega * matrix, omega * offset

    def controller(self, parameters: np.ndarray) -> CpgController:
        vector = self.full_parameters(parameters)
        matrix, offset = self._system(vector)
        n = self.topology.n_joints
        per_joint = vector[: 7 * n].reshape(n, 7)
        below, above = self.topology.half_ranges
        return CpgController(
            matrix=matrix,
            offset=offset,
            initial_state=np.concatenate([np.zeros(n), np.full(n, self.initial_amplitude)]),
            w_xo=per_joint[:, 4].copy(),
            bias_out=per_joint[:, 5].copy(),
            gain=per_joint[:, 6].copy(),
            below=below,
            above=above,
            state_limit=self.state_limit,
        )


CHUNK_STEPS = 64
"""How many control steps :class:`CpgController` computes ahead at a time (see its doc)."""


class CpgController:
    """Per-episode state of a differential-oscillator CPG; exact linear steps (see module doc).

    The CPG ignores its sensors, so its future is known: the controller computes
    :data:`CHUNK_STEPS` steps ahead in one tight loop (the same operations, in the same order, as
    one step at a time: results are bit for bit the same) and maps all their outputs to joint
    targets at once; :meth:`control` then returns one precomputed row. Inside a physics loop
    this costs a fraction of a numpy call per step instead of a dozen. A change of ``dt_s``
    discards the steps computed ahead and goes on from the current state.
    """

    def __init__(
        self,
        *,
        matrix: np.ndarray,
        offset: np.ndarray,
        initial_state: np.ndarray,
        w_xo: np.ndarray,
        bias_out: np.ndarray,
        gain: np.ndarray,
        below: np.ndarray,
        above: np.ndarray,
        state_limit: float,
    ) -> None:
        self._augmented = np.zeros((matrix.shape[0] + 1, matrix.shape[0] + 1))
        self._augmented[:-1, :-1] = matrix
        self._augmented[:-1, -1] = offset
        self._n = w_xo.size
        self.state = np.array(initial_state, dtype=float)
        """Neuron activations ``[x_0..x_{J-1}, y_0..y_{J-1}]`` after the last control step."""
        self._out_weight = gain * w_xo  # u = gain * w_xo * x - gain * bias_out
        self._out_shift = gain * bias_out
        self._targets = JointRangeMap(below=below, above=above)
        self._limit = state_limit
        self._dt = math.nan
        self._step = np.eye(matrix.shape[0])
        self._shift = np.zeros(matrix.shape[0])
        self._ahead_states = np.empty((0, matrix.shape[0]))
        self._ahead_targets = np.empty((0, self._n))
        self._next = 0

    def _prepare(self, dt_s: float) -> None:
        if not (dt_s >= 0.0 and math.isfinite(dt_s)):
            raise BrainError(f"cpg: control step must be a finite dt_s >= 0, got {dt_s}")
        flow = expm(self._augmented * dt_s)
        self._step = np.ascontiguousarray(flow[:-1, :-1])
        self._shift = np.ascontiguousarray(flow[:-1, -1])
        self._dt = dt_s
        self._next = len(self._ahead_states)  # steps computed with the old dt_s are dropped

    def outputs(self) -> np.ndarray:
        """Output-neuron values ``gain * (w_xo * x - bias_out)`` of the current state (unclipped).

        :meth:`control` clips them to [-1, 1] and maps them to the joint range.
        """
        return self._out_weight * self.state[: self._n] - self._out_shift

    def _compute_ahead(self) -> None:
        """The next :data:`CHUNK_STEPS` states from :attr:`state`, and their joint targets."""
        states = np.empty((CHUNK_STEPS, self.state.size))
        state, step, shift, limit = self.state, self._step, self._shift, self._limit
        for row in states:
            state = step.dot(state)
            state += shift
            np.maximum(state, -limit, out=state)  # two ufuncs: cheaper than np.clip
            np.minimum(state, limit, out=state)
            row[:] = state
        outputs = self._out_weight * states[:, : self._n] - self._out_shift
        self._ahead_states, self._ahead_targets = states, self._targets(outputs)
        self._next = 0

    def control(self, dt_s: float, sensors: Sensors) -> np.ndarray:
        """Advance ``dt_s`` seconds exactly and return the joint targets (radians)."""
        if dt_s != self._dt:
            self._prepare(dt_s)
        if self._next == len(self._ahead_states):
            self._compute_ahead()
        index = self._next
        self._next = index + 1
        self.state = self._ahead_states[index]
        return self._ahead_targets[index]


__all__ = ["CHUNK_STEPS", "JOINT_PARAMETERS", "CpgController", "CpgSpec"]
