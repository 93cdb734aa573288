"""The tripod detector (paper 002 eqs. 1-2) and the pure automaton experiment."""

from __future__ import annotations

import numpy as np

from brains.automaton import discretization, run_automaton
from brains.ca_tables import always_advance_table, phase_locking_table
from ecosystem.studies.hexapod.automaton import AutomatonSettings, evolve_tripod, tripod_fitness
from ecosystem.studies.hexapod.tripod import is_tripod_cycle, max_period, tripod_on_cycle

A, B, C, D = 0, 1, 2, 3
FOUR = discretization("4-zone")


def gait(first: list[int], second: list[int]) -> np.ndarray:
    """Configurations with tripod set 1 (FL, CR, RL) and set 2 (FR, CL, RR) in these zones."""
    rows = np.zeros((len(first), 6), dtype=int)
    rows[:, [0, 3, 4]] = np.array(first)[:, None]
    rows[:, [1, 2, 5]] = np.array(second)[:, None]
    return rows


def test_the_papers_tripods_pass():
    assert is_tripod_cycle(gait([A, B, D, D, C, C], [D, C, C, A, B, D]), FOUR)  # "AB DDCC"
    assert is_tripod_cycle(gait([A, B, D, C], [D, C, A, B]), FOUR)


def test_gaits_that_are_not_tripods_fail():
    assert not is_tripod_cycle(gait([A, B, D, C], [A, B, D, C]), FOUR)         # pronking
    assert not is_tripod_cycle(gait([C, D, B, A], [B, A, C, D]), FOUR)         # backwards
    assert not is_tripod_cycle(gait([A, B, D, C], [B, D, C, A]), FOUR)         # both sets up
    assert not is_tripod_cycle(gait([D, C], [C, D]), FOUR)                     # never lifts
    wave = np.array([[(i + leg) % 4 for leg in range(6)] for i in range(4)])
    assert not is_tripod_cycle(wave, FOUR)


def test_the_phase_locking_table_falls_into_the_tripod_from_a_known_start():
    table = phase_locking_table("4-zone")
    start = FOUR.parse_states("AABCAD")  # all four zones, no set in unison
    history = run_automaton(table, start, 50 + max_period(FOUR), FOUR)
    assert not tripod_on_cycle(history[0:], FOUR)          # not a tripod at the start
    assert tripod_on_cycle(history[50:], FOUR)


def test_the_hand_tripod_of_the_binary_model_is_a_tripod_from_its_stance():
    binary = discretization("binary")
    history = run_automaton(always_advance_table(), binary.parse_states("CBBCCB"), 12, binary)
    assert tripod_on_cycle(history, binary)


def test_symmetric_starts_bound_the_fitness():
    fitness = tripod_fitness(phase_locking_table("4-zone"), FOUR, 50)
    assert 0.0 < fitness[0] <= 1.0 - 4**3 / 4**6


def test_the_automaton_ga_repeats_from_its_seed():
    settings = AutomatonSettings(generations=3, population=10, keep=4)
    a, b = evolve_tripod(settings, 5), evolve_tripod(settings, 5)
    assert a.best_per_generation == b.best_per_generation
    assert np.array_equal(a.best_table, b.best_table)
    assert a.evaluations == 10 + 2 * 6
