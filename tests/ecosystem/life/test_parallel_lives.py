"""A generation's lives in parts: where parts stop, which part runs next, what is stored."""

from __future__ import annotations

import dataclasses
import threading
import time
from concurrent.futures import Executor, Future, ThreadPoolExecutor
from typing import Any

import pytest

from ecosystem.experiment.run_rows import IndividualRow
from ecosystem.life.individual import Conception
from ecosystem.life.life_checkpoint import LifeCheckpoint
from ecosystem.life.parallel_lives import (
    ParallelLives,
    PartResult,
    next_pause,
    passes_store_point,
    slots_of,
)
from ecosystem.runs.executors import QUEUED_AHEAD, RetryingProcessPool
from tests.ecosystem.evolve_fakes import reference_conception

BODIES = {1: "snake", 2: "gecko", 3: None}
"""Expected cost: snake (8 active joints) > gecko (6) > a body that does not develop."""
SECONDS_PER_EVALUATION = {1: 1.0, 2: 3.0, 3: 0.5}
BUDGET = 8


def _conception(individual_id: int) -> Conception:
    return reference_conception(individual_id, BODIES[individual_id])


@dataclasses.dataclass(frozen=True)
class _Pause:
    """Stands in for an infancy's pause: only its evaluations matter here."""

    evaluations: int


def _row(conception: Conception, evaluations: int) -> IndividualRow:
    return IndividualRow(
        id=conception.id, generation=0, slot=conception.slot, parents=(), born_at=0.0,
        finished_at=0.0, body_genome=conception.genotype_json[0], brain_genome="[]",
        learned_brain="[]", fitness=float(conception.id), initial_fitness=0.0,
        evaluations=evaluations, curve=(0.0,) * evaluations, reason="ok", wall_s=0.0,
        descriptors={}, terms={},
    )


def fake_part(conception: Conception, resume: LifeCheckpoint | None,
              pause_at: int | None) -> PartResult:
    """A life whose evaluations each take :data:`SECONDS_PER_EVALUATION` (of ``wall_s``)."""
    done = resume.evaluations if resume is not None else 0
    end = BUDGET if pause_at is None else pause_at
    assert done < end <= BUDGET
    if end == BUDGET:
        return _row(conception, end)
    return LifeCheckpoint(individual_id=conception.id, body_json=conception.genotype_json[0],
                          brain_json="[]", infancy=_Pause(end),  # type: ignore[arg-type]
                          wall_s=end * SECONDS_PER_EVALUATION[conception.id])


class _Parts:
    """Submits :func:`fake_part` to ``executor``; records every part and the most in flight."""

    def __init__(self, executor: Executor) -> None:
        self.executor = executor
        self.started: list[tuple[int, int]] = []
        self.in_flight = 0
        self.most_in_flight = 0
        self._lock = threading.Lock()

    def submit(self, conception: Conception, resume: LifeCheckpoint | None,
               pause_at: int | None) -> Future[PartResult]:
        with self._lock:
            self.started.append((conception.id, resume.evaluations if resume else 0))
            self.in_flight += 1
            self.most_in_flight = max(self.most_in_flight, self.in_flight)
        return self.executor.submit(self._run, conception, resume, pause_at)

    def _run(self, *args: Any) -> PartResult:
        time.sleep(0.002)
        with self._lock:
            self.in_flight -= 1
        return fake_part(*args)


def _lives(parts: _Parts, *, slots: int | None, store_every: int = 0,
           checkpoints: dict[int, LifeCheckpoint] | None = None
           ) -> tuple[list[IndividualRow], list[tuple[int, int]]]:
    rows: list[IndividualRow] = []
    stored: list[tuple[int, int]] = []
    ParallelLives(
        submit=parts.submit, budget=BUDGET, store_every=store_every, slots=slots,
        keep_checkpoint=lambda c: stored.append((c.individual_id, c.evaluations)),
        commit=rows.append,
    ).run([(_conception(i), (checkpoints or {}).get(i)) for i in BODIES])
    return rows, stored


def _pauses(budget: int, store_every: int) -> list[int]:
    pauses, done = [], 0
    while (pause := next_pause(done, budget=budget, store_every=store_every)) is not None:
        pauses.append(pause)
        done = pause
    return pauses


