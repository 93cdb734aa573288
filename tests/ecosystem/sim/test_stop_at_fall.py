"""Episodes of the ``walk`` fitness that end at a fall (paper 003's biped): the same fitness as
the whole episode, fallen or not, in less simulated time; refused for another fitness."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from bodies.library import reference_plan
from brains import make_brain
from brains.walking_engine import HAND_TUNED, PAPER_LEARNED
from ecosystem.sim.episode import EpisodeSettings, run_episode
from ecosystem.sim.errors import SimError
from ecosystem.sim.outcome import Outcome
from ecosystem.sim.world import World
from ecosystem.studies.biped.experiments import EPISODE, Evaluator


def _patterns() -> list[np.ndarray]:
    """The hand-tuned pattern (stays up), the paper's learned one (falls) and random ones (of
    seed 0, some fall)."""
    brain = make_brain("walking-engine", reference_plan("biped"))
    low, high = brain.bounds()
    rng = np.random.default_rng(0)
    return [np.asarray(HAND_TUNED), np.asarray(PAPER_LEARNED)] + [
        rng.uniform(low, high) for _ in range(4)]


@pytest.fixture(scope="module")
def episodes() -> list[tuple[Outcome, Outcome]]:
    """(whole episode, episode ended at the fall) of every pattern, in one reused world."""
    plan = reference_plan("biped")
    brain = make_brain("walking-engine", plan)
    stopping = replace(EPISODE, stop_at_fall=True)
    pairs = []
    with World(EPISODE.world, timestep_s=EPISODE.timestep_s) as world:
        for pattern in _patterns():
            whole = run_episode(plan, brain.controller(pattern), EPISODE, world=world)
            stopped = run_episode(plan, brain.controller(pattern), stopping, world=world)
            pairs.append((whole, stopped))
    return pairs


def test_both_kinds_of_episode_are_among_the_patterns(episodes):
    fallen = [whole.terms["fallen"] for whole, _ in episodes]
    assert fallen[:2] == [0.0, 1.0] and 2 <= sum(fallen) < len(fallen)


def test_the_fitness_is_the_whole_episodes_fallen_or_not(episodes):
    for whole, stopped in episodes:
        assert stopped.fitness == whole.fitness and stopped.reason == whole.reason == "ok"
        assert stopped.terms["fallen"] == whole.terms["fallen"]


def test_a_fallen_episode_ends_soon_after_the_fall_and_a_standing_one_is_unchanged(episodes):
    for whole, stopped in episodes:
        if whole.terms["fallen"]:
            assert stopped.fitness == 0.0
            assert 0.0 < stopped.seconds_simulated < whole.seconds_simulated == EPISODE.seconds
            assert stopped.terms["duration_s"] == stopped.seconds_simulated
            assert stopped.times_s[-1] == pytest.approx(stopped.seconds_simulated)
        else:
            assert stopped.terms == whole.terms
            assert np.array_equal(stopped.base_positions_m, whole.base_positions_m)


def test_the_biped_evaluator_scores_as_the_whole_episode():
    pattern = np.asarray(PAPER_LEARNED)
    seen: list[float] = []
    with Evaluator(on_evaluation=lambda _, fitness: seen.append(fitness)) as evaluator:
        assert evaluator.fitness(pattern) == evaluator.outcome(pattern).fitness == 0.0
        assert evaluator.outcome(pattern).seconds_simulated == EPISODE.seconds  # Table II's
    assert seen == [0.0, 0.0, 0.0]


def test_stopping_at_a_fall_needs_the_walk_fitness():
    with pytest.raises(SimError, match="stop_at_fall needs fitness 'walk'"):
        EpisodeSettings(fitness="speed", stop_at_fall=True)
