"""Evolution with ``[body] encoding = "cppn"``: the breeder conceives CPPN bodies for every brain
and inheritance mode, reproducibly; a short real run improves; bad configs name the key."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from brains import BRAIN_NAMES
from ecosystem.experiment.config import (
    BodyConfig,
    EvolveConfig,
    InfancyConfig,
    PopulationConfig,
    config_to_toml,
)
from ecosystem.experiment.store import IndividualRow, RunStore
from ecosystem.life.individual import embody, live
from ecosystem.life.population import evolve
from ecosystem.life.reproduction import Breeder
from genome.body_encoding import any_body_from_json
from genome.cppn_body import CppnBodyGenome

ROOT = Path(__file__).resolve().parents[2]
LEARNERS = {"cppn-cpg": "neat", "cppn-spline": "neat", "hyperneat": "neat"}


def cppn_config(
    brain: str = "cpg", inheritance: str = "lamarckian", **body: object
) -> EvolveConfig:
    base = EvolveConfig()
    return dataclasses.replace(
        base,
        experiment=dataclasses.replace(base.experiment, inheritance=inheritance, seed=3),  # type: ignore[arg-type]
        body=dataclasses.replace(base.body, encoding="cppn", **body),  # type: ignore[arg-type]
        brain=dataclasses.replace(base.brain, name=brain),
        infancy=dataclasses.replace(base.infancy, learner=LEARNERS.get(brain, "es")),
    )


def _row(conception, fitness: float) -> IndividualRow:  # type: ignore[no-untyped-def]
    return IndividualRow(
        id=conception.id, generation=conception.generation, slot=conception.slot,
        parents=conception.parents, born_at=0.0, finished_at=0.0,
        body_genome=conception.body_json, brain_genome=conception.brain_json,
        learned_brain=conception.brain_json, fitness=fitness, initial_fitness=fitness,
        evaluations=1, curve=(fitness,), reason="ok", wall_s=0.0, descriptors={}, terms={},
    )


@pytest.mark.parametrize("brain", BRAIN_NAMES)
@pytest.mark.parametrize("inheritance", ["darwinian", "lamarckian"])
def test_breeder_conceives_mobile_cppn_bodies_that_embody_with_every_brain(
    brain: str, inheritance: str
) -> None:
    config = cppn_config(brain, inheritance)
    breeder = Breeder(config=config)
    parents = [_row(breeder.conceive_random(individual_id=i, generation=0, slot=i), float(i))
               for i in range(3)]
    child = breeder.conceive_child(parents, individual_id=3, generation=1, slot=0)
    assert child == dataclasses.replace(
        breeder.conceive_child(parents, individual_id=3, generation=1, slot=0),
        born_at=child.born_at,
    )
    for conception in (*[_conception_of(p) for p in parents], child):
        body = any_body_from_json(conception.body_json)
        assert isinstance(body, CppnBodyGenome)
        assert body.limits.max_modules == config.body.max_modules
        assert embody(conception.body_json, conception.brain_json, config.brain).plan.active_joints


def _conception_of(row: IndividualRow):  # type: ignore[no-untyped-def]
    from ecosystem.life.individual import Conception

    return Conception(id=row.id, generation=row.generation, slot=row.slot, parents=row.parents,
                      born_at=0.0, body_json=row.body_genome, brain_json=row.brain_genome)


def test_a_short_cppn_body_evolution_improves_its_best(tmp_path: Path) -> None:
    base = cppn_config()
    config = dataclasses.replace(
        base,
        population=PopulationConfig(scheme="plus", mu=4, offspring=4, generations=3),
        infancy=InfancyConfig(learner="es", evaluations=3),
        episode=dataclasses.replace(base.episode, seconds=1.5, settle_s=0.5),
    )
    store = RunStore.create(tmp_path / "run", config_toml=config_to_toml(config))
    with store:
        evolve(config, store, conceiver=Breeder(config=config), live=live)
        generations = store.generations()
    assert generations[-1].best > generations[0].best


def test_shipped_cppn_experiment_differs_from_the_default_only_in_encoding_and_name() -> None:
    from ecosystem.experiment.config import load_config

    config = load_config(ROOT / "experiments" / "cppn_body.toml")
    default = EvolveConfig()
    assert config.body == dataclasses.replace(default.body, encoding="cppn")
    assert dataclasses.replace(config, experiment=default.experiment, body=default.body) == default
    assert BodyConfig().encoding == "tree"


def test_an_unknown_encoding_is_one_line_naming_the_key_and_exit_2(tmp_path: Path) -> None:
    import subprocess
    import sys

    path = tmp_path / "bad.toml"
    path.write_text('[body]\nencoding = "grammar"\n', encoding="utf-8")
    done = subprocess.run([sys.executable, "-m", "ecosystem.cli.main", "evolve", str(path),
                           "--run", str(tmp_path / "run")], capture_output=True, text=True,
                          check=False)
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1
    assert "key 'body.encoding' must be one of tree, cppn, got 'grammar'" in done.stderr
    assert not (tmp_path / "run").exists()