def test_parts_do_half_of_what_is_left_or_stop_at_a_multiple_of_the_store_interval() -> None:
    assert _pauses(12, 0) == [6, 9, 11]
    assert _pauses(12, 25) == [6, 9, 11]
    assert _pauses(12, 5) == [5, 9, 10, 11]
    assert _pauses(100, 25) == [25, 50, 75, 88, 94, 97, 99]
    assert _pauses(1, 0) == [] and _pauses(2, 0) == [1]
    assert [passes_store_point(a, b, 5) for a, b in [(3, 5), (5, 6), (6, 9), (9, 10)]] == [
        True, False, False, True]
    assert not passes_store_point(0, 12, 0)


def test_unstarted_lives_go_costliest_first_then_the_most_work_left() -> None:
    with ThreadPoolExecutor(max_workers=1) as pool:
        parts = _Parts(pool)
        rows, _ = _lives(parts, slots=1)
    # parts end at 4, 6, 7, 8; then work left = evaluations left x seconds per evaluation,
    # ties to the costlier body: gecko 12 s, then 6 s against snake's 4 s, ...
    assert parts.started == [(1, 0), (2, 0), (3, 0), (2, 4), (2, 6), (1, 4), (2, 7), (1, 6),
                             (3, 4), (1, 7), (3, 6), (3, 7)]
    assert sorted(row.id for row in rows) == [1, 2, 3]


@pytest.mark.parametrize("slots", [1, 2, 3, None])
def test_at_most_the_slots_run_and_every_life_ends_once(slots: int | None) -> None:
    with ThreadPoolExecutor(max_workers=4) as pool:
        parts = _Parts(pool)
        rows, _ = _lives(parts, slots=slots)
    assert parts.most_in_flight <= (slots or len(BODIES))
    assert sorted(row.id for row in rows) == [1, 2, 3]
    assert all(row.evaluations == BUDGET for row in rows)
    assert len(parts.started) == 3 * 4  # parts end at 4, 6, 7 and 8


def test_checkpoints_are_stored_only_past_a_multiple_of_the_interval() -> None:
    with ThreadPoolExecutor(max_workers=2) as pool:
        _, stored = _lives(_Parts(pool), slots=2, store_every=3)
    # parts stop at 3, 6, 7; the store gets those at 3 and 6 (8 is the end: a row)
    assert sorted(stored) == [(i, e) for i in (1, 2, 3) for e in (3, 6)]


def test_a_life_resumes_from_its_stored_checkpoint_with_its_measured_pace() -> None:
    stored = fake_part(_conception(3), None, 6)
    assert isinstance(stored, LifeCheckpoint)
    with ThreadPoolExecutor(max_workers=1) as pool:
        parts = _Parts(pool)
        _lives(parts, slots=1, store_every=4, checkpoints={3: stored})
    assert (3, 6) in parts.started and (3, 0) not in parts.started
    assert parts.started[:2] == [(1, 0), (2, 0)]  # unstarted lives first


def test_a_failing_part_raises_and_cancels_the_parts_not_started() -> None:
    def failing(conception: Conception, resume: LifeCheckpoint | None,
                pause_at: int | None) -> Future[PartResult]:
        future: Future[PartResult] = Future()
        if conception.id == 1:
            future.set_exception(RuntimeError("worker lost"))
        pending.append(future)
        return future

    pending: list[Future[PartResult]] = []
    with pytest.raises(RuntimeError, match="worker lost"):
        ParallelLives(submit=failing, budget=BUDGET, store_every=0, slots=None,
                      keep_checkpoint=lambda c: None, commit=lambda r: None,
                      ).run([(_conception(i), None) for i in BODIES])
    assert [f.cancelled() for f in pending] == [False, True, True]


def test_slots_are_the_pool_workers_and_one_queued() -> None:
    pool = RetryingProcessPool(3)
    try:
        assert slots_of(pool) == 3 + QUEUED_AHEAD
    finally:
        pool.shutdown()
    with ThreadPoolExecutor(max_workers=2) as threads:
        assert slots_of(threads) is None
