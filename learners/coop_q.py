"""Cooperative Q-learning of paper 002 (Barfoot, Earon, D'Eleuterio 2006, sec. 6-7).

Several agents (here: leg controllers) act at once and receive one shared reward. Agent ``i``
sees a discrete state ``s_i`` and picks an action ``a_i``; agents of one *group* share a
Q-table (the hexapod's left-right pairs: ``Q_f``, ``Q_c``, ``Q_r``). After the joint action the
world returns the reward ``r`` (the same for all), and every agent updates its group's table:

    r_max(s, a) <- max(r_max(s, a), r)
    Q(s, a)     <- r_max(s, a) + gamma * max_a' Q(s', a')

``r_max`` remembers the best reward ever earned by action ``a`` in state ``s`` (the others'
actions vary, so averaging would punish a good action for a partner's bad one). Both tables
start at 0 (``r_max`` at -inf until the first reward, then as above). Actions: with
probability ``p_explore`` a uniform action, else the greedy one (ties: the lowest action);
``p_explore`` falls linearly from ``explore_start`` at the first step to ``explore_end`` at the
last step of the budget (paper Fig. 6, bottom).

This module is pure: the environment (what the states are, how actions change them) is a
:class:`CoopQProblem`, and :class:`CoopQLearner` is an :class:`learners.online.OnlineLearner`
whose candidate for a window is the next *configuration* (every agent's next state, from
``problem.transition``). Episodes: every ``episode_steps`` steps the configuration is reset to
``problem.start`` (the next candidate is then the start itself, a window whose reward is not
learned from: the robot moving into its starting stance).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from learners.base import LearnerError
from learners.common import check_rng, parse_options, require

NAME = "coop-q"


@dataclass(frozen=True, kw_only=True)
class CoopQProblem:
    """The agents' world as the learner knows it.

    * ``groups``: agent -> group index (agents of a group share one Q-table);
    * ``n_states``: the size of each group's state space; ``n_actions``: actions per agent;
    * ``observe``: configuration -> per-agent state indices (ints, one per agent);
    * ``transition``: (configuration, per-agent actions) -> next configuration;
    * ``start``: the configuration an episode starts from.
    """

    groups: tuple[int, ...]
    n_states: tuple[int, ...]
    n_actions: int
    observe: Callable[[np.ndarray], np.ndarray]
    transition: Callable[[np.ndarray, np.ndarray], np.ndarray]
    start: np.ndarray


@dataclass(frozen=True, kw_only=True)
class CoopQOptions:
    """Paper 002 sec. 7: 300 episodes of 10 steps; gamma and the exploration schedule are ours."""

    episodes: int = 300
    episode_steps: int = 10
    gamma: float = 0.5
    explore_start: float = 0.5
    explore_end: float = 0.0

    def __post_init__(self) -> None:
        require(self.episodes >= 1, NAME, f"episodes must be >= 1, got {self.episodes}")
        require(self.episode_steps >= 1, NAME,
                f"episode_steps must be >= 1, got {self.episode_steps}")
        require(0.0 <= self.gamma < 1.0, NAME, f"gamma must be in [0, 1), got {self.gamma}")
        require(0.0 <= self.explore_end <= self.explore_start <= 1.0, NAME,
                "exploration needs 0 <= explore_end <= explore_start <= 1")

    @property
    def steps(self) -> int:
        return self.episodes * self.episode_steps


@dataclass(kw_only=True)
class CoopQLearner:
    """Cooperative Q-learning as an online learner (see the module doc)."""

    problem: CoopQProblem
    rng: np.random.Generator
    options: CoopQOptions = field(default_factory=CoopQOptions)
    steps_done: int = 0
    rewards: list[float] = field(default_factory=list)
    """The reward of every learning step, in order."""
    configurations: list[np.ndarray] = field(default_factory=list)
    """The configuration after every learning step."""

    def __post_init__(self) -> None:
        check_rng(NAME, self.rng)
        p = self.problem
        self.q = [np.zeros((n, p.n_actions)) for n in p.n_states]
        self.r_max = [np.full((n, p.n_actions), -np.inf) for n in p.n_states]
        self._configuration = np.asarray(p.start).copy()
        self._pending: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._resetting = True

    @property
    def done(self) -> bool:
        return self.steps_done >= self.options.steps and not self._resetting

    @property
    def exploration(self) -> float:
        """``p_explore`` of the next step."""
        o = self.options
        fraction = self.steps_done / max(1, o.steps - 1)
        return o.explore_start + (o.explore_end - o.explore_start) * min(1.0, fraction)

    def greedy_actions(self, states: np.ndarray) -> np.ndarray:
        """Each agent's greedy action in its state (ties: the lowest action)."""
        return np.array([int(np.argmax(self.q[g][s]))
                         for g, s in zip(self.problem.groups, states, strict=True)])

    def next_candidate(self) -> np.ndarray:
        if self.steps_done >= self.options.steps and not self._resetting:
            raise LearnerError("learner 'coop-q': the step budget is spent")
        if self._pending is not None:
            raise LearnerError("learner 'coop-q': observe the running window first")
        if self._resetting:
            self._configuration = np.asarray(self.problem.start).copy()
            return self._configuration.copy()
        states = np.asarray(self.problem.observe(self._configuration))
        actions = self.greedy_actions(states)
        explore = self.rng.random(len(actions)) < self.exploration
        actions = np.where(explore, self.rng.integers(0, self.problem.n_actions, len(actions)),
                           actions)
        following = np.asarray(self.problem.transition(self._configuration, actions))
        self._pending = (states, actions, following)
        return following.copy()

    def observe(self, reward: float) -> None:
        if self._resetting:
            self._resetting = False
            return
        if self._pending is None:
            raise LearnerError("learner 'coop-q': no window is under way")
        states, actions, following = self._pending
        self._pending = None
        self.update(states, actions, float(reward), np.asarray(self.problem.observe(following)))
        self._configuration = following
        self.steps_done += 1
        self.rewards.append(float(reward))
        self.configurations.append(following.copy())
        if self.steps_done % self.options.episode_steps == 0:
            self._resetting = self.steps_done < self.options.steps

    def update(self, states: np.ndarray, actions: np.ndarray, reward: float,
               next_states: np.ndarray) -> None:
        """The cooperative update of every agent's group table (module doc)."""
        gamma = self.options.gamma
        for group, s, a, s_next in zip(self.problem.groups, states, actions, next_states,
                                       strict=True):
            r_max = self.r_max[group]
            r_max[s, a] = max(r_max[s, a], reward)
            self.q[group][s, a] = r_max[s, a] + gamma * float(self.q[group][s_next].max())

    def policy(self) -> list[np.ndarray]:
        """Each group's greedy action per state (the learned lookup tables)."""
        return [np.argmax(q, axis=1) for q in self.q]


def make_coop_q(problem: CoopQProblem, rng: np.random.Generator, **options: object
                ) -> CoopQLearner:
    """A :class:`CoopQLearner`; LearnerError naming a bad option."""
    return CoopQLearner(problem=problem, rng=rng,
                        options=parse_options(NAME, CoopQOptions, options))


__all__ = ["CoopQLearner", "CoopQOptions", "CoopQProblem", "make_coop_q"]
