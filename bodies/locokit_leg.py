"""The leg of the LocoKit quadruped of paper 000 (Fig. 2b) and its kinematic model (sec. 6.3).

The leg
-------
Each leg is a planar closed chain in the body's x-z plane (x forward, z up), actuated by two
continuously rotating servos that sit in the body (paper 000 sec. 3: "we place the actuators in
the body of the robot to keep the weight of the legs to a minimum"):

* ``p0`` (front actuator shaft) and ``p1`` (rear actuator shaft) are fixed in the body, a distance
  ``actuator_spacing_mm`` apart at the same height;
* the front crank (a LocoKit disk) turns ``p7`` around ``p0`` at radius ``front_crank_mm``, the rear
  crank turns ``p8`` around ``p1`` at radius ``rear_crank_mm``;
* the front coupler stick ``p7-p3`` (``front_coupler_mm``) and the rear coupler stick ``p8-p3``
  (``rear_coupler_mm``) meet in the knee joint ``p3`` below the body: body, two cranks and two
  couplers form the closed loop (a four-bar chain closed through the body, i.e. a planar five-bar
  with the body as ground link, Jansen/Strandbeest-like);
* the rear coupler continues rigidly through the knee to the foot ``p6``
  (``foot_extension_mm`` beyond ``p3``).

The six stick lengths are the morphological parameters optimized in sec. 6.3. The leg has two
degrees of freedom (the crank angles); a gait rotates both cranks at the CPG frequency with a
phase shift between them, and the foot follows a closed curve whose shape the phase shift sets.

Kinematic model (sec. 6.3, eq. 8)
---------------------------------
* ``A``: area of the reachable foot space, the image of the crank-angle torus, rasterized
  (``area_mm2``);
* ``S``: maximum step length: for each phase shift between the cranks, the horizontal extent of the
  stance part of the foot trajectory (its lowest ``STANCE_BAND`` of height); the maximum over phase
  shifts (``step_mm``);
* ``L``: total stick length (the six lengths, ``total_length_mm``);
* fitness (eq. 8) ``alpha*A/A_max + beta*S/S_max + gamma*L_min/L`` with alpha=0.6, beta=0.25,
  gamma=0.15, and 0 if a hard constraint is broken: a stick outside its limits, or a loop that
  does not close (or passes within ``min_knee_height_mm`` of a singular, stretched/folded pose)
  somewhere on the crank-angle torus, which would make the foot trajectory discontinuous, or
  crank disks that would touch.

The quadruped that carries four such legs is :mod:`bodies.locokit`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np
from scipy import ndimage

from bodies.catalog import locokit as catalog
from bodies.errors import BodyError

STANCE_BAND = 0.2
"""Fraction of a foot trajectory's height (from its lowest point) counted as stance for ``S``."""


@dataclass(frozen=True, kw_only=True)
class LegDesign:
    """The six stick lengths of a leg, in millimetres (see module doc for the geometry)."""

    actuator_spacing_mm: float
    front_crank_mm: float
    rear_crank_mm: float
    front_coupler_mm: float
    rear_coupler_mm: float
    foot_extension_mm: float

    def as_array(self) -> np.ndarray:
        """The lengths in field order, shape (6,)."""
        return np.array([getattr(self, f.name) for f in fields(self)], dtype=float)

    @classmethod
    def from_array(cls, lengths_mm: np.ndarray) -> LegDesign:
        """Inverse of :meth:`as_array`; raises BodyError for a wrong length."""
        values = np.asarray(lengths_mm, dtype=float).reshape(-1)
        names = [f.name for f in fields(cls)]
        if values.size != len(names):
            raise BodyError(f"a LegDesign has {len(names)} lengths, got {values.size}")
        return cls(**{name: float(v) for name, v in zip(names, values, strict=True)})

    @property
    def total_length_mm(self) -> float:
        """``L`` of eq. 8: the sum of the six stick lengths."""
        return float(self.as_array().sum())


LEG_PARAMETER_NAMES: tuple[str, ...] = tuple(f.name for f in fields(LegDesign))

