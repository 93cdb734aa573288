"""Hopf-oscillator CPG with a central clock and diffusive coupling (paper 000, sec. 4.1, eqs. 1-3).

Oscillator ``k`` (``k = 0`` is the central clock C_c, ``k = 1..J`` drive the active joints) has
state ``(x_k, y_k)`` and follows::

    dx_k/dt = gamma * (mu - r_k^2) * x_k - omega_bar_k * y_k                         (1)
    dy_k/dt = gamma * (mu - r_k^2) * y_k + omega_bar_k * x_k                         (2)
    omega_bar_k = omega + sum_j w_kj / r_k * [(x_k y_j - x_j y_k) cos(phi_kj)
                                              - (x_k x_j + y_k y_j) sin(phi_kj)]     (3)

with ``r_k = sqrt(x_k^2 + y_k^2)``, ``omega = 2*pi*omega_hz``. Oscillators run on the unit
circle (``mu = 1``); the joint amplitude is applied to the output instead (the paper's ``mu``
becomes ``amplitude^2`` after scaling ``x``), so phase locking does not depend on amplitudes and
an amplitude of 0 gives an exactly still joint.

Network (paper 000, Fig. 2c): every joint oscillator is coupled to the clock with weight
``coupling_weight`` and desired phase difference ``phi_k0 = -phase_k``, so it locks to
``theta_k = theta_clock + phase_k``: the *phase shift* ``phase_k`` (radians) is the learnable
parameter. ``feedback_weight`` (default 0) couples the joints back onto the clock
(``phi_0k = +phase_k``); with 0 the clock is an undisturbed reference.

Output modes:

* ``"oscillate"``: ``target_k = amplitude_k * x_k`` (radians, clipped to the joint limits);
* ``"rotate"``: continuous rotation, ``target_k = direction * atan2(x_k, y_k)`` (the paper's
  ``arctan(x/y)`` with the quadrant chosen). With ``direction = 1`` the angle decreases as the
  phase advances. ``setpoint`` says how that angle reaches a position servo:

  - ``"unwrapped"`` (default): the target grows without jumps, counting whole turns; a servo
    that falls behind (a stalled or loaded crank) must make up every lost turn, running at its
    torque limit until it has;
  - ``"circular"``: the setpoint is an angle on the circle, as the paper's ``arctan`` is: the
    target sent is the equivalent of the setpoint nearest to the measured joint angle
    (``angle + wrap(target - angle)``, the error wrapped into [-pi, pi)), as a servo that
    measures its angle modulo a turn tracks it; a crank that falls more than half a turn
    behind slips to the next cycle instead of owing it.

All oscillators start at phase pi/2 (``x = 0, y = 1``), so both modes start at target 0 (the rest
pose); ``initial_phase="locked"`` instead starts each joint oscillator at its phase shift, and
``initial_radius`` (default 1, on the limit cycle) sets the starting radius.

Integration (:class:`HopfController`): in polar form ``x + iy = r e^{i theta}`` the equations
separate exactly into a radial part ``dr/dt = gamma (1 - r^2) r``, solved in closed form, and the
phases ``dtheta_k/dt = omega + sum_j w_kj r_j sin(theta_j - theta_k - phi_kj)``, integrated with
classical RK4 in ``ceil(dt * (omega + coupling) / 0.5)`` substeps per control step (coupling: the
largest total weight one oscillator receives). In the paper's architecture (clock -> joints only,
``feedback_weight = 0``, oscillators on the cycle) the phases have a closed-form solution too,
which ``integrator="auto"`` (default) uses: each joint's lag behind its set shift obeys
``dpsi/dt = -w sin(psi)``, so ``tan(psi/2)`` decays as ``exp(-w t)``. ``integrator="rk4"``
forces the general path.

Parameter vector (stable order; names use Joint.name):

* ``i``: ``"<joint>/phase"`` in [-pi, pi], default 0 (the paper's initial gait);
* with ``learn_amplitudes=True`` (oscillate only), ``J + i``: ``"<joint>/amplitude"`` in
  [0, joint half range] radians, default ``amplitude_rad`` (clipped to the range);
* with ``learn_frequency=True``, last: ``"omega_hz"`` in [0.05, 5], default ``omega_hz``.

``initial_parameters(rng)`` draws the phases uniformly in [-pi, pi] (other entries default).
:meth:`HopfController.retune` changes parameters of a running controller without resetting its
oscillators (life-long learning, paper 000).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np

from brains.base import BrainError, Sensors, check_parameters, wrap_angle
from brains.direct import DirectBrain
from brains.topology import BrainTopology, ParameterLayout

HopfMode = Literal["oscillate", "rotate"]
InitialPhase = Literal["clock", "locked"]
Setpoint = Literal["unwrapped", "circular"]
Integrator = Literal["auto", "rk4"]
_FREQUENCY_BOUNDS_HZ = (0.05, 5.0)


@dataclass(frozen=True, kw_only=True)
class HopfSpec(DirectBrain):
    """Hopf CPG with a central clock for one body (equations and layout in the module doc).

    ``gamma`` (1/s) is the radial convergence rate constant, ``coupling_weight`` and
    ``feedback_weight`` (1/s) the clock -> joint and joint -> clock weights ``w``.
    """

    topology: BrainTopology
    omega_hz: float = 0.7
    mode: HopfMode = "oscillate"
    amplitude_rad: float = 0.5
    gamma: float = 5.0
    coupling_weight: float = 5.0
    feedback_weight: float = 0.0
    learn_amplitudes: bool = False
    learn_frequency: bool = False
    initial_phase: InitialPhase = "clock"
    direction: float = 1.0
    initial_radius: float = 1.0
    integrator: Integrator = "auto"
    setpoint: Setpoint = "unwrapped"
    brain_name: str = "hopf"

    def __post_init__(self) -> None:
        if self.mode not in ("oscillate", "rotate"):
            raise BrainError(f"hopf: mode must be 'oscillate' or 'rotate', got {self.mode!r}")
        if self.initial_phase not in ("clock", "locked"):
            raise BrainError(
                f"hopf: initial_phase must be 'clock' or 'locked', got {self.initial_phase!r}"
            )
        lo, hi = _FREQUENCY_BOUNDS_HZ
        if not lo <= self.omega_hz <= hi:
            raise BrainError(f"hopf: omega_hz must be in [{lo}, {hi}], got {self.omega_hz}")
        if self.mode == "rotate" and self.learn_amplitudes:
            raise BrainError("hopf: learn_amplitudes has no meaning in mode 'rotate'")
        if self.amplitude_rad < 0.0 or self.gamma <= 0.0 or self.initial_radius <= 0.0:
            raise BrainError("hopf: amplitude_rad must be >= 0, gamma and initial_radius > 0")
        if self.integrator not in ("auto", "rk4"):
            raise BrainError(f"hopf: integrator must be 'auto' or 'rk4', got {self.integrator!r}")
        if self.setpoint not in ("unwrapped", "circular"):
            raise BrainError(
                f"hopf: setpoint must be 'unwrapped' or 'circular', got {self.setpoint!r}"
            )
        if self.direction not in (1.0, -1.0):
            raise BrainError(f"hopf: direction must be 1 or -1, got {self.direction}")

    @cached_property
    def max_amplitudes(self) -> np.ndarray:
        """Largest amplitude per joint that stays within its limits, radians."""
        below, above = self.topology.half_ranges
        return np.minimum(below, above)

    @cached_property
    def layout(self) -> ParameterLayout:
        joints = self.topology.joint_names
        entries = [(f"{j}/phase", -math.pi, math.pi, 0.0) for j in joints]
        if self.learn_amplitudes:
            entries += [
                (f"{j}/amplitude", 0.0, float(a), min(self.amplitude_rad, float(a)))
                for j, a in zip(joints, self.max_amplitudes, strict=True)
            ]
        if self.learn_frequency:
            entries.append(("omega_hz", *_FREQUENCY_BOUNDS_HZ, self.omega_hz))
        return ParameterLayout.from_entries(entries)

    def initial_parameters(self, rng: np.random.Generator | None = None) -> np.ndarray:
        vector = self.layout.default_vector()
        if rng is not None:
            n = self.topology.n_joints
            vector[:n] = rng.uniform(-math.pi, math.pi, size=n)
        return vector

    def unpack(self, parameters: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """(phase shifts (J,), amplitudes (J,) radians, omega_hz) of a parameter vector."""
        vector = check_parameters(self, parameters)
        n = self.topology.n_joints
        phases = vector[:n].copy()
        if self.learn_amplitudes:
            amplitudes = np.clip(vector[n : 2 * n], 0.0, self.max_amplitudes)
        else:
            amplitudes = np.minimum(self.amplitude_rad, self.max_amplitudes)
        omega_hz = float(vector[-1]) if self.learn_frequency else self.omega_hz
        return phases, amplitudes, omega_hz

    def coupling(self, phases: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(w_kj in 1/s, phi_kj in radians) of eq. 3 over the J + 1 oscillators (clock first)."""
        k = phases.size + 1
        weights = np.zeros((k, k))
        phi = np.zeros((k, k))
        weights[1:, 0] = self.coupling_weight
        phi[1:, 0] = -phases
        weights[0, 1:] = self.feedback_weight
        phi[0, 1:] = phases
        return weights, phi

    def controller(self, parameters: np.ndarray) -> HopfController:
        phases, _, _ = self.unpack(parameters)
        start = np.full(phases.size + 1, math.pi / 2.0)
        if self.initial_phase == "locked":
            start[1:] += phases
        controller = HopfController(spec=self, initial_phases=start)
        controller.retune(parameters)
        return controller


