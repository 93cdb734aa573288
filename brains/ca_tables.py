"""Hand-designed lookup tables: the reference gaits of the hexapod study.

* :func:`phase_locking_table` (4-zone or 3-zone): every leg steps forward along the walking
  cycle, waiting a step when that brings it closer to half a cycle behind (or ahead of) the
  leg it locks to: a forward leg to its contralateral partner (ties broken by its ipsilateral
  centre leg), a centre or rear leg to the ipsilateral leg in front of it. From most initial
  configurations the legs fall into the tripod; it is the phi_tripod-like table of the tests.
* :func:`always_advance_table` (binary): every entry "advance". From the tripod stance
  ``CB CB CB`` (one set lowered at the rear, the other at the front) it is the tripod gait of
  the 3-state cycle: the hand-designed reference of the walking experiments.
"""

from __future__ import annotations

import itertools

import numpy as np

from brains.automaton import AutomatonError, Discretization, discretization


def _phase(disc: Discretization) -> np.ndarray:
    """Each zone's position along the walking cycle."""
    phase = np.empty(disc.n_states, dtype=np.int64)
    for position, zone in enumerate(disc.cycle):
        phase[zone] = position
    return phase


def _locking_move(own: int, other: int, tie: int | None, n: int) -> bool:
    """Advance (True) or wait, to bring ``other - own`` towards half a cycle."""
    gap = (other - own) % n
    target = n // 2
    if gap == target:
        return True
    if gap == 0 and tie is not None:
        return (tie - own) % n == target
    return gap > target or gap == 0


def phase_locking_table(name: str = "4-zone") -> np.ndarray:
    """The phase-locking table of the module doc for ``name`` (a next-zone discretization)."""
    disc = discretization(name)
    if disc.advance:
        raise AutomatonError("phase_locking_table needs a next-zone discretization")
    n, phase, cycle = disc.n_states, _phase(disc), disc.cycle
    entries: list[int] = []
    for arity in (3, 4, 3):
        for inputs in itertools.product(range(n), repeat=arity):
            p = [int(phase[z]) for z in inputs]
            if arity == 3 and len(entries) < n**3:           # forward: (own, contra, centre)
                move = _locking_move(p[0], p[1], p[2], n)
            else:                                           # centre/rear: lock to the front leg
                move = _locking_move(p[0], p[2], None, n)
            entries.append(cycle[(p[0] + 1) % n] if move else inputs[0])
    return np.asarray(entries, dtype=np.int64)


def always_advance_table() -> np.ndarray:
    """The binary table whose every entry is "advance"."""
    return np.ones(discretization("binary").table_size, dtype=np.int64)


__all__ = ["always_advance_table", "phase_locking_table"]
