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
from ecosystem.experiment.store import RunStore
from ecosystem.life.individual import develop_body, embody, live
from ecosystem.life.inheritance import Parent
from ecosystem.life.population import evolve
from ecosystem.life.reproduction import Breeder
from genome.cppn_body import CppnBodyGenome

ROOT = Path(__file__).resolve().parents[3]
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


@pytest.mark.parametrize("brain", BRAIN_NAMES)
@pytest.mark.parametrize("inheritance", ["darwinian", "lamarckian"])
def test_breeder_conceives_mobile_cppn_bodies_that_embody_with_every_brain(
    brain: str, inheritance: str
) -> None:
    config = cppn_config(brain, inheritance)
    breeder = Breeder(config=config)
    founders = [breeder.conceive_random(individual_id=i, generation=0, slot=i) for i in range(3)]
    parents = [Parent(id=c.id, genotype=c.genotype, fitness=float(c.id)) for c in founders]
    child = breeder.conceive_child(parents, individual_id=3, generation=1, slot=0)
    again = breeder.conceive_child(parents, individual_id=3, generation=1, slot=0)
    assert child == dataclasses.replace(again, born_at=child.born_at)
    assert child.genotype_json == again.genotype_json
    for conception in (*founders, child):
        body = conception.genotype.body
        assert isinstance(body, CppnBodyGenome)
        assert body.limits.max_modules == config.body.max_modules
        assert embody(conception.genotype, conception.development).plan.active_joints
        assert embody(conception.genotype, develop_body(body, config.brain)).plan.active_joints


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
