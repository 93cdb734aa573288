"""Unison configurations and the stepping credit: what a GA on eq. 1 needs to start climbing.

Every configuration of a tripod cycle has the three legs of each set in one zone (a *unison*
configuration: 16 of the 4096 for 4 zones), so a table has a tripod cycle exactly when one of
the unison configurations lies on one (:func:`has_tripod_cycle`). Starting from a unison
configuration the sets stay in unison only if the forward, centre and rear tables agree on
what each set does next; a tripod cycle needs that on every step of the cycle, and each step
forward with a set on the ground. For the period-4 tripod A B D C those are 12 table entries
with a given value, 4^-12 = 6e-8 of random tables; eq. 1 is 0 for all the others, so a GA on
eq. 1 alone has nothing to climb from random tables.

:func:`stepping_credit` is the partial credit that lets it climb (it only breaks ties
between tables of equal eq. 1, see :mod:`ecosystem.studies.hexapod.automaton`): over the
*stance* configurations (unison, the two sets in different zones, one set on the ground), the
fraction of legs whose next zone is one step on along the walking cycle ("lifted, swung
forward, and then lowered", paper sec. 4). It looks one step ahead from 10 configurations
(4-zone), so each of the table entries it reads counts on its own, one mutation away. It
does not name a tripod: legs that all step on from the anti-phase stances (A, D), (B, C),
(D, A), (C, B) make the period-4 tripod A B D C, but whether the other 4086 configurations
fall into it is eq. 1's business.
"""

from __future__ import annotations

import numpy as np

from brains.automaton import TRIPOD_SETS, Discretization, step_states
from ecosystem.studies.hexapod.tripod import max_period, tripod_on_cycle

_FIRST, _SECOND = list(TRIPOD_SETS[0]), list(TRIPOD_SETS[1])


def unison_configurations(disc: Discretization) -> np.ndarray:
    """(S^2, 6): every configuration with set 1 in zone a and set 2 in zone b, a-major."""
    n = disc.n_states
    rows = np.zeros((n * n, 6), dtype=np.int64)
    zones = np.arange(n * n)
    rows[:, _FIRST] = (zones // n)[:, None]
    rows[:, _SECOND] = (zones % n)[:, None]
    return rows


def stance_configurations(disc: Discretization) -> np.ndarray:
    """The unison configurations whose sets are in different zones, one set on the ground."""
    rows = unison_configurations(disc)
    ground = np.isin(rows, disc.ground)
    supported = np.all(ground[:, _FIRST], axis=-1) | np.all(ground[:, _SECOND], axis=-1)
    return rows[supported & (rows[:, _FIRST[0]] != rows[:, _SECOND[0]])]


def has_tripod_cycle(tables: np.ndarray, disc: Discretization) -> np.ndarray:
    """(P,) bool: whether each of the (P, table_size) ``tables`` has any tripod cycle."""
    tables = np.atleast_2d(np.asarray(tables, dtype=np.int64))
    states = np.broadcast_to(unison_configurations(disc), (len(tables), disc.n_states**2, 6))
    window = [states]
    for _ in range(max_period(disc)):
        window.append(step_states(tables, window[-1], disc))
    return np.asarray(tripod_on_cycle(np.stack(window), disc).any(axis=-1))


def stepping_credit(tables: np.ndarray, disc: Discretization) -> np.ndarray:
    """(P,) in [0, 1]: the stepping credit of the module doc for each of ``tables``."""
    tables = np.atleast_2d(np.asarray(tables, dtype=np.int64))
    stances = stance_configurations(disc)
    now = np.broadcast_to(stances, (len(tables), *stances.shape))
    after = step_states(tables, now, disc)
    advanced = after == disc.next_in_cycle()[now]
    return np.asarray(advanced.mean(axis=(-2, -1)))


__all__ = [
    "has_tripod_cycle",
    "stance_configurations",
    "stepping_credit",
    "unison_configurations",
]
