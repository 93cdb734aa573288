"""Walking engine of paper 003 (sec. III.A) for the biped of :mod:`bodies.biped`.

A trajectory-based engine: each step is divided into ``n_step_ph`` sub-actions; the centre of
mass (CoM) follows a linear inverted pendulum (LIPM) at height ``h_COM``; the swing foot follows
an up-down and fore-aft trajectory that rises to ``h_foot``; the feet stand ``w_feet`` apart; the
leg's analytic inverse kinematics (:mod:`bodies.biped_kinematics`) turns the pelvis and foot
positions into joint targets, held constant through each sub-action.

Parameter vector (the paper's four factors, in this order, with its ranges of Table I, which
suit this body):

====  ============  ===============  ======================================================
 i    name          range            meaning
====  ============  ===============  ======================================================
 0    ``n_step_ph`` [20, 100]        sub-actions per step (rounded to an integer); a step
                                     lasts ``n_step_ph * sub_action_s`` (default 1/60 s,
                                     one control period: 0.33 to 1.67 s per step)
 1    ``h_COM``     [0.27, 0.32] m   CoM height (standing straight it is 0.33 m)
 2    ``h_foot``    [0.02, 0.06] m   highest lift of the swing foot's sole
 3    ``w_feet``    [0.02, 0.08] m   gap between the feet's inner edges (feet 6 cm wide;
                                     0.02 m puts each foot under its hip)
====  ============  ===============  ======================================================

The paper's hand-tuned pattern (Table II) is :data:`HAND_TUNED` (58, 0.285, 0.032, 0.038), the
default vector; its learned one :data:`PAPER_LEARNED` (65, 0.320, 0.027, 0.066).

Trajectories (x forward, y left; ``T`` the step time, ``phi`` in [0, 1) its phase,
``Tc = sqrt(h_COM / g)``). Both feet start under the hips; the right foot swings first.
Footholds advance by ``step_length_m`` per step (ramped up over the first ``start_steps``
steps). During step ``k`` the support foot stays at foothold ``F_k`` and the swing foot goes
from ``F_{k-1}`` to ``F_{k+1}``:

* CoM forward: from the middle of ``F_{k-1}, F_k`` to that of ``F_k, F_{k+1}`` along the LIPM
  solution ``mid + half * sinh((phi - 1/2) T / Tc) / sinh(T / (2 Tc))``;
* CoM sideways: the LIPM over the support foot at ``y_s``,
  ``y_s * (1 - cosh((phi - 1/2) T / Tc) / cosh(T / (2 Tc)))`` (0 at the step's ends, velocity
  continuous from step to step), scaled by ``sway_gain`` (full from the first step: the body
  must be over the support foot before the other one lifts);
* swing foot: still during the double support (a fraction ``double_support`` of the step, split
  between its start and end); in between, with ``s`` going 0 to 1, it moves along a cycloid
  ``s - sin(2 pi s) / (2 pi)`` forward and sideways and rises ``h_foot (1 - cos 2 pi s) / 2``.

The pelvis is kept level and at the hip height whose standing pose (feet under the hips) puts
the body's CoM at ``h_COM`` (computed from the plan's masses); it moves with the CoM. Before the
first step the engine crouches from the development pose (legs straight) to that height over
``crouch_s``. Joint targets: six per leg (IK) and 0 for the torso joint.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from bodies.biped import FAMILY, LEG_JOINTS, SIDES
from bodies.biped_kinematics import LegGeometry, leg_ik
from bodies.kinematics import centre_of_mass_in_pose
from bodies.plan import BodyPlan
from brains.base import BrainError, Sensors, check_parameters
from brains.direct import DirectBrain
from brains.topology import ParameterLayout

NAME = "walking-engine"
GRAVITY_M_S2 = 9.81
FACTORS: tuple[str, ...] = ("n_step_ph", "h_COM", "h_foot", "w_feet")
"""The paper's four factors, in parameter-vector order."""
FACTOR_RANGES: dict[str, tuple[float, float]] = {
    "n_step_ph": (20.0, 100.0),
    "h_COM": (0.27, 0.32),
    "h_foot": (0.02, 0.06),
    "w_feet": (0.02, 0.08),
}
"""Ranges of the factors (paper 003 Table I; units: sub-actions, m, m, m)."""
HAND_TUNED: tuple[float, ...] = (58.0, 0.285, 0.032, 0.038)
"""The paper's hand-tuned pattern (Table II), the engine's default."""
PAPER_LEARNED: tuple[float, ...] = (65.0, 0.320, 0.027, 0.066)
"""The pattern the paper learned on PKU-HR3 (Table II), for comparison."""