class HopfController:
    """Per-episode oscillator states of a :class:`HopfSpec`, in polar form (vectorized).

    With ``x + iy = r e^{i theta}``, eqs. (1)-(3) separate exactly into
    ``dr/dt = gamma (1 - r^2) r`` (solved in closed form each step) and
    ``dtheta_k/dt = omega + sum_j w_kj r_j sin(theta_j - theta_k - phi_kj)`` (RK4, or the closed
    form of the clock-driven star, see the module doc). The phase is
    integrated without wrapping, so the rotate-mode target ``atan2(x, y) = pi/2 - theta`` comes
    out unwrapped for free.
    """

    def __init__(self, *, spec: HopfSpec, initial_phases: np.ndarray) -> None:
        self._spec = spec
        self.theta = np.array(initial_phases, dtype=float)
        """Unwrapped phase of the clock (index 0) and the joint oscillators, radians."""
        self.radius = np.full(self.theta.size, spec.initial_radius)
        """Oscillator radii; converge to 1 (the limit cycle) at rate ``gamma``."""
        self._lower, self._upper = spec.topology.limits
        self._dt = math.nan
        self._substeps = 1
        self._decay = 1.0
        self._on_cycle = bool(np.all(self.radius == 1.0))
        self._pull = np.zeros((0, 0), dtype=complex)
        self._shifts = np.zeros(spec.topology.n_joints)
        self._lock_decay = 1.0
        self._closed_form = spec.integrator == "auto" and spec.feedback_weight == 0.0
        self._amplitudes = np.zeros(spec.topology.n_joints)
        self._omega = 0.0
        self._circular = spec.mode == "rotate" and spec.setpoint == "circular"

    def retune(self, parameters: np.ndarray) -> None:
        """Use new parameters from now on, keeping the oscillator states (online learning)."""
        phases, amplitudes, omega_hz = self._spec.unpack(parameters)
        weights, phi = self._spec.coupling(phases)
        self._pull = weights * np.exp(-1j * phi)
        self._shifts = phases
        self._amplitudes = amplitudes
        self._omega = 2.0 * math.pi * omega_hz
        self._dt = math.nan  # the substep count depends on omega

    @property
    def x(self) -> np.ndarray:
        return self.radius * np.cos(self.theta)

    @property
    def y(self) -> np.ndarray:
        return self.radius * np.sin(self.theta)

    def phases(self) -> np.ndarray:
        """Current phase of every oscillator (clock first), wrapped to [-pi, pi)."""
        return wrap_angle(self.theta)

    def _phase_rate(self, theta: np.ndarray, pull: np.ndarray) -> np.ndarray:
        # sum_j w r_j sin(theta_j - theta_k - phi_kj) = Im(e^{-i theta_k} sum_j P_kj e^{i theta_j})
        # with P = w r_j e^{-i phi}: one complex mat-vec instead of a (K, K) sine.
        unit = np.exp(1j * theta)
        return self._omega + (unit.conj() * pull.dot(unit)).imag

    def _prepare(self, dt_s: float) -> None:
        if not (dt_s >= 0.0 and math.isfinite(dt_s)):
            raise BrainError(f"hopf: control step must be a finite dt_s >= 0, got {dt_s}")
        spec = self._spec
        # Largest |dtheta/dt|: a joint hears the clock, the clock hears every joint.
        coupling = max(
            abs(spec.coupling_weight), spec.topology.n_joints * abs(spec.feedback_weight)
        )
        rate = abs(self._omega) + coupling
        self._substeps = max(1, math.ceil(dt_s * rate / 0.5))
        self._decay = math.exp(-2.0 * spec.gamma * dt_s)
        self._lock_decay = math.exp(-spec.coupling_weight * dt_s)
        self._dt = dt_s

    def _advance_star(self, dt_s: float) -> None:
        """Exact step of the clock-driven star on the limit cycle (no feedback onto the clock).

        The clock turns at omega; each joint's lag ``psi = theta - theta_clock - phase`` obeys
        ``dpsi/dt = -w sin(psi)``, solved by ``tan(psi/2) <- tan(psi/2) * exp(-w dt)``.
        """
        theta = self.theta
        lag = wrap_angle(theta[1:] - theta[0] - self._shifts)
        new_lag = 2.0 * np.arctan(np.tan(0.5 * lag) * self._lock_decay)
        advanced = theta + self._omega * dt_s
        advanced[1:] += new_lag - lag
        self.theta = advanced

    def _advance(self, dt_s: float) -> None:
        if self._on_cycle and self._closed_form:
            self._advance_star(dt_s)
            return
        pull = self._pull if self._on_cycle else self._pull * self.radius[None, :]
        h = dt_s / self._substeps
        theta = self.theta
        for _ in range(self._substeps):
            k1 = self._phase_rate(theta, pull)
            k2 = self._phase_rate(theta + 0.5 * h * k1, pull)
            k3 = self._phase_rate(theta + 0.5 * h * k2, pull)
            k4 = self._phase_rate(theta + h * k3, pull)
            theta = theta + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        self.theta = theta
        if not self._on_cycle:
            # r^2(t + dt) = 1 / (1 + (1/r^2 - 1) e^{-2 gamma dt}): exact; r = 1 stays 1.
            inverse = 1.0 / (self.radius * self.radius)
            self.radius = 1.0 / np.sqrt(1.0 + (inverse - 1.0) * self._decay)
            self._on_cycle = bool(np.all(self.radius == 1.0))

    def control(self, dt_s: float, sensors: Sensors) -> np.ndarray:
        """Advance ``dt_s`` seconds; joint targets in radians (rotating: unwrapped, or the
        setpoint's equivalent nearest to the measured angle with ``setpoint="circular"``)."""
        if dt_s != self._dt:
            self._prepare(dt_s)
        self._advance(dt_s)
        if self._spec.mode == "oscillate":
            scale = self._amplitudes if self._on_cycle else self._amplitudes * self.radius[1:]
            targets = scale * np.cos(self.theta[1:])
            return np.minimum(np.maximum(targets, self._lower), self._upper)
        targets = self._spec.direction * (0.5 * math.pi - self.theta[1:])
        if not self._circular:
            return targets
        angles = np.asarray(sensors.joint_angles_rad, dtype=float)
        error = wrap_angle(targets - angles)
        return angles + error


__all__ = ["HopfController", "HopfMode", "HopfSpec"]
