"""The population engine on fakes: schemes, determinism, resume after an interruption."""

from __future__ import annotations

import dataclasses
import itertools
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from ecosystem.experiment.config import EvolveConfig, PopulationConfig, config_to_toml
from ecosystem.experiment.run_rows import IndividualRow
from ecosystem.experiment.store import RunStore
from ecosystem.experiment.store_error import StoreError
from ecosystem.life.population import dies, diversity, evolve, survivors, total_births
from tests.ecosystem.evolve_fakes import FakeConceiver, fake_body, fake_live, fake_signature


def small_config(scheme: str = "plus", inheritance: str = "lamarckian") -> EvolveConfig:
    base = EvolveConfig()
    population = PopulationConfig(scheme=scheme, mu=4, offspring=4, generations=4, births=10,  # type: ignore[arg-type]
                                  tournament_size=0)
    experiment = dataclasses.replace(base.experiment, inheritance=inheritance, seed=7)  # type: ignore[arg-type]
    return dataclasses.replace(base, population=population, experiment=experiment)


def run(  # type: ignore[no-untyped-def]
    config: EvolveConfig, directory: Path, executor=None, live=fake_live
) -> list[IndividualRow]:
    if (directory / "run.sqlite").exists():
        store = RunStore.open(directory)
    else:
        store = RunStore.create(directory, config_toml=config_to_toml(config))
    with store:
        evolve(config, store, conceiver=FakeConceiver(config=config), live=live,
               executor=executor, signature=fake_signature)
        return store.individuals()


def essence(rows: list[IndividualRow]) -> list[tuple[object, ...]]:
    return [(r.id, r.generation, r.slot, r.parents, r.body_genome, r.brain_genome,
             r.learned_brain, r.fitness, r.curve) for r in rows]


@pytest.mark.parametrize("scheme", ["plus", "comma", "steady-state"])
def test_every_birth_is_stored_once_with_increasing_ids(scheme: str, tmp_path: Path) -> None:
    config = small_config(scheme)
    rows = run(config, tmp_path / "run")
    assert [r.id for r in rows] == list(range(1, total_births(config) + 1))
    assert all(len(r.parents) == 2 for r in rows[config.population.mu:])
    with RunStore.open(tmp_path / "run") as store:
        generations = store.generations()
    expected = config.population.generations if scheme != "steady-state" else 3  # 10 births / 4
    assert [g.generation for g in generations] == list(range(expected + 1))


def test_plus_scheme_best_never_decreases_and_improves(tmp_path: Path) -> None:
    config = small_config("plus")
    run(config, tmp_path / "run")
    with RunStore.open(tmp_path / "run") as store:
        best = [g.best for g in store.generations()]
    assert all(b2 >= b1 for b1, b2 in itertools.pairwise(best))
    assert best[-1] > best[0]


@pytest.mark.parametrize("scheme", ["plus", "steady-state"])
def test_same_seed_same_run_with_any_executor_and_worker_count(scheme: str,
                                                                tmp_path: Path) -> None:
    config = small_config(scheme)
    serial = run(config, tmp_path / "serial")
    for workers in (1, 3):
        with ThreadPoolExecutor(workers) as executor:
            threaded = run(config, tmp_path / f"threads-{workers}", executor=executor)
        assert essence(threaded) == essence(serial)
    other_seed = dataclasses.replace(config, experiment=dataclasses.replace(
        config.experiment, seed=8))
    assert essence(run(other_seed, tmp_path / "seed-8")) != essence(serial)


def test_a_store_of_another_run_is_refused_not_mixed(tmp_path: Path) -> None:
    config = small_config("plus")
    with pytest.raises(Crash):
        run(config, tmp_path / "run", live=crashing_live(5))
    other_seed = dataclasses.replace(config, experiment=dataclasses.replace(
        config.experiment, seed=8))
    with pytest.raises(StoreError, match="stored individual 1 differs"):
        run(other_seed, tmp_path / "run")
    with RunStore.open(tmp_path / "run") as store:
        assert len(store.individuals()) == 5


class Crash(Exception):
    pass