MANUAL_LEG = LegDesign(
    actuator_spacing_mm=70.0,
    front_crank_mm=18.0,
    rear_crank_mm=18.0,
    front_coupler_mm=95.0,
    rear_coupler_mm=95.0,
    foot_extension_mm=60.0,
)
"""The hand-designed reference leg (our stand-in for the manual design of paper 000 Fig. 7a)."""


@dataclass(frozen=True, kw_only=True)
class LegLimits:
    """Hard constraints of the leg optimization (lengths in mm; ``(low, high)`` per stick)."""

    actuator_spacing_mm: tuple[float, float] = (40.0, 120.0)
    front_crank_mm: tuple[float, float] = (8.0, 40.0)
    rear_crank_mm: tuple[float, float] = (8.0, 40.0)
    front_coupler_mm: tuple[float, float] = (40.0, 200.0)
    rear_coupler_mm: tuple[float, float] = (40.0, 200.0)
    foot_extension_mm: tuple[float, float] = (0.0, 150.0)
    min_knee_height_mm: float = 8.0
    """Smallest allowed distance of the knee from the crank-pin line (keeps off singular poses)."""
    foot_box_mm: tuple[float, float, float, float] | None = None
    """Legal reachable space (sec. 6.4): ``(x_min, x_max, z_min, z_max)`` in the leg plane that
    every reachable foot position must lie in; ``None`` for no such constraint."""

    def low_high(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) arrays in :data:`LEG_PARAMETER_NAMES` order."""
        pairs = [getattr(self, name) for name in LEG_PARAMETER_NAMES]
        return np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])


@dataclass(frozen=True, kw_only=True)
class LegFitnessWeights:
    """Eq. 8: weights and the normalizing extremes (``area_max_mm2``, ``step_max_mm``,
    ``length_min_mm``).

    The paper found its extremes by separate optimizations of each term (A_max = 10253 mm^2,
    S_max = 139 mm, L_min = 370 mm for its leg). Ours come from the same procedure for this
    leg topology and :class:`LegLimits`: three 100-iteration SPSA runs from the manual leg, one
    per term (``tol locokit leg-extremes --seed 0``). The defaults are that
    command's result rounded to mm^2 and 0.1 mm; a slow test in
    ``tests/ecosystem/studies/test_locokit_life.py`` reruns it and fails when they drift apart.
    """

    alpha: float = 0.6
    beta: float = 0.25
    gamma: float = 0.15
    area_max_mm2: float = 26036.0
    step_max_mm: float = 229.9
    length_min_mm: float = 153.8


@dataclass(frozen=True, kw_only=True)
class LegEvaluation:
    """The kinematic model's answer for one design (eq. 8 terms)."""

    feasible: bool
    reason: str
    """``"ok"`` or the broken hard constraint."""
    area_mm2: float
    step_mm: float
    total_length_mm: float
    fitness: float


