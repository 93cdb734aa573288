"""Unison configurations, tripod cycles of a table, the stepping credit and eq. 1's tie-break."""

from __future__ import annotations

import numpy as np
import pytest

from brains.automaton import AutomatonError, discretization
from brains.ca_tables import phase_locking_table
from ecosystem.studies.hexapod.automaton import (
    AutomatonSettings,
    evolve_tripod,
    selection_fitness,
    tripod_fitness,
)
from ecosystem.studies.hexapod.stepping import (
    has_tripod_cycle,
    stance_configurations,
    stepping_credit,
    unison_configurations,
)

FOUR = discretization("4-zone")


def table_from_rule(rule) -> np.ndarray:
    """A 4-zone table whose every entry is ``rule(own zone)``."""
    own = np.concatenate([np.arange(n) // (n // 4) for n in FOUR.table_sizes()])
    return np.asarray([rule(int(z)) for z in own], dtype=np.int64)


ADVANCE = table_from_rule(lambda z: int(FOUR.next_in_cycle()[z]))
STAY = table_from_rule(lambda z: z)


def test_unison_and_stance_configurations():
    unison = unison_configurations(FOUR)
    assert len(unison) == 16 and len({tuple(r) for r in unison}) == 16
    assert np.all(unison[:, [0, 3, 4]] == unison[:, [0]])
    assert np.all(unison[:, [1, 2, 5]] == unison[:, [1]])
    stances = stance_configurations(FOUR)
    assert len(stances) == 10  # 12 with a set on the ground, less the two symmetric CC, DD
    assert np.all(stances[:, 0] != stances[:, 1])


def test_tripod_cycles_are_found_exactly_where_eq1_is_positive():
    rng = np.random.default_rng(3)
    tables = np.vstack([ADVANCE, STAY, phase_locking_table("4-zone"),
                        rng.integers(0, 4, size=(5, FOUR.table_size))])
    found = has_tripod_cycle(tables, FOUR)
    assert list(found[:3]) == [True, False, True]
    assert np.array_equal(found, tripod_fitness(tables, FOUR, 50) > 0)


def test_stepping_credit_counts_legs_stepping_on_from_stances():
    assert stepping_credit(ADVANCE, FOUR)[0] == 1.0 and stepping_credit(STAY, FOUR)[0] == 0.0
    # FL's entry at stance (a, b) is FR's at stance (b, a) (the pair shares its table): set it
    # to "stay" and two of the 60 leg moves no longer step on
    a, b = stance_configurations(FOUR)[0][:2]
    changed = ADVANCE.copy()
    changed[a * 16 + b * 4 + b] = a  # forward table, inputs (own, contralateral, centre)
    assert stepping_credit(changed, FOUR)[0] == pytest.approx(1.0 - 2.0 / 60)


def test_eq1_decides_the_ranking_and_the_credit_only_breaks_ties():
    tables = np.vstack([ADVANCE, STAY, phase_locking_table("4-zone")])
    fitness, ranked = selection_fitness(tables, FOUR, 50, "stepping")
    assert np.array_equal(fitness, tripod_fitness(tables, FOUR, 50))
    assert np.all(ranked >= fitness) and np.all(ranked - fitness <= 0.5 / 4096)
    assert np.array_equal(selection_fitness(tables, FOUR, 50, "none")[1], fitness)


def test_unknown_shaping_is_refused():
    with pytest.raises(AutomatonError, match="unknown shaping 'graded'"):
        AutomatonSettings(shaping="graded")


def test_eq1_alone_leaves_random_tables_at_zero():
    result = evolve_tripod(AutomatonSettings(generations=5, shaping="none"), 1)
    assert result.best_fitness == 0.0 and result.first_tripod_generation == -1


@pytest.mark.slow
def test_from_random_tables_the_tie_break_leads_to_a_tripod():
    result = evolve_tripod(AutomatonSettings(generations=100), 1)
    assert result.best_fitness > 0.1 and 0 <= result.first_tripod_generation < 100
    assert result.best_per_generation[-1] == result.best_fitness
    assert result.best_per_generation == sorted(result.best_per_generation)
