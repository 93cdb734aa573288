"""The tripod detector of paper 002 (eqs. 1-2): has a tripod gait emerged in a gait sequence?

The tripod gait (paper sec. 4): the legs move in two sets, (FL, CR, RL) and (FR, CL, RR); while
one set is on the ground, the other is lifted, swung forward and lowered. A deterministic
automaton that has reached a gait repeats it, so "the tripod gait emerges within T steps"
means: the configuration at step T lies on a cycle (it comes back within
:func:`max_period` steps) whose every step satisfies

1. **two sets in unison**: the three legs of each set are in the same zone;
2. **forward stepping only**: every leg either stays or moves to the next zone of the walking
   cycle (:attr:`brains.automaton.Discretization.cycle`), and every leg moves at least once in
   the cycle (so it walks through all zones, forward: the gait is unidirectional);
3. **support**: at least one set is in a ground zone (never both sets in the air).

The paper's "AB DDCC" tripod (4-zone, period 6) and the period-4 tripod A B D C of a set with
the other set half a cycle later both pass; a wave gait, a pronking gait (all legs together),
a backward tripod and a symmetric configuration do not.
"""

from __future__ import annotations

import numpy as np

from brains.automaton import TRIPOD_SETS, Discretization


def max_period(disc: Discretization) -> int:
    """The longest period a tripod cycle can have: its steps are pairs of set zones, S^2."""
    return disc.n_states**2


def tripod_on_cycle(window: np.ndarray, disc: Discretization) -> np.ndarray:
    """Whether ``window[0]`` lies on a tripod cycle, for every configuration of the window.

    ``window``: (L + 1, ..., 6) consecutive configurations of a deterministic automaton,
    ``L >= max_period(disc)``; row 0 is the configuration to judge. Returns a bool array of the
    trailing shape (...).
    """
    w = np.asarray(window, dtype=np.int64)
    steps = w.shape[0] - 1
    back = np.all(w[1:] == w[0], axis=-1)                     # (L, ...)
    on_cycle = back.any(axis=0)
    period = np.argmax(back, axis=0) + 1                      # first return
    k = np.arange(steps).reshape((steps,) + (1,) * (w.ndim - 2))
    in_cycle = k < period                                     # steps 0 .. period - 1
    now, after = w[:-1], w[1:]
    first, second = (list(s) for s in TRIPOD_SETS)
    unison = (np.all(now[..., first] == now[..., first[:1]], axis=-1)
              & np.all(now[..., second] == now[..., second[:1]], axis=-1))
    following = disc.next_in_cycle()[now]
    forward = np.all((after == now) | (after == following), axis=-1)
    ground = np.isin(now, disc.ground)
    support = np.all(ground[..., first], axis=-1) | np.all(ground[..., second], axis=-1)
    good_step = unison & forward & support
    every_step = np.all(good_step | ~in_cycle, axis=0)
    every_leg_moves = np.all(np.any((after != now) & in_cycle[..., None], axis=0), axis=-1)
    return on_cycle & every_step & every_leg_moves


def tripod_score(window: np.ndarray, disc: Discretization) -> np.ndarray:
    """A graded tripod criterion in [0, 1], exactly 1 where :func:`tripod_on_cycle` holds.

    The mean of five parts, each in [0, 1]: ``window[0]`` comes back (on a cycle); over the
    cycle's steps (all L steps if it does not come back), the mean fraction of the 4 unison
    equalities (FL = CR, CR = RL, FR = CL, CL = RR), of legs stepping forward or staying, of
    steps with support; and the fraction of (leg, zone) pairs visited in the cycle. It gives
    a search partial credit on the way to a tripod (see :mod:`ecosystem.studies.hexapod.automaton`).
    """
    w = np.asarray(window, dtype=np.int64)
    steps = w.shape[0] - 1
    back = np.all(w[1:] == w[0], axis=-1)
    on_cycle = back.any(axis=0)
    period = np.where(on_cycle, np.argmax(back, axis=0) + 1, steps)
    k = np.arange(steps).reshape((steps,) + (1,) * (w.ndim - 2))
    in_cycle = k < period
    now, after = w[:-1], w[1:]
    pairs = ((0, 3), (3, 4), (1, 2), (2, 5))
    unison = np.mean([now[..., a] == now[..., b] for a, b in pairs], axis=0)
    following = disc.next_in_cycle()[now]
    forward = np.mean((after == now) | (after == following), axis=-1)
    ground = np.isin(now, disc.ground)
    first, second = (list(s) for s in TRIPOD_SETS)
    support = np.all(ground[..., first], axis=-1) | np.all(ground[..., second], axis=-1)

    def cycle_mean(values: np.ndarray) -> np.ndarray:
        return np.sum(values * in_cycle, axis=0) / period

    zones = np.arange(disc.n_states)
    visited = np.any((now[..., None] == zones) & in_cycle[..., None, None], axis=0)
    parts = (on_cycle.astype(float), cycle_mean(unison), cycle_mean(forward),
             cycle_mean(support.astype(float)), visited.mean(axis=(-2, -1)))
    return np.mean(parts, axis=0)


def is_tripod_cycle(cycle: np.ndarray, disc: Discretization) -> bool:
    """Whether a closed gait cycle (p, 6) (row p - 1 is followed by row 0) is a tripod gait."""
    rows = np.asarray(cycle, dtype=np.int64).reshape(-1, 6)
    repeats = -(-(max_period(disc) + 1) // len(rows)) + 1
    window = np.tile(rows, (repeats, 1))[: max_period(disc) + 1]
    return bool(tripod_on_cycle(window, disc))


__all__ = ["is_tripod_cycle", "max_period", "tripod_on_cycle", "tripod_score"]
