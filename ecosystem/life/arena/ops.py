"""What a population scheme may do in an arena: the operations :class:`~ecosystem.life.arena.
engine.Arena` offers to :mod:`~ecosystem.life.arena.central` and
:mod:`~ecosystem.life.arena.autonomous`, as a protocol (so the schemes never import the engine).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from ecosystem.experiment.arena_config import ArenaConfig
from ecosystem.life.arena.birth_placement import Placement
from ecosystem.life.arena.resident import Resident
from ecosystem.life.arena.streams import ArenaStream
from ecosystem.life.individual import Conception


class ArenaOps(Protocol):
    """The arena as a population scheme sees it."""

    @property
    def config(self) -> ArenaConfig: ...

    @property
    def time_s(self) -> float: ...

    @property
    def residents(self) -> dict[int, Resident]: ...

    @property
    def births(self) -> int: ...

    def positions_xy(self, ids: Sequence[int]) -> np.ndarray:
        """(n, 2) base positions (m) of the residents ``ids``."""
        ...

    @property
    def next_id(self) -> int:
        """The id the next conception will get."""
        ...

    def new_id(self) -> int:
        """Take the id of a new conception (a miscarried one uses one too)."""
        ...

    def rng(self, individual_id: int, stream: ArenaStream) -> np.random.Generator:
        """The random stream ``stream`` of individual ``individual_id``."""
        ...

    def conceive_random(self, individual_id: int) -> Conception: ...

    def conceive_by_tournament(
        self, pool: Sequence[Resident], individual_id: int
    ) -> Conception: ...

    def conceive_from(self, a: Resident, b: Resident, individual_id: int) -> Conception: ...

    def free_placement(
        self, individual_id: int, centre_xy: tuple[float, float], radius_m: float
    ) -> Placement | None: ...

    def give_birth(
        self, conception: Conception, placement: Placement, origin: str
    ) -> Resident | str:
        """Place the conceived robot; the resident, or the reason it was not born (its body
        does not develop or has no brain: a miscarriage, logged)."""
        ...

    def kill(self, resident_id: int, cause: str) -> None: ...

    def emit(self, kind: str, subject: int | None, others: tuple[int, ...] = (),
             **detail: Any) -> None:
        """Log an event (stored and recorded)."""
        ...


__all__ = ["ArenaOps"]