def crank_pins_mm(
    design: LegDesign, front_angle_rad: np.ndarray, rear_angle_rad: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Positions ``p7`` (front crank pin) and ``p8`` (rear) in the leg plane, shape (..., 2) (x, z).

    Joint angle 0 points the crank straight down; a positive angle is a right-handed rotation
    about +y (the actuator axis), which swings the lowest point of the crank backwards (-x).
    """
    half = design.actuator_spacing_mm / 2.0
    front = np.stack(
        [half - design.front_crank_mm * np.sin(front_angle_rad),
         -design.front_crank_mm * np.cos(front_angle_rad)],
        axis=-1,
    )
    rear = np.stack(
        [-half - design.rear_crank_mm * np.sin(rear_angle_rad),
         -design.rear_crank_mm * np.cos(rear_angle_rad)],
        axis=-1,
    )
    return front, rear


def knee_and_foot_mm(
    design: LegDesign, front_angle_rad: np.ndarray, rear_angle_rad: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Knee ``p3`` and foot ``p6`` (shape (..., 2)), and the knee height above the p7-p8 line.

    The knee takes the lower of the two circle intersections (the one below the line from the
    rear pin to the front pin). Where the loop cannot close, the knee height is NaN.
    """
    p7, p8 = crank_pins_mm(design, np.asarray(front_angle_rad), np.asarray(rear_angle_rad))
    chord = p7 - p8
    dist = np.linalg.norm(chord, axis=-1)
    l1, l2 = design.front_coupler_mm, design.rear_coupler_mm
    along = (dist**2 + l2**2 - l1**2) / (2.0 * dist)  # from p8 towards p7
    with np.errstate(invalid="ignore"):
        height = np.sqrt(l2**2 - along**2)
    unit = chord / dist[..., None]
    down = np.stack([unit[..., 1], -unit[..., 0]], axis=-1)  # chord rotated by -90 degrees
    knee = p8 + along[..., None] * unit + height[..., None] * down
    foot = knee + (knee - p8) * (design.foot_extension_mm / l2)
    return knee, foot, height


def _torus(n: int) -> tuple[np.ndarray, np.ndarray]:
    angles = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    return np.meshgrid(angles, angles, indexing="ij")


def check_leg(design: LegDesign, limits: LegLimits = LegLimits(), samples: int = 96) -> str:
    """``"ok"`` or the first broken hard constraint, naming the stick or the pose."""
    lengths = design.as_array()
    low, high = limits.low_high()
    for name, value, lo, hi in zip(LEG_PARAMETER_NAMES, lengths, low, high, strict=True):
        if not lo <= value <= hi:
            return f"{name} = {value:.1f} mm outside [{lo:.0f}, {hi:.0f}] mm"
    disks_mm = design.front_crank_mm + design.rear_crank_mm + 2000.0 * catalog.DISK_RIM_M
    if design.actuator_spacing_mm < disks_mm:
        return (
            f"crank disks overlap: actuator_spacing_mm {design.actuator_spacing_mm:.1f} < "
            f"{disks_mm:.1f} mm (both cranks plus their disk rims)"
        )
    front, rear = _torus(samples)
    _, _, height = knee_and_foot_mm(design, front, rear)
    if not np.all(np.isfinite(height)):
        return "the loop does not close for every pair of crank angles"
    if float(height.min()) < limits.min_knee_height_mm:
        return (
            f"the knee comes within {float(height.min()):.1f} mm of a singular pose "
            f"(limit {limits.min_knee_height_mm} mm)"
        )
    if limits.foot_box_mm is not None:
        _, foot, _ = knee_and_foot_mm(design, front, rear)
        x_min, x_max, z_min, z_max = limits.foot_box_mm
        x, z = foot[..., 0], foot[..., 1]
        if x.min() < x_min or x.max() > x_max or z.min() < z_min or z.max() > z_max:
            return "the foot leaves the legal reachable space (foot_box_mm)"
    return "ok"


def narrow_limits(design: LegDesign = MANUAL_LEG, margin_mm: float = 15.0) -> LegLimits:
    """Sec. 6.4's narrow legal reachable space: the bounding box of ``design``'s reachable foot
    positions grown by ``margin_mm``, so optimized legs stay close to it (and transferable)."""
    front, rear = _torus(96)
    _, foot, _ = knee_and_foot_mm(design, front, rear)
    low, high = foot.reshape(-1, 2).min(axis=0), foot.reshape(-1, 2).max(axis=0)
    return LegLimits(foot_box_mm=(float(low[0]) - margin_mm, float(high[0]) + margin_mm,
                                  float(low[1]) - margin_mm, float(high[1]) + margin_mm))


def reachable_area_mm2(design: LegDesign, pixel_mm: float = 2.0) -> float:
    """``A``: area of the set of foot positions over all crank-angle pairs, in mm^2.

    The torus is sampled densely enough that neighbouring samples land less than 1.5 pixels
    apart, the foot positions are rasterized on a ``pixel_mm`` grid and one-pixel holes are
    closed (scipy.ndimage). A boundary pixel is only partly inside, so the boundary pixels count
    half (this removes the rasterization's bias of about half a pixel times the perimeter).
    The design must be feasible (see :func:`check_leg`); BodyError otherwise.
    """
    n = 96
    while True:
        front, rear = _torus(n)
        _, foot, height = knee_and_foot_mm(design, front, rear)
        if not np.all(np.isfinite(height)):
            raise BodyError("reachable_area_mm2: the leg's loop does not close everywhere")
        spacing = max(
            float(np.max(np.linalg.norm(np.diff(foot, axis=axis), axis=-1))) for axis in (0, 1)
        )
        if spacing < 1.5 * pixel_mm or n >= 1024:
            break
        n = min(1024, int(n * spacing / (1.4 * pixel_mm)) + 1)
    points = foot.reshape(-1, 2)
    cells = np.floor((points - points.min(axis=0)) / pixel_mm).astype(int)
    grid = np.zeros(tuple(cells.max(axis=0) + 3), dtype=bool)
    grid[cells[:, 0] + 1, cells[:, 1] + 1] = True
    grid = ndimage.binary_closing(grid, structure=np.ones((3, 3), dtype=bool))
    boundary = grid & ~ndimage.binary_erosion(grid)
    return (float(grid.sum()) - 0.5 * float(boundary.sum())) * pixel_mm**2


def foot_trajectory_mm(
    design: LegDesign, phase_shift_rad: float, samples: int = 360
) -> np.ndarray:
    """Foot positions (samples, 2) over one revolution with the rear crank ``phase_shift_rad``
    ahead of the front crank."""
    angle = np.linspace(0.0, 2.0 * math.pi, samples, endpoint=False)
    _, foot, _ = knee_and_foot_mm(design, angle, angle + phase_shift_rad)
    return foot


def step_length_mm(design: LegDesign, phase_shift_rad: float) -> float:
    """Horizontal extent of the stance part (lowest :data:`STANCE_BAND` of height) of a gait."""
    foot = foot_trajectory_mm(design, phase_shift_rad)
    z = foot[:, 1]
    stance = z <= z.min() + STANCE_BAND * (z.max() - z.min())
    x = foot[stance, 0]
    return float(x.max() - x.min())


def max_step_length_mm(design: LegDesign, phase_shifts: int = 72) -> tuple[float, float]:
    """``S`` and the phase shift (rad) that gives it, over ``phase_shifts`` shifts in [0, 2 pi)."""
    shifts = np.linspace(0.0, 2.0 * math.pi, phase_shifts, endpoint=False)
    steps = [step_length_mm(design, float(s)) for s in shifts]
    best = int(np.argmax(steps))
    return steps[best], float(shifts[best])


def evaluate_leg(
    design: LegDesign,
    weights: LegFitnessWeights = LegFitnessWeights(),
    limits: LegLimits = LegLimits(),
) -> LegEvaluation:
    """A, S, L and the eq. 8 fitness of a design (fitness 0 if a hard constraint is broken)."""
    reason = check_leg(design, limits)
    if reason != "ok":
        return LegEvaluation(
            feasible=False, reason=reason, area_mm2=0.0, step_mm=0.0,
            total_length_mm=design.total_length_mm, fitness=0.0,
        )
    area = reachable_area_mm2(design)
    step, _ = max_step_length_mm(design)
    length = design.total_length_mm
    fitness = (
        weights.alpha * area / weights.area_max_mm2
        + weights.beta * step / weights.step_max_mm
        + weights.gamma * weights.length_min_mm / length
    )
    return LegEvaluation(
        feasible=True, reason="ok", area_mm2=area, step_mm=step,
        total_length_mm=length, fitness=float(fitness),
    )


def scale_leg(design: LegDesign, factor: float) -> LegDesign:
    """The same leg with every stick scaled by ``factor``."""
    return replace(design, **{n: getattr(design, n) * factor for n in LEG_PARAMETER_NAMES})


__all__ = [
    "LEG_PARAMETER_NAMES",
    "MANUAL_LEG",
    "STANCE_BAND",
    "LegDesign",
    "LegEvaluation",
    "LegFitnessWeights",
    "LegLimits",
    "check_leg",
    "crank_pins_mm",
    "evaluate_leg",
    "foot_trajectory_mm",
    "knee_and_foot_mm",
    "max_step_length_mm",
    "narrow_limits",
    "reachable_area_mm2",
    "scale_leg",
    "step_length_mm",
]