@dataclass(frozen=True, kw_only=True)
class Pattern:
    """One walking pattern: the four factors (units as in :data:`FACTOR_RANGES`)."""

    n_step_ph: int
    h_com_m: float
    h_foot_m: float
    w_feet_m: float

    @classmethod
    def from_vector(cls, vector: np.ndarray) -> Pattern:
        n, h_com, h_foot, w_feet = (float(v) for v in vector)
        return cls(n_step_ph=round(n), h_com_m=h_com, h_foot_m=h_foot, w_feet_m=w_feet)


@dataclass(frozen=True, kw_only=True)
class BipedGeometry:
    """What the engine reads off the biped plan (m): leg lengths, hip and ankle places, foot
    width, and the CoM height of the standing pose as a function of the hip height."""

    leg: LegGeometry
    hip_half_spacing_m: float
    ankle_height_m: float
    straight_hip_m: float
    foot_width_m: float
    hip_heights_m: np.ndarray = field(repr=False)
    com_heights_m: np.ndarray = field(repr=False)

    @classmethod
    def of(cls, plan: BodyPlan) -> BipedGeometry:
        joints = {j.name: j for j in plan.joints}
        names = tuple(j.name for j in plan.active_joints)
        expected = (*tuple(f"{s}.{j}" for s in SIDES for j in LEG_JOINTS), "torso_yaw")
        if plan.family != FAMILY or names != expected:
            raise BrainError(
                f"brain {NAME!r} drives the biped (tol body biped), not body {plan.name!r}"
            )
        hip = np.asarray(joints["L.hip_pitch"].position_m)
        knee = np.asarray(joints["L.knee"].position_m)
        ankle = np.asarray(joints["L.ankle_pitch"].position_m)
        leg = LegGeometry(thigh_m=float(hip[2] - knee[2]), shank_m=float(knee[2] - ankle[2]))
        foot = next(link for link in plan.links if link.name == "L.foot").shapes[0]
        heights = np.linspace(ankle[2] + 0.55 * (leg.thigh_m + leg.shank_m),
                              ankle[2] + leg.reach_m, 40)
        coms = np.array([_standing_com_z(plan, leg, float(hip[2]), h, float(ankle[2]))
                         for h in heights])
        return cls(leg=leg, hip_half_spacing_m=float(hip[1]), ankle_height_m=float(ankle[2]),
                   straight_hip_m=float(hip[2]), foot_width_m=float(foot.size_m[1]),
                   hip_heights_m=heights, com_heights_m=coms)

    def hip_height_for(self, com_height_m: float) -> float:
        """The hip height (m) whose standing pose has its CoM at ``com_height_m``."""
        return float(np.interp(com_height_m, self.com_heights_m, self.hip_heights_m))


def _standing_com_z(plan: BodyPlan, leg: LegGeometry, straight_hip_m: float, hip_m: float,
                    ankle_m: float) -> float:
    """CoM height with the hips at ``hip_m`` and both feet flat under them."""
    angles = leg_ik(leg, np.array([0.0, 0.0, ankle_m - hip_m]))
    pose = np.concatenate([angles, angles, [0.0]])
    return float(centre_of_mass_in_pose(plan, pose)[2] - (straight_hip_m - hip_m))


