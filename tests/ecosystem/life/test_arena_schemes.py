"""The two population schemes of the arena, on a fake arena (no physics)."""

from __future__ import annotations

from ecosystem.experiment.arena_config import ArenaConfig, with_arena_overrides
from ecosystem.life.arena.autonomous import AGE, AutonomousReproduction, mating_pairs
from ecosystem.life.arena.central import CULLED, CentralSelection, least_fit_adult
from tests.ecosystem.arena_fakes import FakeArena, resident


def _config(**overrides: object) -> ArenaConfig:
    return with_arena_overrides(ArenaConfig(), dict(overrides))


# ---------------------------------------------------------------- central selection


def test_a_child_is_inserted_every_interval_from_measured_parents() -> None:
    arena = FakeArena(_config(**{"central.insertion_interval_s": 15.0}))
    for i, fitness in enumerate([1.0, 3.0, 2.0]):
        arena.add(resident(i, fitness=fitness), i, 0)
    arena.add(resident(3, adult=False), 3, 0)  # an infant with no window yet: not a parent
    scheme = CentralSelection.start(15.0)
    for t in (0.0, 7.0, 14.9):
        arena.time_s = t
        scheme.tick(arena)
    assert arena.births == 0
    arena.time_s = 15.0
    scheme.tick(arena)
    assert arena.births == 1
    assert arena.tournament_pools == [[0, 1, 2]]
    assert arena.events[-1][:3] == ("birth", 100, (1, 2))
    arena.time_s = 20.0
    scheme.tick(arena)
    assert arena.births == 1  # next at 30 s
    arena.time_s = 30.0
    scheme.tick(arena)
    assert arena.births == 2


def test_a_full_arena_culls_its_least_fit_adult_before_an_insertion() -> None:
    arena = FakeArena(_config(**{"arena.initial_population": 3, "arena.max_population": 3}))
    arena.add(resident(0, fitness=2.0), 0, 0)
    arena.add(resident(1, fitness=0.5), 1, 0)
    arena.add(resident(2, fitness=0.1, adult=False), 2, 0)  # infants are spared
    arena.time_s = 15.0
    CentralSelection.start(15.0).tick(arena)
    assert arena.killed == [(1, CULLED)]
    assert len(arena.residents) == 3


def test_least_fit_adult_ties_go_to_the_oldest() -> None:
    old, young = resident(5, fitness=1.0, born_s=0.0), resident(2, fitness=1.0, born_s=9.0)
    assert least_fit_adult([young, old]) is old


def test_no_free_place_or_a_miscarriage_retries_at_the_next_tick() -> None:
    arena = FakeArena(_config())
    arena.add(resident(0), 0, 0)
    scheme = CentralSelection.start(15.0)
    arena.time_s, arena.free = 15.0, False
    scheme.tick(arena)
    assert arena.births == 0 and arena.next_id == 100  # no conception without a place
    arena.free, arena.miscarry = True, True
    arena.time_s = 15.1
    scheme.tick(arena)
    assert arena.kinds() == ["miscarriage"]
    arena.miscarry, arena.time_s = False, 15.2
    scheme.tick(arena)
    assert arena.births == 1 and scheme.next_insertion_s == 30.0


def test_the_run_ends_one_interval_after_the_last_birth() -> None:
    arena = FakeArena(_config(**{"central.births": 2}))
    arena.add(resident(0), 0, 0)
    scheme = CentralSelection.start(15.0)
    for t in (15.0, 30.0, 44.9, 45.0):
        arena.time_s = t
        scheme.tick(arena)
        if t == 44.9:
            assert not scheme.finished(arena)
    assert arena.births == 2 and scheme.finished(arena)


# ---------------------------------------------------------------- autonomous reproduction


