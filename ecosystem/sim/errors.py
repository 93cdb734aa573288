"""Error type of the simulation package."""

from __future__ import annotations

from genome.errors import TolError


class SimError(TolError):
    """Bad simulation input: settings out of range, or a body plan the simulator cannot build."""


__all__ = ["SimError"]
