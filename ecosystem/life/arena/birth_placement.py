"""Where a robot is born in the arena: uniformly within a disc, away from the others, inside the
walls.

A position is drawn uniformly over the disc of ``radius_m`` around ``centre_xy`` (radius
``r * sqrt(u)``, so the density is uniform over the area), and redrawn (up to
:data:`PLACEMENT_ATTEMPTS` times) while it is closer than ``clearance_m`` to another robot's base
or closer than ``margin_m`` to a wall. The heading is uniform in [0, 2 pi).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

PLACEMENT_ATTEMPTS = 100


@dataclass(frozen=True, kw_only=True)
class Placement:
    """A planar position (m) and heading (rad)."""

    x_m: float
    y_m: float
    yaw_rad: float


def point_in_disc(
    rng: np.random.Generator, centre_xy: tuple[float, float], radius_m: float
) -> tuple[float, float]:
    """A point uniformly distributed over the disc."""
    r = radius_m * math.sqrt(float(rng.random()))
    angle = 2.0 * math.pi * float(rng.random())
    return centre_xy[0] + r * math.cos(angle), centre_xy[1] + r * math.sin(angle)


def place(
    rng: np.random.Generator,
    *,
    centre_xy: tuple[float, float],
    radius_m: float,
    occupied_xy: np.ndarray,
    clearance_m: float,
    half_size_m: float,
    margin_m: float = 0.4,
) -> Placement | None:
    """A free placement in the disc, or None when none was found in
    :data:`PLACEMENT_ATTEMPTS` draws (see the module doc)."""
    occupied = np.asarray(occupied_xy, dtype=float).reshape(-1, 2)
    limit = half_size_m - margin_m
    for _ in range(PLACEMENT_ATTEMPTS):
        x, y = point_in_disc(rng, centre_xy, radius_m)
        yaw = 2.0 * math.pi * float(rng.random())
        if abs(x) > limit or abs(y) > limit:
            continue
        if len(occupied) and float(np.min(np.hypot(*(occupied - (x, y)).T))) < clearance_m:
            continue
        return Placement(x_m=x, y_m=y, yaw_rad=yaw)
    return None


__all__ = ["PLACEMENT_ATTEMPTS", "Placement", "place", "point_in_disc"]
