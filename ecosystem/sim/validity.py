"""The validity rules of a robot in a world: when the physics left the plausible.

A robot is *invalid* when there is a NaN anywhere (``"nan"``: its joints, its base, the targets
its controller asked for), its base moved faster than a robot of its kind can or flew high
(``"flung"``), or a joint spun faster than any servo can (``"exploding"``, typically from
interpenetrating links). In the arena a robot that lay upside down too long is ``"tipped"``. A
lone episode that turns invalid ends with the reason and fitness 0; the arena reports the robot
and goes on without it.

The rules run on Python floats (they run for every robot at every control step) and are written
with ``not (x <= limit)`` where a NaN must fail.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

OK = "ok"
NAN = "nan"
FLUNG = "flung"
EXPLODING = "exploding"
TIPPED = "tipped"
"""Reason of an arena robot whose base lay upside down for ``ArenaSettings.tipped_s``."""


@dataclass(frozen=True, kw_only=True)
class ValidityRules:
    """The limits of a valid robot.

    * ``max_joint_speed_rad_s``: the fastest joint speed allowed (servos top out near 6-10 rad/s).
    * ``max_base_travel_m``: the longest base travel between two base checks (m).
    * ``max_base_height_m``: the highest base centre of mass (m).
    """

    max_joint_speed_rad_s: float
    max_base_travel_m: float
    max_base_height_m: float

    def joints(self, angles_rad: Sequence[float], velocities_rad_s: Sequence[float]) -> str:
        """``"ok"`` or why a robot's joint angles and velocities (every joint it has) are
        invalid."""
        if not math.isfinite(sum(angles_rad) + sum(velocities_rad_s)):
            return NAN
        if velocities_rad_s and not max(map(abs, velocities_rad_s)) <= self.max_joint_speed_rad_s:
            return EXPLODING
        return OK

    def base(
        self, position_m: Sequence[float], checked_position_m: Sequence[float]
    ) -> str:
        """``"ok"`` or why a base at ``position_m`` (centre of mass), which was at
        ``checked_position_m`` at the previous check, is invalid."""
        x, y, z = position_m
        last_x, last_y, last_z = checked_position_m
        travel = math.hypot(x - last_x, y - last_y, z - last_z)
        if travel <= self.max_base_travel_m and z <= self.max_base_height_m:
            return OK
        return NAN if not (math.isfinite(travel) and math.isfinite(z)) else FLUNG

    @staticmethod
    def targets(targets_rad: Sequence[float]) -> str:
        """``"ok"`` or ``"nan"`` for the joint targets a controller asked for."""
        return OK if math.isfinite(sum(targets_rad)) else NAN


__all__ = ["EXPLODING", "FLUNG", "NAN", "OK", "TIPPED", "ValidityRules"]
