"""One individual's life: project errors become a failed individual, any other error is a bug."""

from __future__ import annotations

import re

import numpy as np
import pytest

from bodies.library import reference_genome, reference_plan
from brains import make_brain
from ecosystem.experiment.config import BrainConfig, InfancyConfig, Inheritance, default_episode
from ecosystem.life import batch_evaluator, evaluation
from ecosystem.life.individual import Conception, LifeSettings, develop_body, live
from ecosystem.sim.episode import EpisodeSettings
from ecosystem.sim.errors import SimError
from genome.genotype import Genotype


def gecko_conception() -> Conception:
    brain = make_brain("cpg", reference_plan("gecko"))
    body = reference_genome("gecko")
    return Conception(
        id=1,
        generation=0,
        slot=0,
        parents=(),
        born_at=0.0,
        genotype=Genotype(body=body, brain=brain.random_genome(np.random.default_rng(0))),
        development=develop_body(body, BrainConfig()),
    )


def settings(inheritance: Inheritance) -> LifeSettings:
    return LifeSettings(
        root_seed=1,
        inheritance=inheritance,
        brain=BrainConfig(),
        infancy=InfancyConfig(evaluations=2),
        episode=EpisodeSettings(seconds=0.2),
    )


def raising(error: Exception):  # type: ignore[no-untyped-def]
    def evaluate(task: evaluation.EvaluationTask, world: object = None) -> None:
        raise error

    return evaluate


@pytest.mark.parametrize(
    ("inheritance", "module", "error"),
    [
        ("darwinian", evaluation, ValueError("operands could not be broadcast together")),
        ("lamarckian", batch_evaluator, RuntimeError("zip() argument 2 is shorter")),
    ],
)
def test_a_bug_in_a_life_propagates_out_of_live(
    monkeypatch: pytest.MonkeyPatch, inheritance: Inheritance, module: object, error: Exception
) -> None:
    monkeypatch.setattr(module, "evaluate", raising(error))
    with pytest.raises(type(error), match=re.escape(str(error))):
        live(gecko_conception(), settings(inheritance))


def test_a_project_error_in_a_life_is_a_failed_individual(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(evaluation, "evaluate", raising(SimError("the world blew up")))
    row = live(gecko_conception(), settings("darwinian"))
    assert row.fitness == 0.0 and row.curve == ()
    assert row.reason == "life: SimError: the world blew up"


def test_a_life_as_born_runs_the_born_brain() -> None:
    row = live(gecko_conception(), settings("darwinian"))
    assert row.reason == "ok" and row.evaluations == 1 and row.fitness > 0.0
    assert row.learned_brain == row.brain_genome


def test_the_default_episode_is_the_simulators_settings() -> None:
    assert default_episode() == EpisodeSettings(seconds=4.0)
