"""The rows of an arena run's database (:mod:`ecosystem.experiment.arena_store`), as values."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True, kw_only=True)
class ArenaIndividual:
    """One robot's record. Times are simulated seconds since the run began; ``died_s`` and
    ``cause`` are None while it lives. ``fitness`` is its current fitness (cm/s; see
    :mod:`ecosystem.life.arena`); ``infancy_fitness`` the best window of its infancy."""

    id: int
    parents: tuple[int, ...]
    origin: str
    born_s: float
    died_s: float | None
    cause: str | None
    body_genome: str
    brain_genome: str
    learned_brain: str
    fitness: float
    infancy_fitness: float
    windows: int
    curve: tuple[float, ...]
    descriptors: dict[str, float]


@dataclass(frozen=True, kw_only=True)
class ArenaEvent:
    """Something that happened at ``time_s``: ``kind`` is one of :data:`EVENT_KINDS`;
    ``subject`` the robot it happened to (the child for a birth), ``others`` the robots
    involved (the parents of a birth or mating)."""

    seq: int
    time_s: float
    kind: str
    subject: int | None
    others: tuple[int, ...]
    detail: dict[str, Any]


EVENT_KINDS = ("birth", "mature", "mating", "miscarriage", "death", "reseed")


@dataclass(frozen=True, kw_only=True)
class CensusRow:
    """The population at ``time_s``: size, adults, births and deaths so far, fitness of the
    adults (cm/s; NaN without adults)."""

    time_s: float
    population: int
    adults: int
    births: int
    deaths: int
    median_fitness: float
    best_fitness: float


@dataclass(frozen=True, kw_only=True)
class ArenaCheckpointRow:
    """The pickled arena ``state`` at simulated time ``time_s`` (s), with the sequence number
    its next event gets."""

    time_s: float
    next_seq: int
    state: bytes


__all__ = ["EVENT_KINDS", "ArenaCheckpointRow", "ArenaEvent", "ArenaIndividual", "CensusRow"]
