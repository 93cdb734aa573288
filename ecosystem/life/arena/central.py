"""Central selection in the arena (paper 001, sec. 2.4).

The population coexists in the arena and is evaluated and selected centrally: every
``central.insertion_interval_s`` of simulated time one child is inserted. Its two parents are the
winners of two ``central.tournament_size``-tournaments among the *measured* residents (those with
a fitness, see :mod:`ecosystem.life.arena.resident`); it is made with the body family's crossover
and mutation and the brain's inheritance (:mod:`ecosystem.life.reproduction`) and placed at a
uniformly random position within ``central.placement_radius_m`` of the origin, away from the
others. When the arena is full (``arena.max_population``) the least fit adult (ties: the oldest)
dies first, as ``culled``. An insertion that cannot happen yet (fewer than one measured resident,
no free place, a miscarriage) is tried again at the next check tick (0.1 s later). The run ends one
insertion interval after the ``central.births``-th birth, so that the last child lives too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ecosystem.life.arena.ops import ArenaOps
from ecosystem.life.arena.resident import ADULT, Resident

CULLED = "culled"


@dataclass(kw_only=True)
class CentralSelection:
    """The scheme's own state (picklable)."""

    next_insertion_s: float
    last_birth_s: float = math.nan

    @classmethod
    def start(cls, interval_s: float) -> CentralSelection:
        return cls(next_insertion_s=interval_s)

    def finished(self, arena: ArenaOps) -> bool:
        c = arena.config.central
        return arena.births >= c.births and arena.time_s >= self.last_birth_s + (
            c.insertion_interval_s - 1e-9
        )

    def tick(self, arena: ArenaOps) -> None:
        c = arena.config.central
        if arena.births >= c.births or arena.time_s < self.next_insertion_s - 1e-9:
            return
        pool = [r for r in arena.residents.values() if r.measured]
        if not pool:
            return
        placement = arena.free_placement(arena.next_id, (0.0, 0.0), c.placement_radius_m)
        if placement is None:
            return
        conception = arena.conceive_by_tournament(pool, arena.new_id())
        if len(arena.residents) >= arena.config.arena.max_population:
            arena.kill(least_fit_adult(list(arena.residents.values())).id, CULLED)
        born = arena.give_birth(conception, placement, "birth")
        if isinstance(born, Resident):
            self.last_birth_s = arena.time_s
            self.next_insertion_s += c.insertion_interval_s


def least_fit_adult(residents: list[Resident]) -> Resident:
    """The adult with the lowest fitness (ties: the oldest); any resident if none is adult."""
    adults = [r for r in residents if r.phase == ADULT] or residents
    return min(adults, key=lambda r: (r.fitness, r.born_s, r.id))


__all__ = ["CULLED", "CentralSelection", "least_fit_adult"]
