"""The LocoKit quadruped of paper 000 (Fig. 2) and the kinematic model of its leg (sec. 6.3).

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

The quadruped (:func:`quadruped_plan`) builds four such legs as a :class:`~bodies.plan.BodyPlan`:
each leg is two open chains (base -> crank -> coupler) whose couplers are pinned together at the
knee by a :class:`~bodies.plan.LoopConstraint`; see :func:`quadruped_plan` for how stiff that is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np
from scipy import ndimage
from scipy.spatial.transform import Rotation

from bodies.catalog import locokit as catalog
from bodies.errors import BodyError
from bodies.plan import (
    IDENTITY_QUAT,
    BodyPlan,
    Joint,
    Link,
    LoopConstraint,
    PlacedModule,
    Shape,
    Vec3,
    quat_to_matrix,
)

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
    per term (``tol locokit leg-extremes --seed 0``, which printed A_max = 26036 mm^2,
    S_max = 229.9 mm, L_min = 153.8 mm).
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


# --------------------------------------------------------------------------------------------
# The quadruped as a BodyPlan
# --------------------------------------------------------------------------------------------

LEG_NAMES: tuple[str, ...] = ("FL", "FR", "HL", "HR")
"""Legs in active-joint order: front-left, front-right, hind-left, hind-right."""

CRANK_NAMES: tuple[str, ...] = ("front", "rear")


@dataclass(frozen=True, kw_only=True)
class QuadrupedDesign:
    """Layout of the quadruped (metres): where the legs sit and how stiff the loops are.

    ``leg_x_m`` is the distance from the body centre to the middle of a leg's two actuators
    along x, ``leg_y_m`` the distance of an actuator's output face from the middle plane (the
    disks sit just outside it, the coupler sticks outside the disks). The axes of all eight
    actuators lie at the height ``axis_z_m`` above the body centre (0). The stance is wide
    (26 cm between the leg planes for a 19 cm tall robot): without the paper's boom (sec. 5.1),
    which held the robot upright, a narrower robot rolls over during learning.
    """

    leg: LegDesign = MANUAL_LEG
    body_size_m: tuple[float, float, float] = (0.36, 0.20, 0.05)
    leg_x_m: float = 0.14
    leg_y_m: float = 0.13
    axis_z_m: float = 0.0
    total_mass_kg: float = catalog.QUADRUPED_MASS_KG
    loop_max_force_n: float = 300.0
    """Max force of each knee LoopConstraint: about 4x the largest force one RX-10 can push
    through a crank pin (1.27 N m / 0.018 m = 71 N)."""


def quadruped_plan(design: QuadrupedDesign = QuadrupedDesign()) -> BodyPlan:
    """The 8-actuator LocoKit quadruped of paper 000 Fig. 2(a) as a BodyPlan.

    Links: link 0 is the body (frame box with the eight RX-10 actuators in it); every leg adds
    four links in this order: front crank, front coupler, rear crank, rear coupler (with foot).
    Joints: each crank hangs on a ``continuous`` *active* joint (an actuator shaft, axis +y);
    each coupler on a ``continuous`` *passive* joint (a free pin, ``active=False``, zero torque)
    at its crank pin. Active joints, in order: ``FL.front, FL.rear, FR.front, FR.rear, HL.front,
    HL.rear, HR.front, HR.rear``. At the development pose (all joint angles 0) every crank points
    straight down and the couplers meet at the knee.

    Closed loops: one :class:`LoopConstraint` per leg pins the knee point of the front coupler
    to the same point of the rear coupler (PyBullet ``createConstraint`` JOINT_POINT2POINT, built
    by ``ecosystem.sim.build``). A point-to-point pin is enough: both chains are planar (all
    their joint axes are parallel to y), so the pin only has to hold the knee in the plane.
    Stiffness: Bullet solves each pin as a hard constraint with its force capped at
    ``design.loop_max_force_n`` (300 N, about 4x what an actuator can push through its crank
    pin; the cap is never reached in walking). Position drift is corrected with Bullet's
    error-reduction parameter ``erp``: the LocoKit experiments set it to 0.8
    (``ecosystem.studies.locokit.GaitSettings.loop_erp``; Bullet's default of 0.2 lets
    a knee open by up to 5 cm when a foot strikes). With 0.8 the two copies of a knee stay
    within 8 mm of each other (typically 1 mm) over 10 s of trotting
    (``tests/ecosystem/test_locokit_life.py``).
    """
    base = _body_link(design)
    links: list[Link] = [base]
    joints: list[Joint] = []
    constraints: list[LoopConstraint] = []
    modules: list[PlacedModule] = [
        _module(0, "connector", None, (0.0, 0.0, 0.0), base.mass_kg)
    ]
    leg_mass = _legs_mass_kg(design.leg)
    for leg_name in LEG_NAMES:
        origin = _leg_origin_m(design, leg_name)
        leg_links, leg_joints, knee = _leg_links(design.leg, origin, leg_name, len(links))
        for link, joint in zip(leg_links, leg_joints, strict=True):
            kind = "actuator" if joint.active else "stick"
            modules.append(_module(len(modules), kind, 0, joint.position_m, link.mass_kg))
            links.append(replace(link, index=len(links)))
            joints.append(replace(joint, index=len(joints), module_index=len(modules) - 1))
        first = len(links) - 4
        constraints.append(
            LoopConstraint(
                name=f"{leg_name}.knee",
                link_a=first + 1,
                link_b=first + 3,
                point_m=knee,
                max_force_n=design.loop_max_force_n,
            )
        )
    if leg_mass * 4 >= design.total_mass_kg:
        raise BodyError("quadruped total_mass_kg is lighter than its legs")
    return BodyPlan(
        family="locokit",
        modules=tuple(modules),
        links=tuple(links),
        joints=tuple(joints),
        constraints=tuple(constraints),
        name="locokit-quadruped",
    )


def _module(
    index: int, module_type: str, parent: int | None, position_m: Vec3, mass_kg: float
) -> PlacedModule:
    return PlacedModule(
        index=index, family="locokit", module_type=module_type, parent=parent,
        parent_slot=None if parent is None else 0, rotation=0, position_m=position_m,
        orientation_xyzw=IDENTITY_QUAT, mass_kg=mass_kg, gene_id=index,
    )


def _legs_mass_kg(leg: LegDesign) -> float:
    sticks_m = (leg.front_coupler_mm + leg.rear_coupler_mm + leg.foot_extension_mm) / 1000.0
    disks = sum(
        catalog.DISK_DENSITY_KG_M3 * math.pi * (crank / 1000.0 + catalog.DISK_RIM_M) ** 2
        * catalog.DISK_THICKNESS_M
        for crank in (leg.front_crank_mm, leg.rear_crank_mm)
    )
    return (catalog.stick_mass_kg(sticks_m) + disks + catalog.FOOT_MASS_KG
            + catalog.CONNECTOR_MASS_KG)


def _body_link(design: QuadrupedDesign) -> Link:
    frame_mass = design.total_mass_kg - 4 * _legs_mass_kg(design.leg)
    actuators_mass = 8 * catalog.ACTUATOR_MASS_KG
    shapes = [
        Shape(kind="box", size_m=design.body_size_m, position_m=(0.0, 0.0, 0.0),
              mass_kg=frame_mass - actuators_mass, module_index=0, rgba=(0.2, 0.2, 0.25, 1.0))
    ]
    for leg_name in LEG_NAMES:
        origin = _leg_origin_m(design, leg_name)
        side = 1.0 if leg_name.endswith("L") else -1.0
        for x_mm in (design.leg.actuator_spacing_mm / 2.0, -design.leg.actuator_spacing_mm / 2.0):
            width, length, height = catalog.ACTUATOR_SIZE_M
            shapes.append(Shape(
                kind="box", size_m=(length, width, height),
                position_m=(origin[0] + x_mm / 1000.0, origin[1] - side * width / 2.0,
                            origin[2]),
                mass_kg=catalog.ACTUATOR_MASS_KG, module_index=0, rgba=(0.1, 0.1, 0.1, 1.0),
            ))
    return _link(0, "body", shapes)


def _leg_origin_m(design: QuadrupedDesign, leg_name: str) -> Vec3:
    x = design.leg_x_m if leg_name.startswith("F") else -design.leg_x_m
    y = design.leg_y_m if leg_name.endswith("L") else -design.leg_y_m
    return (x, y, design.axis_z_m)


def _leg_links(
    leg: LegDesign, origin: Vec3, leg_name: str, first_link: int
) -> tuple[list[Link], list[Joint], Vec3]:
    """Front crank, front coupler, rear crank, rear coupler (+foot) and their joints."""
    zero = np.zeros(1)
    p7, p8 = crank_pins_mm(leg, zero, zero)
    knee, foot, _ = knee_and_foot_mm(leg, zero, zero)
    half = leg.actuator_spacing_mm / 2.0
    outward = 1.0 if leg_name.endswith("L") else -1.0

    def world(point_mm: np.ndarray | tuple[float, float], layer_m: float) -> Vec3:
        """A leg-plane point, ``layer_m`` outside the actuator faces."""
        x_mm, z_mm = (float(v) for v in np.asarray(point_mm, dtype=float).reshape(2))
        return (origin[0] + x_mm / 1000.0, origin[1] + outward * layer_m,
                origin[2] + z_mm / 1000.0)

    disk_layer = catalog.DISK_THICKNESS_M / 2.0
    stick_layer = catalog.DISK_THICKNESS_M + catalog.STICK_DIAMETER_M
    p0, p1 = world((half, 0.0), disk_layer), world((-half, 0.0), disk_layer)
    w7, w8 = world(p7[0], stick_layer), world(p8[0], stick_layer)
    w3, w6 = world(knee[0], stick_layer), world(foot[0], stick_layer)
    foot_shape = Shape(kind="sphere", size_m=(catalog.FOOT_RADIUS_M, 0.0, 0.0), position_m=w6,
                       mass_kg=catalog.FOOT_MASS_KG, module_index=0, rgba=(0.9, 0.5, 0.1, 1.0))
    knee_shape = Shape(kind="box", size_m=(catalog.CONNECTOR_SIZE_M,) * 3, position_m=w3,
                       mass_kg=catalog.CONNECTOR_MASS_KG, module_index=0,
                       rgba=(0.9, 0.9, 0.9, 1.0))
    links = [
        _link(first_link, f"{leg_name}.front_crank", [_disk(p0, leg.front_crank_mm)]),
        _link(first_link + 1, f"{leg_name}.front_coupler", [_stick(w7, w3)]),
        _link(first_link + 2, f"{leg_name}.rear_crank", [_disk(p1, leg.rear_crank_mm)]),
        _link(first_link + 3, f"{leg_name}.rear_coupler",
              [_stick(w8, w3), _stick(w3, w6), knee_shape, foot_shape]),
    ]
    joints = [
        _joint(f"{leg_name}.front", 0, first_link, p0, active=True),
        _joint(f"{leg_name}.front.pin", first_link, first_link + 1, w7, active=False),
        _joint(f"{leg_name}.rear", 0, first_link + 2, p1, active=True),
        _joint(f"{leg_name}.rear.pin", first_link + 2, first_link + 3, w8, active=False),
    ]
    return links, joints, w3


def _joint(name: str, parent: int, child: int, position_m: Vec3, *, active: bool) -> Joint:
    return Joint(
        index=0, name=name, kind="continuous", parent_link=parent, child_link=child,
        position_m=position_m, axis=(0.0, 1.0, 0.0), lower_rad=-math.pi, upper_rad=math.pi,
        max_torque_nm=catalog.ACTUATOR_STALL_TORQUE_NM if active else 0.0,
        max_speed_rad_s=catalog.ACTUATOR_MAX_SPEED_RAD_S if active else 0.0,
        module_index=0, active=active,
    )


def _disk(centre: Vec3, crank_mm: float) -> Shape:
    """The actuator's output disk (crank): the crank pin sits ``crank_mm`` off its centre."""
    radius = crank_mm / 1000.0 + catalog.DISK_RIM_M
    mass = catalog.DISK_DENSITY_KG_M3 * math.pi * radius**2 * catalog.DISK_THICKNESS_M
    half = math.sqrt(0.5)
    return Shape(
        kind="cylinder", size_m=(radius, catalog.DISK_THICKNESS_M, 0.0), position_m=centre,
        orientation_xyzw=(-half, 0.0, 0.0, half), mass_kg=mass, module_index=0,
        rgba=(0.3, 0.5, 0.9, 1.0),
    )


