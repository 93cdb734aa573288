"""Cellular-automaton leg controllers of paper 002 (Barfoot, Earon, D'Eleuterio 2006): coupling,
output discretizations, table layout and the synchronous update, vectorized with numpy.

Legs, in this order everywhere (states, tables, gait diagrams): ``FL, FR, CL, CR, RL, RR``
(forward, centre, rear; left, right). Each leg's discrete state is its current basis behaviour
(the zone it was last sent to, paper sec. 2).

Coupling (paper Fig. 1, stick insects): every leg reads its own state, its contralateral
partner's, and its ipsilateral neighbours' (the leg in front, the leg behind). A leg's table
input is, in this order: own, contralateral, ipsilateral front (centre and rear legs),
ipsilateral rear (forward and centre legs). So forward and rear legs read 3 states and centre
legs 4. Left-right pairs share one table (the inputs are the same roles on both sides), so a
controller is three tables, forward (``S^3`` entries), centre (``S^4``) and rear (``S^3``), for
``S`` leg states, concatenated in that order. The entry of inputs ``(s_1, ..., s_k)`` is at
``sum_j s_j S^(k-j)`` in its table (the first input most significant).

Discretizations (paper Fig. 2) of a leg's 2-DOF output space (swing fore-aft, lift up-down):

* ``"4-zone"``: zones A (raised, rear), B (raised, front), C (lowered, rear), D (lowered,
  front); each entry names the next zone (4 values): 64 + 256 + 64 = 384 entries, 4^384 tables.
  The walking cycle is A -> B -> D -> C -> A, so the paper's tripod "AB DDCC" reads as a step:
  lift, swing forward, lower, push back.
* ``"3-zone"``: zones A (raised, middle), B (lowered, front), C (lowered, rear); each entry
  names the next zone (3 values): 27 + 81 + 27 = 135 entries, 3^135 tables.
* ``"binary"``: the 3 zones, and each entry says stay (0) or advance (1) one zone along the
  cycle A -> B -> C -> A (paper sec. 5): 135 binary entries, 2^135 tables.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from brains.base import BrainError

LEG_NAMES: tuple[str, ...] = ("FL", "FR", "CL", "CR", "RL", "RR")
"""The six legs in state order."""
N_LEGS = 6
TRIPOD_SETS: tuple[tuple[int, ...], tuple[int, ...]] = ((0, 3, 4), (1, 2, 5))
"""The tripod's two leg sets: (FL, CR, RL) and (FR, CL, RR)."""

_F, _C, _R = 0, 1, 2
LEG_TABLE: tuple[int, ...] = (_F, _F, _C, _C, _R, _R)
"""Which table (0 forward, 1 centre, 2 rear) each leg reads."""
LEG_INPUTS: tuple[tuple[int, ...], ...] = (
    (0, 1, 2),     # FL: own, FR, CL (behind)
    (1, 0, 3),     # FR: own, FL, CR
    (2, 3, 0, 4),  # CL: own, CR, FL (front), RL (behind)
    (3, 2, 1, 5),  # CR: own, CL, FR, RR
    (4, 5, 2),     # RL: own, RR, CL (front)
    (5, 4, 3),     # RR: own, RL, CR
)
"""Each leg's table inputs (leg indices), in the order of the module doc (paper Fig. 1)."""


class AutomatonError(BrainError):
    """A bad automaton table, state or discretization name."""


@dataclass(frozen=True, kw_only=True)
class Discretization:
    """A leg's output space cut into zones, and what a table entry means.

    ``zone_names`` name the ``n_states`` zones; ``cycle`` lists them in walking order (a leg
    that walks visits them in this order); ``ground`` are the zones with the foot down.
    ``n_outputs`` is the number of values of a table entry: the next zone (``n_outputs ==
    n_states``), or, when ``advance`` is set, stay (0) or advance one zone along ``cycle`` (1).
    ``swing_rad`` / ``lift_rad`` are each zone's joint angles (swing: positive forward; lift:
    positive raises the foot).
    """

    name: str
    zone_names: tuple[str, ...]
    cycle: tuple[int, ...]
    ground: tuple[int, ...]
    n_outputs: int
    advance: bool
    swing_rad: tuple[float, ...]
    lift_rad: tuple[float, ...]

    @property
    def n_states(self) -> int:
        return len(self.zone_names)

    def table_sizes(self) -> tuple[int, int, int]:
        """Entries of the forward, centre and rear tables."""
        s = self.n_states
        return (s**3, s**4, s**3)

    @property
    def table_size(self) -> int:
        """Entries of a whole controller (the three tables)."""
        return sum(self.table_sizes())

    def table_offsets(self) -> tuple[int, int, int]:
        f, c, _ = self.table_sizes()
        return (0, f, f + c)

    def next_in_cycle(self) -> np.ndarray:
        """``next[z]``: the zone after ``z`` along the walking cycle."""
        following = np.empty(self.n_states, dtype=np.int64)
        for i, zone in enumerate(self.cycle):
            following[zone] = self.cycle[(i + 1) % len(self.cycle)]
        return following

    def parse_states(self, text: str) -> np.ndarray:
        """Leg states from zone letters in leg order (spaces ignored), e.g. ``"CB CB CB"``."""
        letters = text.replace(" ", "")
        if len(letters) != N_LEGS or any(c not in self.zone_names for c in letters):
            raise AutomatonError(
                f"{text!r}: expected {N_LEGS} zone letters of {''.join(self.zone_names)}"
            )
        return np.array([self.zone_names.index(c) for c in letters], dtype=np.int64)

    def format_states(self, states: np.ndarray) -> str:
        """Zone letters of one configuration, in leg order."""
        return "".join(self.zone_names[int(s)] for s in np.asarray(states).reshape(-1))