@dataclass(frozen=True, kw_only=True)
class WalkingEngineSpec(DirectBrain):
    """The walking engine for the biped (module doc); options are the fixed gait settings.

    * ``step_length_m``: how far each foothold lies ahead of the previous one (0.08 m);
    * ``sub_action_s``: duration of one sub-action (1/60 s); a step lasts ``n_step_ph`` of them;
    * ``double_support``: fraction of a step with both feet down (0.2);
    * ``sway_gain``: scale of the LIPM's sideways CoM motion (1 = the pendulum over the foot);
    * ``crouch_s``: time to crouch from the straight development pose before walking (0.6 s);
    * ``start_steps``: steps over which the step length ramps up from zero (2).
    """

    plan: BodyPlan
    step_length_m: float = 0.08
    sub_action_s: float = 1.0 / 60.0
    double_support: float = 0.2
    sway_gain: float = 1.0
    crouch_s: float = 0.6
    start_steps: int = 2
    brain_name: str = NAME

    def __post_init__(self) -> None:
        checks = {
            "step_length_m": 0.0 <= self.step_length_m <= 0.2,
            "sub_action_s": 0.001 <= self.sub_action_s <= 0.1,
            "double_support": 0.0 <= self.double_support < 1.0,
            "sway_gain": 0.0 <= self.sway_gain <= 2.0,
            "crouch_s": 0.0 <= self.crouch_s <= 5.0,
            "start_steps": 0 <= self.start_steps <= 20,
        }
        for option, ok in checks.items():
            if not ok:
                raise BrainError(f"{NAME}: option {option} = {getattr(self, option)!r} is "
                                 "out of range")
        _ = self.geometry  # refuse a body that is not the biped now

    @cached_property
    def geometry(self) -> BipedGeometry:
        return BipedGeometry.of(self.plan)

    @cached_property
    def layout(self) -> ParameterLayout:
        return ParameterLayout.from_entries(
            (name, *FACTOR_RANGES[name], default)
            for name, default in zip(FACTORS, HAND_TUNED, strict=True)
        )

    def initial_parameters(self, rng: np.random.Generator | None = None) -> np.ndarray:
        """The hand-tuned pattern; with ``rng``, a pattern drawn uniformly in the ranges."""
        if rng is None:
            return self.layout.default_vector()
        low, high = self.layout.bounds()
        return rng.uniform(low, high)

    def controller(self, parameters: np.ndarray) -> WalkingEngineController:
        vector = check_parameters(self, parameters)
        low, high = self.layout.bounds()
        return WalkingEngineController(
            Pattern.from_vector(np.clip(vector, low, high)), self, self.geometry
        )