def _stick(start: Vec3, end: Vec3) -> Shape:
    """A GFRP stick (cylinder) from ``start`` to ``end`` in the x-z plane."""
    a, b = np.asarray(start), np.asarray(end)
    delta = b - a
    length = float(np.linalg.norm(delta))
    pitch = math.atan2(delta[0], delta[2])  # rotation about y taking +z onto the stick
    return Shape(
        kind="cylinder", size_m=(catalog.STICK_DIAMETER_M / 2.0, length, 0.0),
        position_m=tuple(float(v) for v in (a + b) / 2.0),  # type: ignore[arg-type]
        orientation_xyzw=(0.0, math.sin(pitch / 2.0), 0.0, math.cos(pitch / 2.0)),
        mass_kg=catalog.stick_mass_kg(length), module_index=0, rgba=(0.85, 0.85, 0.6, 1.0),
    )


def _link(index: int, name: str, shapes: list[Shape]) -> Link:
    """A rigid link with mass, centre of mass and principal inertia computed from its shapes."""
    masses = np.array([s.mass_kg for s in shapes])
    centres = np.array([s.position_m for s in shapes], dtype=float)
    mass = float(masses.sum())
    com = (masses[:, None] * centres).sum(axis=0) / mass
    tensor = np.zeros((3, 3))
    for shape, centre in zip(shapes, centres, strict=True):
        rot = quat_to_matrix(shape.orientation_xyzw)
        local = np.diag(_shape_inertia_diag(shape))
        offset = centre - com
        tensor += rot @ local @ rot.T + shape.mass_kg * (
            float(offset @ offset) * np.eye(3) - np.outer(offset, offset)
        )
    moments, axes = np.linalg.eigh(tensor)
    if np.linalg.det(axes) < 0:
        axes[:, 0] = -axes[:, 0]
    quat = Rotation.from_matrix(axes).as_quat()  # x, y, z, w
    return Link(
        index=index, name=name, shapes=tuple(shapes), mass_kg=mass,
        com_m=tuple(float(v) for v in com),  # type: ignore[arg-type]
        inertia_diag_kg_m2=tuple(float(max(v, 1e-9)) for v in moments),  # type: ignore[arg-type]
        inertia_orientation_xyzw=tuple(float(v) for v in quat),  # type: ignore[arg-type]
    )


def _shape_inertia_diag(shape: Shape) -> tuple[float, float, float]:
    m = shape.mass_kg
    if shape.kind == "box":
        x, y, z = shape.size_m
        return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)
    if shape.kind == "cylinder":
        r, h, _ = shape.size_m
        side = m * (3 * r * r + h * h) / 12
        return (side, side, m * r * r / 2)
    r = shape.size_m[0]
    return (0.4 * m * r * r,) * 3


def _references() -> tuple[object, ...]:
    from bodies.library import ReferenceBody  # here: bodies.library imports this module

    return (
        ReferenceBody(
            name="locokit-quadruped",
            family="locokit",
            description=(
                "LocoKit quadruped (paper 000 Fig. 2): 4 four-bar legs, 8 continuously "
                "rotating actuators in the body, 4 loop constraints"
            ),
            make_plan=quadruped_plan,
        ),
    )


def __getattr__(name: str) -> object:
    """``REFERENCES`` for :data:`bodies.library.REFERENCE_MODULES`, built on first use.

    It is computed lazily because ``bodies.library`` imports this module while it loads.
    """
    if name == "REFERENCES":
        return _references()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
