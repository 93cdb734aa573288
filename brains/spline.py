"""Cyclic-spline controller (paper 001, RL PoWER): one periodic cubic spline per joint.

Each joint has ``n`` learnable control values ``a_0 .. a_{n-1}`` in [0, 1]. As in the paper, an
extra closing point repeats the first value (``a_n = a_0``), so the ``n + 1`` points sit at
``t_i = i / n`` (the paper's ``t_i = i / (N - 1)`` for ``N = n + 1`` points) on the cycle [0, 1].
They are interpolated by a periodic cubic spline (``scipy.interpolate.CubicSpline``,
``bc_type="periodic"``). At time ``t`` the cycle position is ``(t mod period_s) / period_s``;
the spline value ``a`` maps to the command ``u = 2a - 1`` (clipped to [-1, 1]), so ``a = 0.5``
is the rest pose, 1 the upper and 0 the lower joint limit.

Parameter vector (stable order, joint-major): ``n * i + k`` is ``"<joint>/a<k>"`` in [0, 1],
default 0.5 (paper: "initialised with n values of 0.5"); ``initial_parameters(rng)`` adds
Gaussian noise (sigma 0.1, clipped), like RL PoWER's initial policy.

Learning grows the splines: :meth:`SplineSpec.resample` evaluates the current splines at
``n_new`` new control points, and :meth:`SplineSpec.with_points` gives the matching spec.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from brains.base import Brain, BrainError, Resampler, Sensors, check_parameters
from brains.direct import DirectBrain
from brains.topology import BrainTopology, JointRangeMap, ParameterLayout

if TYPE_CHECKING:  # imported where a spline is built: scipy.interpolate (with scipy.optimize)
    from scipy.interpolate import CubicSpline  # took 0.23 s (python -X importtime, half speed)

INITIAL_NOISE_SIGMA = 0.1


def cyclic_splines(values: np.ndarray) -> CubicSpline:
    """Periodic cubic splines through ``values`` (J, n) at ``t = k/n``, closed at ``t = 1``.

    The result maps cycle positions in [0, 1] to arrays of J values.
    """
    from scipy.interpolate import CubicSpline

    points = np.asarray(values, dtype=float)
    closed = np.concatenate([points, points[:, :1]], axis=1)
    knots = np.linspace(0.0, 1.0, closed.shape[1])
    return CubicSpline(knots, closed, axis=1, bc_type="periodic")


def resample_values(values: np.ndarray, n_new: int) -> np.ndarray:
    """Control values (J, n) -> (J, n_new) on the same periodic splines, clipped to [0, 1]."""
    if n_new < 1:
        raise BrainError(f"spline: cannot resample to {n_new} control points (need >= 1)")
    spline = cyclic_splines(values)
    return np.clip(spline(np.arange(n_new) / n_new), 0.0, 1.0)


@dataclass(frozen=True, kw_only=True)
class SplineSpec(DirectBrain):
    """Cyclic splines with ``n_points`` control values per joint and a cycle of ``period_s``."""

    topology: BrainTopology
    n_points: int = 4
    period_s: float = 1.0
    brain_name: str = "spline"

    def __post_init__(self) -> None:
        if self.n_points < 1:
            raise BrainError(f"spline: n_points must be >= 1, got {self.n_points}")
        if not self.period_s > 0.0:
            raise BrainError(f"spline: period_s must be > 0, got {self.period_s}")

    @cached_property
    def layout(self) -> ParameterLayout:
        names = tuple(
            f"{joint}/a{k}" for joint in self.topology.joint_names for k in range(self.n_points)
        )
        n = len(names)
        return ParameterLayout(names=names, low=(0.0,) * n, high=(1.0,) * n, default=(0.5,) * n)

    def initial_parameters(self, rng: np.random.Generator | None = None) -> np.ndarray:
        vector = self.layout.default_vector()
        if rng is not None:
            vector = np.clip(vector + rng.normal(0.0, INITIAL_NOISE_SIGMA, vector.size), 0.0, 1.0)
        return vector

    def values(self, parameters: np.ndarray) -> np.ndarray:
        """The control values as a (J, n_points) array."""
        vector = check_parameters(self, parameters)
        return vector.reshape(self.topology.n_joints, self.n_points)

    def with_points(self, n_new: int) -> SplineSpec:
        """The same spline brain with ``n_new`` control points per joint."""
        return dataclasses.replace(self, n_points=n_new)

    def resample(self, parameters: np.ndarray, n_new: int) -> np.ndarray:
        """Parameters for :meth:`with_points` ``(n_new)`` tracing the same splines."""
        return resample_values(self.values(parameters), n_new).reshape(-1)

    def sized(self, n_parameters: int) -> SplineSpec:
        """This brain with ``n_parameters`` values in all (any whole number per joint).

        RL PoWER grows the splines during learning (:mod:`learners.power`); a vector that is not
        a whole number of points per joint keeps this brain, whose controller names the length.
        """
        n_joints = self.topology.n_joints
        if n_parameters == self.n_parameters or n_joints == 0 or n_parameters % n_joints:
            return self
        return self.with_points(n_parameters // n_joints)

    def growing(self, points: int) -> tuple[Brain, Resampler] | None:
        return self.with_points(points), SplineResampler(self.topology.n_joints)

    def controller(self, parameters: np.ndarray) -> SplineController:
        below, above = self.topology.half_ranges
        return SplineController(
            spline=cyclic_splines(self.values(parameters)),
            period_s=self.period_s,
            below=below,
            above=above,
        )


@dataclass(frozen=True)
class SplineResampler:
    """Picklable growth step: a vector of ``n`` points per joint -> ``n + 1`` points per joint,
    tracing the same periodic splines (:func:`resample_values`)."""

    n_joints: int

    def __call__(self, vector: np.ndarray) -> np.ndarray:
        values = np.asarray(vector, dtype=float).reshape(self.n_joints, -1)
        return resample_values(values, values.shape[1] + 1).reshape(-1)


class SplineController:
    """Per-episode clock of a cyclic-spline controller.

    The spline's piecewise-cubic coefficients are taken from scipy once; a step finds the knot
    interval of the (uniform) grid directly and evaluates the cubic for all joints at once.
    """

    def __init__(
        self, *, spline: CubicSpline, period_s: float, below: np.ndarray, above: np.ndarray
    ) -> None:
        # CubicSpline(axis=1) keeps coefficients as (4, intervals, J); store (intervals, 4, J).
        self._coefficients = np.ascontiguousarray(np.moveaxis(spline.c, 0, 1))
        self._intervals = self._coefficients.shape[0]
        self._period = period_s
        self._targets = JointRangeMap(below=below, above=above)
        self.time_s = 0.0

    def control(self, dt_s: float, sensors: Sensors) -> np.ndarray:
        """Advance the clock by ``dt_s`` seconds and return the joint targets (radians)."""
        self.time_s += dt_s
        return self._targets(2.0 * self.values_at(self.time_s) - 1.0)

    def values_at(self, time_s: float) -> np.ndarray:
        """Spline values a (J,) at ``time_s`` (periodic in ``period_s``)."""
        position = (time_s % self._period) / self._period * self._intervals
        k = min(int(position), self._intervals - 1)
        d = (position - k) / self._intervals
        c3, c2, c1, c0 = self._coefficients[k]
        return ((c3 * d + c2) * d + c1) * d + c0


__all__ = ["SplineController", "SplineResampler", "SplineSpec", "cyclic_splines", "resample_values"]
