"""Sinusoidal CPG (paper 001): ``u_i(t) = a_i * sin(omega * t + f_i) + offset_i``, shared omega.

``u_i`` is a normalized command (clipped to [-1, 1]) mapped to the joint range (0 -> 0 rad,
+1 -> upper limit, -1 -> lower limit), so amplitudes and offsets are fractions of the range and
mean the same on every body. ``omega = 2*pi*frequency_hz``; ``t`` is the controller's own time,
the sum of the ``dt_s`` it was stepped with (the first target is for ``t = dt_s``).

Parameter vector (stable order; names use Joint.name):

* ``3 * i``: ``"<joint>/amplitude"`` in [0, 1], default 0.5;
* ``3 * i + 1``: ``"<joint>/phase"`` in [-pi, pi] radians, default 0;
* ``3 * i + 2``: ``"<joint>/offset"`` in [-1, 1], default 0;
* with ``learn_frequency=True`` (default), last: ``"frequency_hz"`` in [0.1, 3], default
  ``frequency_hz`` (1 Hz). With ``learn_frequency=False`` the frequency is fixed.

``initial_parameters(rng)`` draws phases uniformly in [-pi, pi] and keeps the other defaults.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from brains.base import BrainError, Sensors, check_parameters
from brains.direct import DirectBrain
from brains.topology import BrainTopology, JointRangeMap, ParameterLayout

FREQUENCY_BOUNDS_HZ = (0.1, 3.0)


@dataclass(frozen=True, kw_only=True)
class SineSpec(DirectBrain):
    """Open-loop sinusoidal pattern generator for one body (module doc: equation and layout)."""

    topology: BrainTopology
    frequency_hz: float = 1.0
    learn_frequency: bool = True
    brain_name: str = "sine"

    def __post_init__(self) -> None:
        lo, hi = FREQUENCY_BOUNDS_HZ
        if not lo <= self.frequency_hz <= hi:
            raise BrainError(f"sine: frequency_hz must be in [{lo}, {hi}], got {self.frequency_hz}")

    @cached_property
    def layout(self) -> ParameterLayout:
        entries = [
            entry
            for joint in self.topology.joint_names
            for entry in (
                (f"{joint}/amplitude", 0.0, 1.0, 0.5),
                (f"{joint}/phase", -math.pi, math.pi, 0.0),
                (f"{joint}/offset", -1.0, 1.0, 0.0),
            )
        ]
        if self.learn_frequency:
            entries.append(("frequency_hz", *FREQUENCY_BOUNDS_HZ, self.frequency_hz))
        return ParameterLayout.from_entries(entries)

    def initial_parameters(self, rng: np.random.Generator | None = None) -> np.ndarray:
        vector = self.layout.default_vector()
        if rng is not None:
            n = self.topology.n_joints
            vector[1 : 3 * n : 3] = rng.uniform(-math.pi, math.pi, size=n)
        return vector

    def controller(self, parameters: np.ndarray) -> SineController:
        vector = check_parameters(self, parameters)
        n = self.topology.n_joints
        per_joint = vector[: 3 * n].reshape(n, 3)
        frequency = float(vector[-1]) if self.learn_frequency else self.frequency_hz
        below, above = self.topology.half_ranges
        return SineController(
            amplitude=per_joint[:, 0].copy(),
            phase=per_joint[:, 1].copy(),
            offset=per_joint[:, 2].copy(),
            omega_rad_s=2.0 * math.pi * frequency,
            below=below,
            above=above,
        )


class SineController:
    """Per-episode clock of a sinusoidal CPG."""

    def __init__(
        self,
        *,
        amplitude: np.ndarray,
        phase: np.ndarray,
        offset: np.ndarray,
        omega_rad_s: float,
        below: np.ndarray,
        above: np.ndarray,
    ) -> None:
        self._amplitude, self._phase, self._offset = amplitude, phase, offset
        self._omega = omega_rad_s
        self._targets = JointRangeMap(below=below, above=above)
        self.time_s = 0.0

    def control(self, dt_s: float, sensors: Sensors) -> np.ndarray:
        """Advance the clock by ``dt_s`` seconds and return the joint targets (radians)."""
        self.time_s += dt_s
        command = self._amplitude * np.sin(self._omega * self.time_s + self._phase) + self._offset
        return self._targets(command)


__all__ = ["FREQUENCY_BOUNDS_HZ", "SineController", "SineSpec"]
