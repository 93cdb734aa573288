"""Genotypes travel through a run as values: each body develops once per life, the breeder reads
parent values (never a stored row or JSON text), and what the store keeps reads back as the
genotype that was conceived."""

from __future__ import annotations

import dataclasses
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from ecosystem.experiment.config import (
    EvolveConfig,
    InfancyConfig,
    PopulationConfig,
    config_to_toml,
)
from ecosystem.experiment.store import RunStore
from ecosystem.life.individual import live
from ecosystem.life.inheritance import Parent
from ecosystem.life.population import evolve
from ecosystem.life.reproduction import Breeder
from genome.body_encoding import any_body_to_json
from genome.genotype import genotype_from_json


def small_config() -> EvolveConfig:
    base = EvolveConfig()
    return dataclasses.replace(
        base,
        experiment=dataclasses.replace(base.experiment, inheritance="lamarckian", seed=5),
        population=PopulationConfig(scheme="plus", mu=3, offspring=3, generations=1),
        body=dataclasses.replace(base.body, allow_immobile=True),
        infancy=InfancyConfig(learner="es", evaluations=2),
        episode=dataclasses.replace(base.episode, seconds=0.3, settle_s=0.1),
    )


def test_every_body_develops_once_per_life_and_the_store_reads_back_the_genotypes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import bodies.develop

    developed: Counter[str] = Counter()
    real_develop = bodies.develop.develop

    def counting_develop(genome, *args, **kwargs):  # type: ignore[no-untyped-def]
        developed[any_body_to_json(genome)] += 1
        return real_develop(genome, *args, **kwargs)

    monkeypatch.setattr(bodies.develop, "develop", counting_develop)
    config = small_config()
    with RunStore.create(tmp_path / "run", config_toml=config_to_toml(config)) as store, \
            ThreadPoolExecutor(max_workers=1) as pool:  # lives in parallel: ranked by cost
        evolve(config, store, conceiver=Breeder(config=config), live=live, executor=pool)
        rows = store.individuals()
    assert len(rows) == 6
    lived = Counter(row.body_genome for row in rows)
    assert {body: developed[body] for body in lived} == dict(lived)

    breeder = Breeder(config=config)
    for row in rows[:3]:
        conceived = breeder.conceive_random(individual_id=row.id, generation=0, slot=row.slot)
        assert genotype_from_json(row.body_genome, row.brain_genome) == conceived.genotype


def test_the_breeder_conceives_from_parent_values_without_reading_json(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import genome.body_encoding
    import genome.brain_genome

    config = small_config()
    breeder = Breeder(config=config)
    founders = [breeder.conceive_random(individual_id=i, generation=0, slot=i)
                for i in (1, 2)]
    parents = [Parent(id=c.id, genotype=c.genotype, fitness=float(c.id)) for c in founders]

    def no_json(*args: object, **kwargs: object) -> None:
        raise AssertionError("the breeder read JSON text")

    monkeypatch.setattr(genome.body_encoding, "any_body_from_json", no_json)
    monkeypatch.setattr(genome.brain_genome, "brain_genome_from_json", no_json)
    child = breeder.conceive_pair(parents[1], parents[0], individual_id=3, generation=1, slot=0)
    assert child.parents == (2, 1)
    again = breeder.conceive_pair(parents[1], parents[0], individual_id=3, generation=1, slot=0)
    assert child.genotype == again.genotype
    assert child.genotype != founders[0].genotype
    assert [p.genotype for p in parents] == [c.genotype for c in founders]  # parents unchanged
