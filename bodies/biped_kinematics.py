"""Kinematics of the biped's leg (:mod:`bodies.biped`): its analytic inverse kinematics and the
leg's own forward kinematics (the whole plan's are :mod:`bodies.kinematics`).

Leg IK. The hip's three axes (yaw z, roll x, pitch y) meet in the hip point, the ankle's two
(pitch y, roll x) in the ankle point, so the leg solves in closed form for an ankle position
``d`` relative to the hip (pelvis frame, m) and a foot yaw ``psi`` with the sole parallel to
the pelvis: the hip yaw is ``psi``; in the un-yawed frame the hip roll ``atan2(d_y, -d_z)``
turns the leg plane onto the ankle; in that plane the knee is the triangle's angle
``acos((D^2 - L1^2 - L2^2) / (2 L1 L2))`` (``D = |d|``, thigh ``L1``, shank ``L2``; the knee
bends forward, positive), the hip pitch ``atan2(-d_x, h) - atan2(L2 sin q_k, L1 + L2 cos q_k)``
(``h`` the distance in the rolled plane); the ankle undoes both so the sole stays flat:
``ankle_pitch = -(hip_pitch + knee)``, ``ankle_roll = -hip_roll``. Positive rotations follow the
right hand about the plan's axes (+x roll, +y pitch, +z yaw), as PyBullet turns the joints.
An out-of-reach ankle is pulled back along ``d`` to ``reach_fraction`` of the straight leg.

The IK is tested against the plan's forward kinematics (:mod:`bodies.kinematics`), so against
the body PyBullet builds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bodies.biped import DEFAULT_DESIGN, BipedDesign
from bodies.rotations import axis_angle_matrix


@dataclass(frozen=True, kw_only=True)
class LegGeometry:
    """Thigh and shank lengths (m) of a leg, and how far it may stretch (fraction of both)."""

    thigh_m: float
    shank_m: float
    reach_fraction: float = 0.995

    @classmethod
    def of(cls, design: BipedDesign = DEFAULT_DESIGN) -> LegGeometry:
        return cls(thigh_m=design.thigh_m, shank_m=design.shank_m)

    @property
    def reach_m(self) -> float:
        return self.reach_fraction * (self.thigh_m + self.shank_m)


def leg_ik(leg: LegGeometry, ankle_from_hip_m: np.ndarray, yaw_rad: float = 0.0) -> np.ndarray:
    """The six leg angles (rad; hip yaw, roll, pitch, knee, ankle pitch, roll) that put the ankle
    at ``ankle_from_hip_m`` (pelvis frame) with the sole flat and turned by ``yaw_rad``."""
    d = np.asarray(ankle_from_hip_m, dtype=float)
    if yaw_rad:
        d = axis_angle_matrix(np.array([0.0, 0.0, 1.0]), -yaw_rad) @ d
    length = float(np.linalg.norm(d))
    if length > leg.reach_m:
        d = d * (leg.reach_m / length)
        length = leg.reach_m
    roll = math.atan2(d[1], -d[2])
    h = math.hypot(d[1], d[2])
    l1, l2 = leg.thigh_m, leg.shank_m
    cos_knee = (length * length - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    knee = math.acos(max(-1.0, min(1.0, cos_knee)))
    pitch = math.atan2(-d[0], h) - math.atan2(l2 * math.sin(knee), l1 + l2 * math.cos(knee))
    return np.array([yaw_rad, roll, pitch, knee, -(pitch + knee), -roll])


def leg_fk(leg: LegGeometry, angles_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ankle position relative to the hip, foot rotation) of six leg angles (pelvis frame)."""
    yaw, roll, pitch, knee, ankle_pitch, ankle_roll = (float(a) for a in angles_rad)
    ex, ey, ez = np.eye(3)
    hip = axis_angle_matrix(ez, yaw) @ axis_angle_matrix(ex, roll) @ axis_angle_matrix(ey, pitch)
    shank = hip @ axis_angle_matrix(ey, knee)
    ankle = hip @ np.array([0.0, 0.0, -leg.thigh_m]) + shank @ np.array([0.0, 0.0, -leg.shank_m])
    foot = shank @ axis_angle_matrix(ey, ankle_pitch) @ axis_angle_matrix(ex, ankle_roll)
    return ankle, foot


__all__ = ["LegGeometry", "leg_fk", "leg_ik"]
