"""Closed-loop substrate network for HyperNEAT (paper 001): sensed angles in, joint targets out.

Three layers, one node per active joint in each (plus a clock input):

* input ``s = [a_0 .. a_{J-1}, sin(omega * t)]``: the previous step's joint angles, normalized by
  the joint range to [-1, 1] (the inverse of the target mapping; continuous joints are wrapped
  first), and the clock signal (the paper's ``sin(w t)``, ``omega`` = ``omega_rad_s``, by default
  the slowest active servo's maximum speed as in the paper);
* hidden ``h = tanh(W_in s + b_hidden)``;
* output ``u = tanh(W_out h + b_out)``, mapped to the joint range (0 -> 0 rad).

All zero weights and biases give ``u = 0``: the body stays at its rest pose.

Substrate coordinates (the CPPN's query points, :meth:`SubstrateSpec.node_coordinates`): a
node of joint ``j`` sits at the joint's normalized top-down (x, y); ``z = -1`` for inputs, ``0``
for hidden and ``+1`` for outputs; the clock input sits at (0, 0, -1), the core.

Parameter vector (stable order; ``J`` joints, names use Joint.name):

* ``W_in`` row-major (hidden ``j``, input ``k``), ``J * (J + 1)`` entries
  ``"<joint j>/w_in:<joint k>"`` (``k = J``: ``"<joint j>/w_in:clock"``), in [-2, 2];
* ``b_hidden``: ``J`` entries ``"<joint j>/bias_hidden"`` in [-2, 2];
* ``W_out`` row-major (output ``j``, hidden ``k``): ``"<joint j>/w_out:<joint k>"`` in [-2, 2];
* ``b_out``: ``J`` entries ``"<joint j>/bias_out"`` in [-2, 2].

Defaults are 0 except the clock weights (1) and each output's own-hidden weight (1), so the
default network makes every joint follow the clock; ``initial_parameters(rng)`` adds uniform noise
of ±0.25 of the half bound width.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from brains.base import BrainError, Sensors, check_parameters, wrap_angle
from brains.direct import DirectBrain
from brains.topology import BrainTopology, JointRangeMap, ParameterLayout

WEIGHT_LIMIT = 2.0
INITIAL_NOISE_FRACTION = 0.25


@dataclass(frozen=True, kw_only=True)
class SubstrateSpec(DirectBrain):
    """The closed-loop substrate network of one body (module doc: layers and layout)."""

    topology: BrainTopology
    omega_rad_s: float | None = None
    """Clock angular frequency; None: the smallest ``max_speed_rad_s`` of the active joints."""
    brain_name: str = "substrate"

    def __post_init__(self) -> None:
        if self.omega_rad_s is not None and not (
            self.omega_rad_s > 0.0 and math.isfinite(self.omega_rad_s)
        ):
            raise BrainError(f"substrate: omega_rad_s must be > 0, got {self.omega_rad_s}")

    @property
    def clock_rad_s(self) -> float:
        """The clock input's angular frequency actually used, rad/s."""
        if self.omega_rad_s is not None:
            return self.omega_rad_s
        return float(min(self.topology.max_speed_rad_s))

    @cached_property
    def shapes(self) -> tuple[tuple[int, int], int, tuple[int, int], int]:
        """Shapes of (W_in, b_hidden, W_out, b_out)."""
        n = self.topology.n_joints
        return (n, n + 1), n, (n, n), n

    @cached_property
    def layout(self) -> ParameterLayout:
        joints = self.topology.joint_names
        sources = (*joints, "clock")
        names = [f"{j}/w_in:{k}" for j in joints for k in sources]
        names += [f"{j}/bias_hidden" for j in joints]
        names += [f"{j}/w_out:{k}" for j in joints for k in joints]
        names += [f"{j}/bias_out" for j in joints]
        n = len(joints)
        w_in = np.zeros((n, n + 1))
        w_in[:, n] = 1.0
        w_out = np.eye(n)
        default = np.concatenate([w_in.ravel(), np.zeros(n), w_out.ravel(), np.zeros(n)])
        size = len(names)
        return ParameterLayout(
            names=tuple(names),
            low=(-WEIGHT_LIMIT,) * size,
            high=(WEIGHT_LIMIT,) * size,
            default=tuple(float(v) for v in default),
        )

    def initial_parameters(self, rng: np.random.Generator | None = None) -> np.ndarray:
        if rng is None:
            return self.layout.default_vector()
        return self.layout.perturbed(rng, INITIAL_NOISE_FRACTION)

    def node_coordinates(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Substrate coordinates (x, y, z) of the input (J+1), hidden (J) and output (J) nodes."""
        xy = self.topology.normalized_xy
        n = xy.shape[0]
        inputs = np.vstack([np.column_stack([xy, np.full(n, -1.0)]), [[0.0, 0.0, -1.0]]])
        hidden = np.column_stack([xy, np.zeros(n)])
        outputs = np.column_stack([xy, np.ones(n)])
        return inputs, hidden, outputs

    def unpack(
        self, parameters: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(W_in, b_hidden, W_out, b_out) of a parameter vector (copies)."""
        vector = check_parameters(self, parameters)
        (hi, ki), nb, (ho, ko), _ = self.shapes
        cut = np.cumsum([hi * ki, nb, ho * ko])
        w_in, b_h, w_out, b_o = np.split(vector, cut)
        return w_in.reshape(hi, ki).copy(), b_h.copy(), w_out.reshape(ho, ko).copy(), b_o.copy()

    def controller(self, parameters: np.ndarray) -> SubstrateController:
        w_in, b_h, w_out, b_o = self.unpack(parameters)
        below, above = self.topology.half_ranges
        return SubstrateController(
            w_in=w_in,
            b_hidden=b_h,
            w_out=w_out,
            b_out=b_o,
            omega_rad_s=self.clock_rad_s,
            below=below,
            above=above,
            continuous=np.asarray(self.topology.continuous, dtype=bool),
        )


class SubstrateController:
    """Per-episode clock of the substrate network; the sensed angles close the loop."""

    def __init__(
        self,
        *,
        w_in: np.ndarray,
        b_hidden: np.ndarray,
        w_out: np.ndarray,
        b_out: np.ndarray,
        omega_rad_s: float,
        below: np.ndarray,
        above: np.ndarray,
        continuous: np.ndarray,
    ) -> None:
        self._w_in, self._b_hidden, self._w_out, self._b_out = w_in, b_hidden, w_out, b_out
        self._omega = omega_rad_s
        self._targets = JointRangeMap(below=below, above=above)
        self._inv_above = np.divide(1.0, above, out=np.zeros_like(above), where=above > 0.0)
        self._inv_below = np.divide(1.0, below, out=np.zeros_like(below), where=below > 0.0)
        self._continuous = continuous if bool(np.any(continuous)) else None
        self._inputs = np.zeros(w_in.shape[1])
        self.time_s = 0.0

    def _normalized(self, angles: np.ndarray) -> np.ndarray:
        """Sensed angles as fractions of the joint range (inverse of the target map), [-1, 1]."""
        if self._continuous is not None:
            wrapped = wrap_angle(angles)
            angles = np.where(self._continuous, wrapped, angles)
        u = np.maximum(angles, 0.0) * self._inv_above + np.minimum(angles, 0.0) * self._inv_below
        return np.minimum(np.maximum(u, -1.0), 1.0)

    def control(self, dt_s: float, sensors: Sensors) -> np.ndarray:
        """Advance ``dt_s`` seconds; targets from the sensed angles and the clock (radians)."""
        self.time_s += dt_s
        n = self._inputs.size - 1
        self._inputs[:n] = self._normalized(np.asarray(sensors.joint_angles_rad, dtype=float))
        self._inputs[n] = math.sin(self._omega * self.time_s)
        hidden = np.tanh(self._w_in.dot(self._inputs) + self._b_hidden)
        command = np.tanh(self._w_out.dot(hidden) + self._b_out)
        return self._targets(command)


__all__ = ["WEIGHT_LIMIT", "SubstrateController", "SubstrateSpec"]
