"""Infancy with real episodes (short ones): learning improves on the born gait, progress is
reported per evaluation, resume equals an uninterrupted run, CPPN brains learn through neat,
RL PoWER grows spline brains. (Worker-count independence: test_cli_learn.py.)"""

from __future__ import annotations

import pytest

from bodies.library import reference_plan
from brains import make_brain
from ecosystem.life.infancy import learn, learn_part
from ecosystem.life.learner_setup import prepare_infancy
from ecosystem.life.learning import InfancyCheckpoint
from ecosystem.sim.episode import EpisodeSettings

EPISODE = EpisodeSettings(seconds=2.0)


@pytest.fixture(scope="module")
def gecko():  # type: ignore[no-untyped-def]
    return reference_plan("gecko")


def cpg_setup(plan, learner: str, seed: int = 1):  # type: ignore[no-untyped-def]
    return prepare_infancy(learner, make_brain("cpg", plan), seed=seed)


@pytest.mark.parametrize("learner", ["cmaes", "es"])
def test_learning_improves_on_the_born_gait(gecko, learner: str) -> None:  # type: ignore[no-untyped-def]
    setup = cpg_setup(gecko, learner)
    result = learn(gecko, setup.brain, setup.learner, evaluations=10, episode=EPISODE,
                   initial=setup.initial)
    assert result.evaluations == len(result.curve) == 10
    assert result.curve[0] == result.initial_fitness
    assert result.best_fitness == max(result.curve) > result.initial_fitness
    assert result.best_outcome is not None
    assert result.best_outcome.fitness == result.best_fitness


def test_progress_reports_every_evaluation(gecko) -> None:  # type: ignore[no-untyped-def]
    events = []
    setup = cpg_setup(gecko, "es")
    learn(gecko, setup.brain, setup.learner, evaluations=3, episode=EpisodeSettings(seconds=1.0),
          progress=events.append, initial=setup.initial)
    assert [e.evaluations_done for e in events] == [1, 2, 3]
    assert all(e.evaluations_total == 3 for e in events)
    assert events[-1].best_fitness >= events[0].best_fitness


def test_resumed_infancy_equals_an_uninterrupted_one(gecko) -> None:  # type: ignore[no-untyped-def]
    episode = EpisodeSettings(seconds=0.5)
    setup = cpg_setup(gecko, "spsa", seed=2)
    whole = learn(gecko, setup.brain, setup.learner, evaluations=5, episode=episode,
                  initial=setup.initial)
    paused = cpg_setup(gecko, "spsa", seed=2)
    pause = learn_part(gecko, paused.brain, paused.learner, evaluations=5, episode=episode,
                       initial=paused.initial, pause_at=1)
    assert isinstance(pause, InfancyCheckpoint)
    assert pause.evaluations == 3  # born + one SPSA pair
    assert pause.best_outcome is not None and pause.best_outcome.fitness == pause.best_fitness
    fresh = cpg_setup(gecko, "spsa", seed=2)
    resumed = learn(gecko, fresh.brain, fresh.learner, evaluations=5, episode=episode,
                    initial=fresh.initial, resume=pause)
    assert resumed.curve == whole.curve
    assert resumed.best_fitness == whole.best_fitness
    assert resumed.best_outcome is not None
    assert resumed.best_outcome.fitness == whole.best_fitness


def test_cppn_brain_learns_through_neat(gecko) -> None:  # type: ignore[no-untyped-def]
    brain = make_brain("cppn-cpg", gecko)
    setup = prepare_infancy("neat", brain, seed=1, options={"population_size": 4})
    result = learn(gecko, setup.brain, setup.learner, evaluations=8,
                   episode=EpisodeSettings(seconds=1.0), initial=setup.initial)
    assert result.evaluations == 8
    assert result.best_fitness == max(result.curve)
    assert brain.express(result.best_parameters).shape == (brain.direct.n_parameters,)


def test_rl_power_grows_the_splines_of_a_spline_brain(gecko) -> None:  # type: ignore[no-untyped-def]
    brain = make_brain("spline", gecko)
    joints = len(gecko.active_joints)
    setup = prepare_infancy("power", brain, seed=1, evaluations=10)  # grow after every evaluation
    assert setup.brain.n_parameters == 3 * joints  # Revolve's 3 initial control points
    result = learn(gecko, setup.brain, setup.learner, evaluations=3,
                   episode=EpisodeSettings(seconds=0.5), initial=setup.initial)
    assert result.evaluations == 3
    assert len(setup.learner.ask()[0]) == (3 + 3) * joints  # one more point per evaluation
    assert len(result.best_parameters) % joints == 0


def test_one_candidate_batches_never_start_the_pool(gecko) -> None:  # type: ignore[no-untyped-def]
    from ecosystem.runs.executors import RetryingProcessPool

    setup = cpg_setup(gecko, "es")
    alone = learn(gecko, setup.brain, setup.learner, evaluations=3,
                  episode=EpisodeSettings(seconds=0.5), initial=setup.initial)
    with RetryingProcessPool(2) as pool:
        again = cpg_setup(gecko, "es")
        pooled = learn(gecko, again.brain, again.learner, evaluations=3,
                       episode=EpisodeSettings(seconds=0.5), initial=again.initial,
                       executor=pool)
        assert not pool.started  # the (1+1)-ES asks one candidate at a time
    assert pooled.curve == alone.curve


def test_an_infancys_episodes_share_one_world_closed_at_its_end(  # type: ignore[no-untyped-def]
    gecko, monkeypatch: pytest.MonkeyPatch
) -> None:
    """One physics client for a whole infancy in this process, and the same curve as episodes
    that each open a world of their own (every episode resets the shared one)."""
    import ecosystem.life.batch_evaluator as batch_evaluator
    from ecosystem.life.evaluation import EvaluationTask, evaluate
    from tests.ecosystem.life.test_evaluation import counted_worlds

    opened = counted_worlds(monkeypatch, batch_evaluator)
    episode = EpisodeSettings(seconds=0.5)
    setup = cpg_setup(gecko, "cmaes", seed=3)
    result = learn(gecko, setup.brain, setup.learner, evaluations=20, episode=episode,
                   initial=setup.initial, progress=lambda _: None)
    assert len(opened) == 1 and not opened[0].is_open
    again = cpg_setup(gecko, "cmaes", seed=3)  # the same loop, each episode in a fresh world
    fresh = [evaluate(EvaluationTask(plan=gecko, brain=again.brain, parameters=again.initial,
                                     episode=episode)).fitness]
    while len(fresh) < 20:
        batch = list(again.learner.ask())[: 20 - len(fresh)]
        fitness = [evaluate(EvaluationTask(plan=gecko, brain=again.brain, parameters=c,
                                           episode=episode)).fitness for c in batch]
        fresh += fitness
        if len(fresh) < 20:
            again.learner.tell(batch, fitness)
    assert list(result.curve) == fresh
