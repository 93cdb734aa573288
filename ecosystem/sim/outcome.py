"""What one episode returns: :class:`Outcome` (fitness, reason, sampled trajectory)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ecosystem.sim.validity import OK


@dataclass(frozen=True, kw_only=True, eq=False)
class Outcome:
    """What happened in one episode (arrays sampled at ``sample_hz``; see
    :mod:`ecosystem.sim.episode`).

    ``fitness`` is 0 unless ``reason == "ok"``. ``terms`` holds at least ``displacement_m``,
    ``speed_cm_s``, ``dx_m``, ``dy_m`` and ``duration_s``. ``joint_names`` name the columns of
    the joint arrays (active joints, brain order). ``wall_s`` is wall-clock time (s).
    """

    fitness: float
    terms: dict[str, float]
    reason: str
    seconds_simulated: float
    times_s: np.ndarray
    base_positions_m: np.ndarray
    base_orientations_xyzw: np.ndarray
    joint_angles_rad: np.ndarray
    joint_targets_rad: np.ndarray
    wall_s: float
    joint_names: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        return self.reason == OK

    def summary(self) -> dict[str, Any]:
        """JSON-able digest without arrays: fitness, reason, terms, start/end position, timing."""
        start = self.base_positions_m[0].tolist() if len(self.base_positions_m) else []
        end = self.base_positions_m[-1].tolist() if len(self.base_positions_m) else []
        return {
            "fitness": float(self.fitness),
            "reason": self.reason,
            "seconds_simulated": float(self.seconds_simulated),
            "terms": {name: float(value) for name, value in self.terms.items()},
            "start_position_m": start,
            "end_position_m": end,
            "samples": len(self.times_s),
            "wall_s": float(self.wall_s),
        }


__all__ = ["Outcome"]
