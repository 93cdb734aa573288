"""The leg automata of paper 002: coupling (Fig. 1), table sizes, the synchronous update."""

from __future__ import annotations

import numpy as np
import pytest

from brains.automaton import (
    LEG_INPUTS,
    LEG_NAMES,
    AutomatonError,
    all_configurations,
    check_table,
    discretization,
    run_automaton,
    step_states,
    table_indices,
)


def test_coupling_is_the_stick_insect_pattern():
    named = {LEG_NAMES[leg]: tuple(LEG_NAMES[i] for i in inputs)
             for leg, inputs in enumerate(LEG_INPUTS)}
    assert named == {
        "FL": ("FL", "FR", "CL"), "FR": ("FR", "FL", "CR"),
        "CL": ("CL", "CR", "FL", "RL"), "CR": ("CR", "CL", "FR", "RR"),
        "RL": ("RL", "RR", "CL"), "RR": ("RR", "RL", "CR"),
    }


def test_table_sizes_and_search_spaces_are_the_papers():
    four = discretization("4-zone")
    assert four.table_sizes() == (64, 256, 64) and four.table_size == 384
    binary = discretization("binary")
    assert binary.table_size == 135 and binary.n_outputs ** binary.table_size == 2**135
    assert discretization("3-zone").n_outputs ** 135 == 3**135
    with pytest.raises(AutomatonError, match="unknown discretization '5-zone'"):
        discretization("5-zone")


def test_each_leg_reads_its_own_slot_of_its_table():
    disc = discretization("4-zone")
    indices = table_indices(all_configurations(disc), disc)
    assert indices[:, 0].min() == 0 and indices[:, 0].max() == 63          # forward table
    assert indices[:, 2].min() == 64 and indices[:, 2].max() == 64 + 255   # centre table
    assert indices[:, 5].min() == 320 and indices[:, 5].max() == 383       # rear table
    # FL's entry of inputs (own A, FR B, CL C) is 0 * 16 + 1 * 4 + 2
    assert table_indices(np.array([0, 1, 2, 0, 0, 0]), disc)[0] == 6


def test_mirrored_configurations_make_the_pair_legs_read_each_others_entries():
    disc = discretization("4-zone")
    configs = all_configurations(disc)
    mirror = [1, 0, 3, 2, 5, 4]                    # swap left and right
    indices, mirrored = table_indices(configs, disc), table_indices(configs[:, mirror], disc)
    assert np.array_equal(mirrored, indices[:, mirror])


def test_population_update_equals_one_table_at_a_time():
    disc = discretization("4-zone")
    rng = np.random.default_rng(0)
    tables = rng.integers(0, 4, size=(5, 384))
    states = rng.integers(0, 4, size=(5, 30, 6))
    together = step_states(tables, states, disc)
    for p in range(5):
        assert np.array_equal(together[p], step_states(tables[p], states[p], disc))


def test_left_right_symmetric_configurations_stay_symmetric():
    disc = discretization("4-zone")
    table = np.random.default_rng(1).integers(0, 4, size=384)
    symmetric = np.array([2, 2, 1, 1, 3, 3])
    history = run_automaton(table, symmetric, 20, disc)
    assert np.all(history[:, 0::2] == history[:, 1::2])


def test_binary_entries_stay_or_advance_along_the_cycle():
    disc = discretization("binary")
    states = disc.parse_states("ABCABC")
    assert disc.format_states(step_states(np.ones(135, dtype=int), states, disc)) == "BCABCA"
    assert disc.format_states(step_states(np.zeros(135, dtype=int), states, disc)) == "ABCABC"


def test_bad_tables_are_refused_with_the_reason():
    disc = discretization("binary")
    with pytest.raises(AutomatonError, match="135 entries, got 134"):
        check_table(np.zeros(134), disc)
    with pytest.raises(AutomatonError, match="entry 3 is 2"):
        check_table(np.array([0, 0, 0, 2] + [0] * 131), disc)
    with pytest.raises(AutomatonError, match="whole numbers"):
        check_table(np.full(135, 0.5), disc)
