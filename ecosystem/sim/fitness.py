"""Fitness of an episode from its sampled base trajectory.

The default fitness is the speed of paper 001 (RoboGen/YaMoR experiments):
``R = 100 * sqrt(dx^2 + dy^2) / dt`` in cm/s, where ``dx``, ``dy`` are the planar displacement (m)
of the base between the start of the episode (after settling) and its end, and ``dt`` the
evaluation time (s). Fitness ``"walk"`` is paper 003's speed and stability
(:mod:`ecosystem.sim.walk_fitness`); its terms join the speed terms.

An invalid episode (:mod:`ecosystem.sim.validity`) gets fitness 0 and its reason.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import numpy as np

from ecosystem.sim.errors import SimError
from ecosystem.sim.validity import OK
from ecosystem.sim.walk_fitness import WalkSettings, walk_fitness, walk_terms


def speed_terms(base_positions_m: np.ndarray, duration_s: float) -> dict[str, float]:
    """Planar displacement terms between the first and last base position (paper 001)."""
    positions = np.asarray(base_positions_m, dtype=float).reshape(-1, 3)
    if len(positions) == 0:
        dx = dy = 0.0
    else:
        dx, dy = (float(v) for v in positions[-1, :2] - positions[0, :2])
    displacement = math.hypot(dx, dy)
    speed = 100.0 * displacement / duration_s if duration_s > 0.0 else 0.0
    return {
        "dx_m": dx,
        "dy_m": dy,
        "displacement_m": displacement,
        "speed_cm_s": speed,
        "duration_s": float(duration_s),
    }


def speed_fitness(terms: Mapping[str, float]) -> float:
    """Fitness "speed": the speed term, cm/s."""
    return float(terms["speed_cm_s"])


FITNESS_FUNCTIONS: dict[str, Callable[[Mapping[str, float]], float]] = {
    "speed": speed_fitness,
    "walk": walk_fitness,
}
"""Fitness name -> function of the terms (:func:`speed_terms`, and for ``"walk"``
:func:`~ecosystem.sim.walk_fitness.walk_terms`)."""
NEEDS_TILT = frozenset({"walk"})
"""Fitness functions that need the base's tilt at every control step."""


def check_fitness_name(name: str) -> None:
    if name not in FITNESS_FUNCTIONS:
        raise SimError(
            f"unknown fitness {name!r}; known: {', '.join(sorted(FITNESS_FUNCTIONS))}"
        )


def trajectory_fitness(
    name: str,
    base_positions_m: np.ndarray,
    duration_s: float,
    reason: str,
    *,
    tilts_rad: np.ndarray | None = None,
    heights_m: np.ndarray | None = None,
    walk: WalkSettings | None = None,
) -> tuple[float, dict[str, float]]:
    """(fitness, terms) of a trajectory; fitness is 0 unless ``reason`` is ``"ok"``.

    ``tilts_rad`` and ``heights_m`` (every control step) are read by the ``"walk"`` fitness.
    """
    check_fitness_name(name)
    terms = speed_terms(base_positions_m, duration_s)
    if name in NEEDS_TILT:
        tilts = np.zeros((0, 3)) if tilts_rad is None else tilts_rad
        heights = np.zeros(0) if heights_m is None else heights_m
        terms.update(walk_terms(tilts, heights, terms["dx_m"], duration_s, walk or WalkSettings()))
    fitness = FITNESS_FUNCTIONS[name](terms) if reason == OK else 0.0
    return fitness, terms


__all__ = [
    "FITNESS_FUNCTIONS",
    "NEEDS_TILT",
    "check_fitness_name",
    "speed_fitness",
    "speed_terms",
    "trajectory_fitness",
]
