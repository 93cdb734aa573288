"""One evaluation, three ways to run it: in a world of its own, in a world the caller hands it,
and in the world a worker thread keeps between tasks. The outcomes are bit-identical, whatever
ran in that world before."""

from __future__ import annotations

import gc
import threading

import numpy as np
import pytest

import ecosystem.life.evaluation as evaluation
from bodies.library import reference_plan
from brains import make_brain
from ecosystem.life.evaluation import EvaluationTask, evaluate, evaluate_in_kept_world
from ecosystem.sim.episode import EpisodeSettings
from ecosystem.sim.pybullet_quiet import import_pybullet
from ecosystem.sim.world import World


def task(body: str, seed: int, seconds: float = 0.5) -> EvaluationTask:
    plan = reference_plan(body)
    brain = make_brain("cpg", plan)
    parameters = brain.initial_parameters(np.random.default_rng(seed))
    return EvaluationTask(plan=plan, brain=brain, parameters=parameters,
                          episode=EpisodeSettings(seconds=seconds))


TASKS = [task("gecko", 1), task("spider", 2), task("snake", 3, seconds=0.7), task("gecko", 4)]


def counted_worlds(monkeypatch: pytest.MonkeyPatch, module: object) -> list[World]:
    """The Worlds that ``module`` opens from now on (its ``World`` replaced by a counting one)."""
    opened: list[World] = []

    class CountedWorld(World):
        def __init__(self, *args, **kwargs) -> None:  # type: ignore[no-untyped-def]
            super().__init__(*args, **kwargs)
            opened.append(self)

    monkeypatch.setattr(module, "World", CountedWorld)
    return opened


def signature(outcome):  # type: ignore[no-untyped-def]
    return outcome.fitness, outcome.reason, tuple(sorted(outcome.terms.items()))


@pytest.fixture(scope="module")
def fresh():  # type: ignore[no-untyped-def]
    return [signature(evaluate(t)) for t in TASKS]


def test_a_world_handed_to_the_episodes_gives_their_fresh_outcomes(fresh) -> None:  # type: ignore[no-untyped-def]
    with World() as world:
        assert [signature(evaluate(t, world)) for t in TASKS] == fresh
        assert world.is_open


def test_a_thread_keeps_one_world_for_its_tasks_with_their_fresh_outcomes(  # type: ignore[no-untyped-def]
    fresh, monkeypatch: pytest.MonkeyPatch
) -> None:
    opened = counted_worlds(monkeypatch, evaluation)
    found: list[object] = []
    thread = threading.Thread(target=lambda: found.extend(
        signature(evaluate_in_kept_world(t)) for t in TASKS))
    thread.start()
    thread.join()
    assert found == fresh
    assert len(opened) == 1
    opened[0].close()
    other = threading.Thread(target=lambda: evaluate_in_kept_world(TASKS[0]))
    other.start()
    other.join()
    assert len(opened) == 2  # another thread, another world
    opened[1].close()


def test_a_threads_kept_world_disconnects_when_the_thread_ends() -> None:
    clients: list[int] = []

    def work() -> None:
        evaluate_in_kept_world(TASKS[0])
        clients.append(evaluation._KEPT.world.client)

    thread = threading.Thread(target=work)
    thread.start()
    thread.join()
    del thread
    gc.collect()
    pybullet = import_pybullet()
    assert not pybullet.isConnected(physicsClientId=clients[0])
