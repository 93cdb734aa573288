"""The arena's random streams of one individual.

Stream ``k`` of individual ``id`` is ``default_rng(SeedSequence(seed, spawn_key=(id, k)))``
(:meth:`ecosystem.life.arena.engine.Arena.rng`). Its conception draws from the breeder's streams
of (generation 0, slot ``id``) instead (:class:`ecosystem.life.individual.Stream`).
"""

from __future__ import annotations

from enum import IntEnum


class ArenaStream(IntEnum):
    """The subsystems of one arena individual with their own random stream."""

    LEARNER = 2
    """Its infancy learner."""
    PLACEMENT = 3
    """Where it is born (:func:`ecosystem.life.arena.birth_placement.place`)."""
    LEARNER_START = 4
    """Where its learner starts when it needs a random start (e.g. a random CPPN)."""


__all__ = ["ArenaStream"]
