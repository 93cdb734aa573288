"""Fitness ``walk`` of paper 003 (eqs. 3-5): forward speed and stability, 0 after a fall.

``fitness = 0`` if the robot fell, otherwise ``alpha * v / v_max + (1 - alpha) * stability``
with ``stability = -(beta * sigma_fb / sigma_fb_max + (1 - beta) * sigma_lr / sigma_lr_max)``:
``v`` is the forward speed (cm/s; displacement along the start heading, +x, over the evaluation
time), ``sigma_fb`` and ``sigma_lr`` the variances (rad^2) of the body's forward-back and
left-right tilt angles over the evaluation. The paper measured them with the inertial sensor in
the robot's back; here they are the base link's (pelvis's) tilt, read at every control step:
the body's up axis, turned into its own heading (yaw removed), gives
``fb = atan2(up_x, up_z)`` and ``lr = atan2(up_y, up_z)`` (:func:`bodies.rotations.tilt_angles`).

The robot has *fallen* when its tilt from the vertical exceeds ``fall_tilt_rad`` or its base
sinks below ``fall_height_fraction`` of its starting height at any control step.

Defaults (:class:`WalkSettings`): alpha 0.8 and beta 0.5 (paper sec. III.B); ``v_max_cm_s`` 30
(the speed the paper reached on PKU-HR3, its "expected maximal velocity"); the variance maxima
0.005 rad^2 (a tilt standard deviation of 4 degrees; the simulated biped's gaits that stay up
range from about 2e-4 to 3e-3 rad^2).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ecosystem.sim.errors import SimError


@dataclass(frozen=True, kw_only=True)
class WalkSettings:
    """Weights and normalizers of the walk fitness (module doc)."""

    alpha: float = 0.8
    beta: float = 0.5
    v_max_cm_s: float = 30.0
    sigma_fb_max_rad2: float = 0.005
    sigma_lr_max_rad2: float = 0.005
    fall_tilt_rad: float = 0.7
    fall_height_fraction: float = 0.6

    def __post_init__(self) -> None:
        for name in ("alpha", "beta", "fall_height_fraction"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise SimError(f"WalkSettings.{name} must be in [0, 1], got {getattr(self, name)}")
        for name in ("v_max_cm_s", "sigma_fb_max_rad2", "sigma_lr_max_rad2", "fall_tilt_rad"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise SimError(f"WalkSettings.{name} must be > 0, got {value}")


def has_fallen(
    tilts_rad: np.ndarray, heights_m: np.ndarray, start_height_m: float, settings: WalkSettings
) -> bool:
    """Whether any step of a tilt series (n >= 1, 3 as :func:`bodies.rotations.tilt_angles`;
    rad) and its base heights (n,; m) is a fall: tilted too far, or sunk below the fraction of
    ``start_height_m``.

    A fall stays a fall: whatever follows it, :func:`walk_fitness` is 0.
    """
    return (
        float(np.max(tilts_rad[:, 2])) > settings.fall_tilt_rad
        or float(np.min(heights_m)) < settings.fall_height_fraction * start_height_m
    )


def walk_terms(
    tilts_rad: np.ndarray,
    heights_m: np.ndarray,
    dx_m: float,
    duration_s: float,
    settings: WalkSettings,
) -> dict[str, float]:
    """The terms of the walk fitness from a tilt series (n, 3 as
    :func:`bodies.rotations.tilt_angles`; rad), the base heights (n,; m) at the same steps, the
    forward displacement (m) and the evaluation time (s)."""
    tilts = np.asarray(tilts_rad, dtype=float).reshape(-1, 3)
    heights = np.asarray(heights_m, dtype=float).reshape(-1)
    speed = 100.0 * dx_m / duration_s if duration_s > 0.0 else 0.0
    sigma_fb = float(np.var(tilts[:, 0])) if len(tilts) else 0.0
    sigma_lr = float(np.var(tilts[:, 1])) if len(tilts) else 0.0
    fell = bool(len(tilts)) and has_fallen(tilts, heights, float(heights[0]), settings)
    stability = -(settings.beta * sigma_fb / settings.sigma_fb_max_rad2
                  + (1.0 - settings.beta) * sigma_lr / settings.sigma_lr_max_rad2)
    return {
        "forward_speed_cm_s": speed,
        "sigma_fb_rad2": sigma_fb,
        "sigma_lr_rad2": sigma_lr,
        "stability": stability,
        "speed_score": settings.alpha * speed / settings.v_max_cm_s,
        "stability_score": (1.0 - settings.alpha) * stability,
        "fallen": 1.0 if fell else 0.0,
    }


def walk_fitness(terms: Mapping[str, float]) -> float:
    """0 after a fall, else ``speed_score + stability_score`` (eq. 5)."""
    if terms["fallen"]:
        return 0.0
    return float(terms["speed_score"] + terms["stability_score"])


__all__ = ["WalkSettings", "has_fallen", "walk_fitness", "walk_terms"]
