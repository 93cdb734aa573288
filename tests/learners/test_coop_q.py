"""Cooperative Q-learning (paper 002 sec. 6): the update on a toy problem with a known answer."""

from __future__ import annotations

import numpy as np
import pytest

from learners import LearnerError
from learners.coop_q import CoopQProblem, make_coop_q
from learners.online import OnlineLearner


def two_states(groups=(0,)) -> CoopQProblem:
    """Each agent is in state 0 or 1; action 1 switches, action 0 stays."""
    return CoopQProblem(
        groups=groups, n_states=(2,), n_actions=2,
        observe=lambda c: np.asarray(c), transition=lambda c, a: np.where(a == 1, 1 - c, c),
        start=np.zeros(len(groups), dtype=int),
    )


def reward(before: np.ndarray, after: np.ndarray) -> float:
    """1 for switching from 0 to 1, else 0."""
    return float(before[0] == 0 and after[0] == 1)


def live(learner, steps_reward=reward):
    previous = None
    while not learner.done:
        candidate = learner.next_candidate()
        learner.observe(0.0 if previous is None or learner._resetting
                        else steps_reward(previous, candidate))
        previous = candidate


def test_q_converges_to_the_known_values_of_the_two_state_problem():
    # V(0) = 1 + g V(1), V(1) = g V(0) with g = 0.5: V(0) = 4/3, V(1) = 2/3
    learner = make_coop_q(two_states(), np.random.default_rng(0), episodes=1,
                          episode_steps=2000, gamma=0.5, explore_start=1.0, explore_end=1.0)
    assert isinstance(learner, OnlineLearner)
    live(learner)
    q = learner.q[0]
    assert q[0, 1] == pytest.approx(4 / 3) and q[0, 0] == pytest.approx(2 / 3)
    assert q[1, 1] == pytest.approx(2 / 3) and q[1, 0] == pytest.approx(1 / 3)
    assert [list(p) for p in learner.policy()] == [[1, 1]]


def test_r_max_keeps_the_best_reward_a_state_action_earned():
    learner = make_coop_q(two_states(), np.random.default_rng(0), gamma=0.0)
    states, actions = np.array([0]), np.array([1])
    for r in (0.2, 1.0, -3.0):
        learner.update(states, actions, r, np.array([1]))
    assert learner.r_max[0][0, 1] == 1.0 and learner.q[0][0, 1] == 1.0


def test_agents_of_a_group_share_one_table():
    learner = make_coop_q(two_states(groups=(0, 0)), np.random.default_rng(0), gamma=0.0)
    learner.update(np.array([0, 1]), np.array([1, 0]), 0.5, np.array([1, 1]))
    assert learner.q[0][0, 1] == 0.5 and learner.q[0][1, 0] == 0.5


def test_episodes_restart_and_exploration_falls_linearly():
    learner = make_coop_q(two_states(), np.random.default_rng(0), episodes=3, episode_steps=4,
                          explore_start=0.6, explore_end=0.0)
    starts, explore = 0, []
    while not learner.done:
        resetting = learner._resetting
        learner.next_candidate()
        explore.append(learner.exploration)
        learner.observe(0.0)
        starts += resetting
    assert starts == 3 and learner.steps_done == 12
    assert explore[0] == pytest.approx(0.6) and learner.exploration == pytest.approx(0.0)
    with pytest.raises(LearnerError, match="budget"):
        learner.next_candidate()


def test_same_seed_same_learning():
    def run(seed):
        learner = make_coop_q(two_states(), np.random.default_rng(seed), episodes=5,
                              episode_steps=10)
        live(learner)
        return learner.rewards, [c.tolist() for c in learner.configurations]

    assert run(4) == run(4)
    assert run(4) != run(5)  # the seed is used