SWING_RAD = 0.35
"""Swing angle (rad) of a front zone (+) and a rear zone (-)."""
LIFT_RAD = 0.6
"""Lift angle (rad) of a raised zone (the foot 7.7 cm up); lowered zones are at 0."""

DISCRETIZATIONS: dict[str, Discretization] = {
    "4-zone": Discretization(
        name="4-zone", zone_names=("A", "B", "C", "D"), cycle=(0, 1, 3, 2), ground=(2, 3),
        n_outputs=4, advance=False,
        swing_rad=(-SWING_RAD, SWING_RAD, -SWING_RAD, SWING_RAD),
        lift_rad=(LIFT_RAD, LIFT_RAD, 0.0, 0.0),
    ),
    "3-zone": Discretization(
        name="3-zone", zone_names=("A", "B", "C"), cycle=(0, 1, 2), ground=(1, 2),
        n_outputs=3, advance=False,
        swing_rad=(0.0, SWING_RAD, -SWING_RAD), lift_rad=(LIFT_RAD, 0.0, 0.0),
    ),
    "binary": Discretization(
        name="binary", zone_names=("A", "B", "C"), cycle=(0, 1, 2), ground=(1, 2),
        n_outputs=2, advance=True,
        swing_rad=(0.0, SWING_RAD, -SWING_RAD), lift_rad=(LIFT_RAD, 0.0, 0.0),
    ),
}
"""Every discretization by name (see the module doc)."""


def discretization(name: str) -> Discretization:
    """The discretization ``name``; AutomatonError naming the known ones."""
    if name not in DISCRETIZATIONS:
        raise AutomatonError(
            f"unknown discretization {name!r} (known: {', '.join(DISCRETIZATIONS)})"
        )
    return DISCRETIZATIONS[name]


def check_table(table: np.ndarray, disc: Discretization) -> np.ndarray:
    """``table`` as int64 entries of ``disc``; AutomatonError for a bad length or entry."""
    array = np.asarray(table)
    flat = array.reshape(-1)
    if flat.size != disc.table_size:
        raise AutomatonError(
            f"a {disc.name} table has {disc.table_size} entries, got {flat.size}"
        )
    whole = flat.dtype.kind in "iub" or (
        np.all(np.isfinite(flat)) and np.all(np.mod(flat, 1) == 0))
    if not whole:
        raise AutomatonError(f"{disc.name} table entries must be whole numbers")
    values = flat.astype(np.int64)
    bad = np.flatnonzero((values < 0) | (values >= disc.n_outputs))
    if bad.size:
        raise AutomatonError(
            f"{disc.name} table entry {int(bad[0])} is {values[bad[0]]}, outside "
            f"[0, {disc.n_outputs - 1}]"
        )
    return values


def table_indices(states: np.ndarray, disc: Discretization) -> np.ndarray:
    """Per leg, the index into the concatenated tables that its inputs select.

    ``states``: (..., 6) leg states; result (..., 6) int64.
    """
    s = np.asarray(states, dtype=np.int64)
    offsets = disc.table_offsets()
    n = disc.n_states
    columns = []
    for leg in range(N_LEGS):
        index = np.zeros(s.shape[:-1], dtype=np.int64)
        for source in LEG_INPUTS[leg]:
            index = index * n + s[..., source]
        columns.append(index + offsets[LEG_TABLE[leg]])
    return np.stack(columns, axis=-1)


def step_states(tables: np.ndarray, states: np.ndarray, disc: Discretization) -> np.ndarray:
    """One synchronous update of every leg: the next states.

    ``tables``: (table_size,) for one controller, or (P, table_size) for P controllers, in
    which case ``states`` is (P, ..., 6) (each controller's own configurations). Entries are
    trusted (see :func:`check_table`).
    """
    indices = table_indices(states, disc)
    if tables.ndim == 1:
        outputs = tables[indices]
    else:
        flat = indices.reshape(indices.shape[0], -1)
        outputs = np.take_along_axis(tables, flat, axis=1).reshape(indices.shape)
    if disc.advance:
        return np.where(outputs == 1, disc.next_in_cycle()[states], states)
    return outputs


def run_automaton(
    tables: np.ndarray, initial: np.ndarray, steps: int, disc: Discretization
) -> np.ndarray:
    """States over ``steps`` updates from ``initial``: (steps + 1, ..., 6), row 0 ``initial``."""
    history = [np.asarray(initial, dtype=np.int64)]
    for _ in range(steps):
        history.append(step_states(tables, history[-1], disc))
    return np.stack(history)


def all_configurations(disc: Discretization) -> np.ndarray:
    """Every configuration of the six legs, (S^6, 6), leg 0 most significant."""
    n = disc.n_states
    codes = np.arange(n**N_LEGS)
    return np.stack([(codes // n ** (N_LEGS - 1 - leg)) % n for leg in range(N_LEGS)], axis=-1)


__all__ = [
    "DISCRETIZATIONS",
    "LEG_INPUTS",
    "LEG_NAMES",
    "LEG_TABLE",
    "TRIPOD_SETS",
    "AutomatonError",
    "Discretization",
    "all_configurations",
    "check_table",
    "discretization",
    "run_automaton",
    "step_states",
    "table_indices",
]