class WalkingEngineController:
    """One episode of the walking engine: a clock and the step plan (module doc)."""

    def __init__(self, pattern: Pattern, spec: WalkingEngineSpec, geometry: BipedGeometry):
        self.pattern, self._spec, self._geometry = pattern, spec, geometry
        self.step_s = pattern.n_step_ph * spec.sub_action_s
        self._tc_s = math.sqrt(pattern.h_com_m / GRAVITY_M_S2)
        self._hip_m = geometry.hip_height_for(pattern.h_com_m)
        self._half_width_m = (pattern.w_feet_m + geometry.foot_width_m) / 2.0
        self._ratio = self.step_s / (2.0 * self._tc_s)
        self._sinh_ratio, self._cosh_ratio = math.sinh(self._ratio), math.cosh(self._ratio)
        self._footholds = [0.0]
        """Forward foothold positions (m) of steps 0, 1, ... computed so far."""
        self.time_s = 0.0

    def control(self, dt_s: float, sensors: Sensors) -> np.ndarray:
        """Advance by ``dt_s`` and return the 13 joint targets (rad) of the current sub-action."""
        self.time_s += dt_s
        sub = self._spec.sub_action_s
        held_s = math.floor(self.time_s / sub + 1e-9) * sub
        return self.targets(self.stance(held_s))

    def targets(self, plan: StancePlan) -> np.ndarray:
        """The joint targets (rad; six per leg by IK, then the torso's 0) of a stance plan."""
        g = self._geometry
        out = np.zeros(2 * len(LEG_JOINTS) + 1)
        for i, sign in enumerate((1.0, -1.0)):
            hip = plan.pelvis_m + np.array([0.0, sign * g.hip_half_spacing_m, 0.0])
            out[6 * i: 6 * i + 6] = leg_ik(g.leg, plan.feet_m[i] - hip)
        return out

    def stance(self, t_s: float) -> StancePlan:
        """Pelvis (hip-level centre) and both ankle points (m, walk frame) at time ``t_s``."""
        spec, g = self._spec, self._geometry
        half_hip = g.hip_half_spacing_m
        ankle_z = g.ankle_height_m
        if t_s < spec.crouch_s:
            blend = 0.5 - 0.5 * math.cos(math.pi * t_s / spec.crouch_s)
            start = ankle_z + g.leg.reach_m
            pelvis = np.array([0.0, 0.0, start + (self._hip_m - start) * blend])
            feet = np.array([[0.0, half_hip, ankle_z], [0.0, -half_hip, ankle_z]])
            return StancePlan(pelvis_m=pelvis, feet_m=feet, step=-1, support=-1)
        walk_s = t_s - spec.crouch_s
        k = int(walk_s // self.step_s)
        phi = walk_s / self.step_s - k
        return self._step_plan(k, phi)

    def _step_plan(self, k: int, phi: float) -> StancePlan:
        spec, g = self._spec, self._geometry
        support = 0 if k % 2 == 0 else 1  # 0 left, 1 right; the right foot swings first
        sign = 1.0 if support == 0 else -1.0
        before, at, after = self._foothold(k - 1), self._foothold(k), self._foothold(k + 1)
        ratio = self._ratio
        shape = math.sinh((phi - 0.5) * 2.0 * ratio) / self._sinh_ratio
        com_x = (before + 2.0 * at + after) / 4.0 + (after - before) / 4.0 * shape
        support_y = sign * self._foot_y(support, k)
        sway = 1.0 - math.cosh((phi - 0.5) * 2.0 * ratio) / self._cosh_ratio
        com_y = spec.sway_gain * support_y * sway
        swing = 1 - support
        s = min(1.0, max(0.0, (phi - spec.double_support / 2.0) / (1.0 - spec.double_support)))
        progress = s - math.sin(2.0 * math.pi * s) / (2.0 * math.pi)
        lift = self.pattern.h_foot_m * (1.0 - math.cos(2.0 * math.pi * s)) / 2.0
        swing_y0, swing_y1 = -sign * self._foot_y(swing, k - 1), -sign * self._foot_y(swing, k + 1)
        feet = np.zeros((2, 3))
        feet[support] = (at, support_y, g.ankle_height_m)
        feet[swing] = (before + (after - before) * progress,
                       swing_y0 + (swing_y1 - swing_y0) * progress, g.ankle_height_m + lift)
        return StancePlan(pelvis_m=np.array([com_x, com_y, self._hip_m]), feet_m=feet, step=k,
                          support=support)

    def _foothold(self, k: int) -> float:
        """Forward position (m) of the foothold placed at the end of step ``k - 1``."""
        spec, holds = self._spec, self._footholds
        while len(holds) <= k:  # each one the previous plus this step's length, as summed
            holds.append(holds[-1] + spec.step_length_m
                         * min(1.0, len(holds) / (spec.start_steps + 1)))
        return holds[max(k, 0)]

    def _foot_y(self, side: int, k: int) -> float:
        """|y| of foot ``side`` (0 left, 1 right) during step ``k``: under its hip up to its
        first swing (step 0 for the right foot, step 1 for the left), then at the pattern's
        width."""
        first_swing = 0 if side == 1 else 1
        return self._geometry.hip_half_spacing_m if k <= first_swing else self._half_width_m


@dataclass(frozen=True, kw_only=True)
class StancePlan:
    """Where the engine wants the pelvis (hip-level centre) and the two ankle points (left,
    right), in the walk frame (m; x forward from the start, y left, z up); ``step`` is the step
    index (-1 while crouching) and ``support`` the support foot (0 left, 1 right, -1 both)."""

    pelvis_m: np.ndarray
    feet_m: np.ndarray
    step: int
    support: int


__all__ = [
    "FACTORS",
    "FACTOR_RANGES",
    "HAND_TUNED",
    "NAME",
    "PAPER_LEARNED",
    "Pattern",
    "StancePlan",
    "WalkingEngineController",
    "WalkingEngineSpec",
]