def test_only_adults_within_the_mating_distance_mate() -> None:
    arena = FakeArena(_config(**{"autonomous.mating_distance_m": 1.0,
                                 "autonomous.min_population": 0}))
    arena.add(resident(0), 0.0, 0.0)
    arena.add(resident(1), 0.9, 0.0)  # within 1 m of 0
    arena.add(resident(2, adult=False), 0.0, 0.5)  # an infant, close to 0: never
    arena.add(resident(3), 5.0, 5.0)  # an adult, far away
    arena.add(resident(4), 6.1, 5.0)  # 1.1 m from 3: too far
    assert [(a.id, b.id) for a, b in mating_pairs(arena)] == [(0, 1)]


def test_a_robot_mates_once_per_tick_closest_first_and_then_cools_down() -> None:
    arena = FakeArena(_config(**{"autonomous.cooldown_s": 30.0, "autonomous.min_population": 0}))
    arena.add(resident(0), 0.0, 0.0)
    arena.add(resident(1), 0.8, 0.0)
    arena.add(resident(2), 0.3, 0.0)  # closest to 0
    scheme = AutonomousReproduction()
    arena.time_s = 10.0
    scheme.tick(arena)
    matings = [e for e in arena.events if e[0] == "mating"]
    assert [(e[1], e[2]) for e in matings] == [(0, (2,))]
    assert arena.births == 1
    arena.time_s = 20.0  # 0 and 2 cool down; 1 has no partner within reach that is ready
    scheme.tick(arena)
    assert arena.births == 1
    arena.time_s = 40.0
    scheme.tick(arena)
    assert arena.births == 2


def test_robots_die_at_the_maximum_age() -> None:
    arena = FakeArena(_config(**{"autonomous.max_age_s": 100.0, "autonomous.min_population": 0}))
    arena.add(resident(0, born_s=0.0), 0, 0)
    arena.add(resident(1, born_s=50.0), 3, 3)
    scheme = AutonomousReproduction()
    arena.time_s = 99.9
    scheme.tick(arena)
    assert arena.killed == []
    arena.time_s = 100.0
    scheme.tick(arena)
    assert arena.killed == [(0, AGE)]


def test_a_full_arena_makes_matings_infertile() -> None:
    arena = FakeArena(_config(**{"arena.initial_population": 2, "arena.max_population": 2,
                                 "autonomous.min_population": 0}))
    arena.add(resident(0), 0.0, 0.0)
    arena.add(resident(1), 0.5, 0.0)
    AutonomousReproduction().tick(arena)
    assert arena.births == 0
    assert arena.events == [("mating", 0, (1,), {"outcome": "infertile: the arena is full"})]


def test_a_child_that_does_not_develop_is_a_logged_miscarriage() -> None:
    arena = FakeArena(_config(**{"autonomous.min_population": 0}))
    arena.add(resident(0), 0.0, 0.0)
    arena.add(resident(1), 0.5, 0.0)
    arena.miscarry = True
    AutonomousReproduction().tick(arena)
    assert arena.kinds() == ["mating", "miscarriage"]
    assert arena.births == 0


def test_the_clinic_is_near_the_parents_or_fixed() -> None:
    near = FakeArena(_config(**{"autonomous.clinic": "parents", "autonomous.min_population": 0}))
    near.add(resident(0), 1.0, 1.0)
    near.add(resident(1), 1.5, 1.0)
    AutonomousReproduction().tick(near)
    assert near.places[100] == (1.25, 1.0)
    fixed = FakeArena(_config(**{"autonomous.clinic": "fixed", "autonomous.clinic_x_m": -2.0,
                                 "autonomous.clinic_y_m": 1.0, "autonomous.min_population": 0}))
    fixed.add(resident(0), 1.0, 1.0)
    fixed.add(resident(1), 1.5, 1.0)
    AutonomousReproduction().tick(fixed)
    assert fixed.places[100] == (-2.0, 1.0)


def test_the_arena_is_reseeded_up_to_its_minimum_and_logged() -> None:
    arena = FakeArena(_config(**{"autonomous.min_population": 4}))
    arena.add(resident(0), 0.0, 0.0)
    scheme = AutonomousReproduction()
    scheme.tick(arena)
    assert len(arena.residents) == 4
    assert arena.kinds().count("reseed") == 3 and scheme.reseeded == 3
    assert all(r.origin == "reseed" for i, r in arena.residents.items() if i != 0)
