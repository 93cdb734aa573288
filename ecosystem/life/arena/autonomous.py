"""Autonomous reproduction in the arena (paper 001, sec. 2.2: "sustainable populations of evolving
organisms that are born, learn and procreate autonomously"; movement promotes fecundity).

At every check tick (10 Hz):

1. **Death by age**: a resident older than ``autonomous.max_age_s`` dies (``age``).
2. **Mating**: adults (infancy done) not in their cool-down (``autonomous.cooldown_s`` since their
   last mating) whose bases are within ``autonomous.mating_distance_m`` of each other mate. Pairs
   are taken closest first (ties by ids); a robot mates at most once per tick. A mating is
   logged; both parents start their cool-down. Its child is conceived with the body family's
   crossover and mutation and the brain's inheritance (:mod:`ecosystem.life.reproduction`) and
   born in the *birth clinic*: around a fixed point (``clinic = "fixed"``) or around the parents'
   midpoint (``"parents"``), uniformly within ``autonomous.clinic_radius_m``, away from the
   others. No child is born when the arena is full (``arena.max_population``: an infertile
   mating) or has no free place; a child whose body does not develop (or has no brain) is a
   miscarriage. All three are logged with the mating.
3. **Reseeding**: when fewer than ``autonomous.min_population`` robots live, random robots are
   born anywhere on the floor until there are that many again (logged as ``reseed``).

The run ends after ``autonomous.duration_s`` of simulated time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ecosystem.life.arena.birth_placement import Placement
from ecosystem.life.arena.ops import ArenaOps
from ecosystem.life.arena.resident import ADULT, Resident

AGE = "age"


@dataclass(kw_only=True)
class AutonomousReproduction:
    """The scheme's own state (picklable): matings and reseeded robots so far."""

    matings: int = 0
    reseeded: int = 0

    def finished(self, arena: ArenaOps) -> bool:
        return arena.time_s >= arena.config.autonomous.duration_s - 1e-9

    def tick(self, arena: ArenaOps) -> None:
        self._deaths_by_age(arena)
        self._matings(arena)
        self._reseed(arena)

    def _deaths_by_age(self, arena: ArenaOps) -> None:
        limit = arena.config.autonomous.max_age_s
        for resident in list(arena.residents.values()):
            if resident.age_s(arena.time_s) >= limit - 1e-9:
                arena.kill(resident.id, AGE)

    def _matings(self, arena: ArenaOps) -> None:
        for a, b in mating_pairs(arena):
            self.matings += 1
            a.last_mating_s = b.last_mating_s = arena.time_s
            placement = self._clinic_placement(arena, a, b)
            if isinstance(placement, str):
                arena.emit("mating", a.id, (b.id,), outcome=placement)
                continue
            arena.emit("mating", a.id, (b.id,), outcome="conceived", child=arena.next_id)
            child_id = arena.new_id()
            arena.give_birth(arena.conceive_from(a, b, child_id), placement, "birth")

    def _clinic_placement(self, arena: ArenaOps, a: Resident, b: Resident) -> Placement | str:
        """Where the child of ``a`` and ``b`` is born, or why it is not (infertile)."""
        u = arena.config.autonomous
        if len(arena.residents) >= arena.config.arena.max_population:
            return "infertile: the arena is full"
        if u.clinic == "fixed":
            centre = (u.clinic_x_m, u.clinic_y_m)
        else:
            midpoint = arena.positions_xy([a.id, b.id]).mean(axis=0)
            centre = (float(midpoint[0]), float(midpoint[1]))
        placement = arena.free_placement(arena.next_id, centre, u.clinic_radius_m)
        return "infertile: no free place in the clinic" if placement is None else placement

    def _reseed(self, arena: ArenaOps) -> None:
        minimum = arena.config.autonomous.min_population
        half = 0.5 * arena.config.arena.size_m
        while len(arena.residents) < minimum:
            placement = arena.free_placement(arena.next_id, (0.0, 0.0), half * np.sqrt(2.0))
            if placement is None:
                return
            child_id = arena.new_id()
            born = arena.give_birth(arena.conceive_random(child_id), placement, "reseed")
            if isinstance(born, Resident):
                self.reseeded += 1
                arena.emit("reseed", child_id, (), population=len(arena.residents))


def mating_pairs(arena: ArenaOps) -> list[tuple[Resident, Resident]]:
    """The pairs that mate at this tick (see the module doc), closest first."""
    u = arena.config.autonomous
    ready = sorted(
        (r for r in arena.residents.values()
         if r.phase == ADULT and arena.time_s - r.last_mating_s >= u.cooldown_s - 1e-9),
        key=lambda r: r.id,
    )
    if len(ready) < 2:
        return []
    xy = arena.positions_xy([r.id for r in ready])
    distances = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
    rows, cols = np.nonzero(np.triu(distances <= u.mating_distance_m, k=1))
    candidates = sorted(zip(distances[rows, cols], rows, cols, strict=True))
    taken: set[int] = set()
    pairs = []
    for _, i, j in candidates:
        if i in taken or j in taken:
            continue
        taken.update((int(i), int(j)))
        pairs.append((ready[int(i)], ready[int(j)]))
    return pairs


__all__ = ["AGE", "AutonomousReproduction", "mating_pairs"]
