"""The order in which a generation's lives start: costliest first, results unchanged."""

from __future__ import annotations

import dataclasses
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

from ecosystem.experiment.config import EvolveConfig, PopulationConfig, config_to_toml
from ecosystem.experiment.run_rows import IndividualRow
from ecosystem.experiment.store import RunStore
from ecosystem.life.individual import Conception
from ecosystem.life.parallel_lives import expected_cost
from ecosystem.life.population import evolve
from tests.ecosystem.evolve_fakes import fake_live, fake_signature, reference_conception

BODIES = {1: "snake", 2: "gecko", 3: None, 4: "spider"}
"""Id -> body: snake (8 active joints, 17 modules), gecko (6, 13), none (a body that does not
develop), spider (8, 17)."""


def _conception(individual_id: int) -> Conception:
    return reference_conception(individual_id, BODIES[individual_id])


@dataclasses.dataclass(frozen=True)
class ReferenceBodies:
    """Generation 0 only: the bodies of :data:`BODIES`."""

    def conceive_random(self, *, individual_id: int, generation: int, slot: int) -> Conception:
        return _conception(individual_id)

    def conceive_child(self, *args: Any, **kwargs: Any) -> Conception:
        raise AssertionError("no children in a run of generation 0 only")


class OrderRecordingPool(ThreadPoolExecutor):
    """One thread; remembers the id of each conception submitted, in order."""

    def __init__(self) -> None:
        super().__init__(max_workers=1)
        self.order: list[int] = []

    def submit(self, fn: Any, /, *args: Any, **kwargs: Any) -> Future[Any]:
        self.order.append(args[0].id)
        return super().submit(fn, *args, **kwargs)


def _run(directory: Path, executor: ThreadPoolExecutor | None) -> list[IndividualRow]:
    base = EvolveConfig()
    config = dataclasses.replace(base, population=PopulationConfig(mu=4, offspring=4,
                                                                   generations=0))
    with RunStore.create(directory, config_toml=config_to_toml(config)) as store:
        evolve(config, store, conceiver=ReferenceBodies(), live=fake_live,
               executor=executor, signature=fake_signature)
        return store.individuals()


def test_expected_cost_counts_active_joints_then_modules() -> None:
    costs = {i: expected_cost(_conception(i)) for i in BODIES}
    assert costs == {1: (8, 17), 2: (6, 13), 3: (0, 0), 4: (8, 17)}


def test_lives_start_costliest_first_ties_by_id_and_results_do_not_depend_on_it(
    tmp_path: Path,
) -> None:
    with OrderRecordingPool() as pool:
        parallel = _run(tmp_path / "pool", pool)
    assert pool.order == [1, 4, 2, 3]
    here = _run(tmp_path / "here", None)
    assert [(r.id, r.fitness, r.curve) for r in parallel] == [
        (r.id, r.fitness, r.curve) for r in here]
