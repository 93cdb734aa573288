"""A fake arena for the population schemes: residents at given places, no physics."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ecosystem.experiment.arena_config import ArenaConfig
from ecosystem.life.arena.birth_placement import Placement
from ecosystem.life.arena.resident import ADULT, INFANT, Resident
from ecosystem.life.arena.streams import ArenaStream
from ecosystem.life.individual import Conception
from genome.genotype import Genotype
from tests.ecosystem.evolve_fakes import NOT_DEVELOPED, fake_body, fake_brain

GENOTYPE = Genotype(body=fake_body([0, 0, 0]), brain=fake_brain([0.0, 0.0, 0.0]))
"""The genotype of every fake resident."""


def resident(i: int, *, adult: bool = True, fitness: float = 1.0, born_s: float = 0.0,
             parents: tuple[int, ...] = ()) -> Resident:
    """A resident whose fitness is ``fitness`` (adult: one adult window at that speed)."""
    r = Resident(id=i, parents=parents, origin="initial", born_s=born_s, genotype=GENOTYPE,
                 plan=None, brain=None, born_candidate=None, descriptors={})
    r.phase = ADULT if adult else INFANT
    if adult:
        r.adult_windows.append(fitness)
    return r


@dataclass
class FakeArena:
    """Implements ecosystem.life.arena.ops.ArenaOps over plain dicts."""

    config: ArenaConfig
    time_s: float = 0.0
    residents: dict[int, Resident] = field(default_factory=dict)
    places: dict[int, tuple[float, float]] = field(default_factory=dict)
    births: int = 0
    next_id: int = 100
    events: list[tuple[str, int | None, tuple[int, ...], dict[str, Any]]] = field(
        default_factory=list)
    killed: list[tuple[int, str]] = field(default_factory=list)
    miscarry: bool = False
    tournament_pools: list[list[int]] = field(default_factory=list)
    free: bool = True

    def add(self, r: Resident, x: float, y: float) -> None:
        self.residents[r.id] = r
        self.places[r.id] = (x, y)

    def positions_xy(self, ids: Sequence[int]) -> np.ndarray:
        return np.array([self.places[i] for i in ids], dtype=float).reshape(-1, 2)

    def new_id(self) -> int:
        self.next_id += 1
        return self.next_id - 1

    def rng(self, individual_id: int, stream: ArenaStream) -> np.random.Generator:
        return np.random.default_rng((individual_id, int(stream)))

    def _conception(self, i: int, parents: tuple[int, ...]) -> Conception:
        genotype = Genotype(body=fake_body([0]), brain=fake_brain([0.0]))
        return Conception(id=i, generation=0, slot=i, parents=parents, born_at=0.0,
                          genotype=genotype, development=NOT_DEVELOPED)

    def conceive_random(self, individual_id: int) -> Conception:
        return self._conception(individual_id, ())

    def conceive_by_tournament(self, pool: Sequence[Resident], individual_id: int) -> Conception:
        self.tournament_pools.append(sorted(r.id for r in pool))
        best = sorted(pool, key=lambda r: -r.fitness)[:2]
        return self._conception(individual_id, tuple(r.id for r in best))

    def conceive_from(self, a: Resident, b: Resident, individual_id: int) -> Conception:
        return self._conception(individual_id, (a.id, b.id))

    def free_placement(self, individual_id: int, centre_xy: tuple[float, float],
                       radius_m: float) -> Placement | None:
        if not self.free:
            return None
        return Placement(x_m=centre_xy[0], y_m=centre_xy[1], yaw_rad=0.0)

    def give_birth(self, conception: Conception, placement: Placement,
                   origin: str) -> Resident | str:
        if self.miscarry:
            self.emit("miscarriage", conception.id, conception.parents, reason="develop")
            return "develop"
        child = resident(conception.id, adult=False, born_s=self.time_s,
                         parents=conception.parents)
        child.origin = origin
        self.add(child, placement.x_m, placement.y_m)
        if origin != "initial":
            self.births += 1
        self.emit("birth", child.id, conception.parents, origin=origin)
        return child

    def kill(self, resident_id: int, cause: str) -> None:
        del self.residents[resident_id]
        del self.places[resident_id]
        self.killed.append((resident_id, cause))
        self.emit("death", resident_id, (), cause=cause)

    def emit(self, kind: str, subject: int | None, others: tuple[int, ...] = (),
             **detail: Any) -> None:
        self.events.append((kind, subject, tuple(others), detail))

    def kinds(self) -> list[str]:
        return [kind for kind, *_ in self.events]


NEVER = -math.inf