def crashing_live(limit: int):  # type: ignore[no-untyped-def]
    calls = {"n": 0}

    def live(conception, settings, executor=None, **_parts):  # type: ignore[no-untyped-def]
        calls["n"] += 1
        if calls["n"] > limit:
            raise Crash
        return fake_live(conception, settings, executor)

    return live


@pytest.mark.parametrize("scheme", ["plus", "comma", "steady-state"])
@pytest.mark.parametrize("limit", [2, 9, 13])
def test_resume_after_interruption_equals_uninterrupted(scheme: str, limit: int,
                                                         tmp_path: Path) -> None:
    config = small_config(scheme)
    reference = run(config, tmp_path / "reference")
    with pytest.raises(Crash):
        run(config, tmp_path / "killed", live=crashing_live(limit))
    with RunStore.open(tmp_path / "killed") as store:
        assert len(store.individuals()) == limit
    resumed = run(config, tmp_path / "killed")
    assert essence(resumed) == essence(reference)
    with RunStore.open(tmp_path / "killed") as a, RunStore.open(tmp_path / "reference") as b:
        stats = [(g.generation, g.best, g.mean, g.population) for g in a.generations()]
        assert stats == [(g.generation, g.best, g.mean, g.population) for g in b.generations()]


def test_lamarckian_and_baldwinian_runs_differ(tmp_path: Path) -> None:
    lamarck = run(small_config("plus", "lamarckian"), tmp_path / "l")
    baldwin = run(small_config("plus", "baldwinian"), tmp_path / "b")
    # The same initial population; the children inherit different brains.
    assert essence(lamarck[:4]) == essence(baldwin[:4])
    assert [r.brain_genome for r in lamarck[4:]] != [r.brain_genome for r in baldwin[4:]]
    # Lamarckian children start from learned brains: better born fitness on average.
    born_l = sum(r.initial_fitness for r in lamarck[4:]) / len(lamarck[4:])
    born_b = sum(r.initial_fitness for r in baldwin[4:]) / len(baldwin[4:])
    assert born_l > born_b


def row(id_: int, fitness: float) -> IndividualRow:
    return IndividualRow(id=id_, generation=0, slot=id_, parents=(), born_at=0.0,
                         finished_at=0.0, body_genome=f"[{id_}]", brain_genome="[]",
                         learned_brain="[]", fitness=fitness, initial_fitness=fitness,
                         evaluations=1, curve=(fitness,), reason="ok", wall_s=0.0,
                         descriptors={}, terms={})


def test_selection_rules() -> None:
    parents = [row(1, 5.0), row(2, 1.0)]
    children = [row(3, 3.0), row(4, 5.0), row(5, 0.0)]
    assert [r.id for r in survivors("plus", 2, parents, children)] == [1, 4]
    assert [r.id for r in survivors("comma", 2, parents, children)] == [3, 4]
    assert dies("worst", children).id == 5
    assert dies("oldest", children).id == 3
    assert dies("worst", [row(7, 1.0), row(6, 1.0)]).id == 6  # tie: the older dies


def test_diversity_is_zero_for_clones_and_one_for_disjoint_bodies() -> None:
    assert diversity([fake_body([1, 2]), fake_body([1, 2])], fake_signature) == 0.0
    assert diversity([fake_body([1, 2]), fake_body([2, 1])], fake_signature) == 1.0
    assert diversity([fake_body([1, 2]), fake_body([1, 3])], fake_signature) == 1.0 - 1.0 / 3.0


def test_random_streams_are_seed_sequence_spawns_per_generation_slot_and_subsystem() -> None:
    import numpy as np

    from ecosystem.life.individual import Stream, rng_for

    spawned = np.random.SeedSequence(11).spawn(3)[2].spawn(5)[4].spawn(3)[int(Stream.LEARNER)]
    expected = np.random.default_rng(spawned).random(4)
    assert rng_for(11, 2, 4, Stream.LEARNER).random(4).tolist() == expected.tolist()
    draws = {(g, s, k): rng_for(11, g, s, k).random()
             for g in range(2) for s in range(2) for k in Stream}
    assert len(set(draws.values())) == len(draws)  # every stream is its own
