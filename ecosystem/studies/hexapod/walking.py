"""The simulated hexapod walking with lookup tables (paper 002 sec. 5-7).

* :func:`trial_distance`: one trial of a binary table, ``steps`` automaton steps (the first
  moves the legs from the standing pose into the initial stance ``CBBCCB``), in a fresh world;
  the fitness is the forward (+x) travel of the core, metres (the paper's odometer, which
  measured net distance on the treadmill).
* :func:`evolve_walking`: the GA of sec. 5 (P = 50, K = 15, pm = 0.05, T = 30 steps, every
  individual from the same stance). Kept tables are not re-run: the simulation is
  deterministic (:class:`learners.table_ga.TableGA`). A generation's trials are independent:
  with an executor (:func:`ecosystem.runs.executors.open_executor`) they run on its workers,
  each in a fresh world, with the same distances as one after the other in one reused world.
* :func:`learn_coop_q`: cooperative Q-learning of sec. 7 (:mod:`learners.coop_q`) on the robot,
  driven by :func:`ecosystem.life.persistent_life.live_windows`: a window is one automaton step
  and its reward the forward progress; 300 episodes of 10 steps from ``BC BC BC`` (``BCCBBC`` in leg
  order ``FL FR CL CR RL RR``). Between episodes a reset window moves the legs into that stance
  (it runs, and counts in the simulated time, but is not learned from nor on the odometer).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, as_completed
from contextlib import AbstractContextManager, nullcontext
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bodies.plan import BodyPlan
from brains.automaton import LEG_TABLE, discretization, table_indices
from brains.ca import CaBrain
from ecosystem.life.persistent_life import LivedWindow, live_windows
from ecosystem.sim.episode import EpisodeSettings, Simulation, run_episode
from ecosystem.sim.world import World
from ecosystem.studies.hexapod.tripod import max_period, tripod_on_cycle, tripod_score
from learners import make_learner
from learners.coop_q import CoopQLearner, CoopQProblem, make_coop_q
from learners.table_ga import TableGA

COOP_Q_START = "BCCBBC"
"""Paper 002's episode start "BC BC BC" in leg order (tripod set 1 at B, set 2 at C)."""


@dataclass(frozen=True, kw_only=True)
class HexapodTrialSettings:
    """The trial: automaton period and steps, physics timing (1/240 s steps, 60 Hz control)."""

    automaton_period_s: float = 0.5
    steps: int = 30
    settle_s: float = 0.5
    timestep_s: float = 1.0 / 240.0
    steps_per_control: int = 4

    def brain(self, initial_states: str = "") -> CaBrain:
        return CaBrain(discretization="binary", automaton_period_s=self.automaton_period_s,
                       initial_states=initial_states)

    def episode(self, seconds: float | None = None) -> EpisodeSettings:
        span = self.steps * self.automaton_period_s if seconds is None else seconds
        return EpisodeSettings(seconds=span, settle_s=self.settle_s, timestep_s=self.timestep_s,
                               steps_per_control=self.steps_per_control)


def trial_distance(plan: BodyPlan, table: np.ndarray, settings: HexapodTrialSettings,
                   world: World | None = None) -> float:
    """Forward travel (m) of one trial of the binary ``table`` (0 if the physics failed)."""
    brain = settings.brain()
    outcome = run_episode(plan, brain.controller(table), settings.episode(), world=world)
    return float(outcome.terms["dx_m"]) if outcome.reason == "ok" else 0.0


def _final_window(table: np.ndarray, settings: HexapodTrialSettings, start: str) -> np.ndarray:
    from brains.automaton import run_automaton

    disc = discretization("binary")
    history = run_automaton(np.asarray(table), settings.brain(start).initial,
                            settings.steps + max_period(disc), disc)
    return history[settings.steps - 1:]


def is_tripod_table(table: np.ndarray, settings: HexapodTrialSettings, start: str = "") -> bool:
    """Whether the automaton of ``table`` is in the tripod gait at the end of a trial from
    ``start`` (default: the trial's stance)."""
    disc = discretization("binary")
    return bool(tripod_on_cycle(_final_window(table, settings, start), disc))


def tripod_likeness(table: np.ndarray, settings: HexapodTrialSettings, start: str = "") -> float:
    """:func:`~ecosystem.studies.hexapod.tripod.tripod_score` of the gait at the end of a
    trial: 1 for a tripod, less the further the gait is from one."""
    disc = discretization("binary")
    return float(tripod_score(_final_window(table, settings, start), disc))


@dataclass(frozen=True, kw_only=True)
class WalkingGaResult:
    seed: int
    best_distance_m: float
    best_table: np.ndarray
    best_per_generation: list[float]
    mean_per_generation: list[float]
    evaluations: int
    simulated_s: float
    wall_s: float


@dataclass(frozen=True, kw_only=True)
class WalkingGaProgress:
    """What a progress display needs after each finished trial of :func:`evolve_walking`."""

    trials_done: int
    trials_total: int
    generations_done: int
    best_m: float
    """The longest forward travel of the trials so far, m."""


def walking_ga_trials(generations: int, population: int, keep: int) -> int:
    """How many trials the GA runs: all P tables once, then the P - K children a generation."""
    return population + (generations - 1) * (population - keep)


def walking_ga_learner(seed: int, *, population: int = 50, keep: int = 15,
                       mutation_rate: float = 0.05) -> TableGA:
    """The GA of sec. 5 over binary tables, seeded; LearnerError for options out of range."""
    size = discretization("binary").table_size
    learner = make_learner("ga", x0=np.zeros(size), bounds=(np.zeros(size), np.ones(size)),
                           rng=np.random.default_rng(seed), population=population, keep=keep,
                           mutation_rate=mutation_rate)
    assert isinstance(learner, TableGA)
    return learner


def evolve_walking(plan: BodyPlan, settings: HexapodTrialSettings, seed: int, *, generations: int,
                   population: int = 50, keep: int = 15, mutation_rate: float = 0.05,
                   executor: Executor | None = None,
                   progress: Callable[[WalkingGaProgress], None] | None = None,
                   ) -> WalkingGaResult:
    """The GA of sec. 5 on the simulated hexapod; deterministic from ``seed``, whatever the
    ``executor`` (None: the trials run in this process); ``progress`` after every trial."""
    started = time.perf_counter()
    learner = walking_ga_learner(seed, population=population, keep=keep,
                                 mutation_rate=mutation_rate)
    total = walking_ga_trials(generations, population, keep)
    trials, best = 0, float("-inf")

    def finished(distance_m: float) -> None:
        nonlocal trials, best
        trials, best = trials + 1, max(best, distance_m)
        if progress is not None:
            progress(WalkingGaProgress(trials_done=trials, trials_total=total,
                                       generations_done=learner.generation, best_m=best))

    one_world: AbstractContextManager[World | None] = nullcontext(None) if executor else World(
        settings.episode().world, timestep_s=settings.timestep_s)  # reused by in-process trials
    with one_world as world:
        for _ in range(generations):
            batch = learner.ask()
            learner.tell(batch, trial_distances(plan, batch, settings, world=world,
                                                executor=executor, on_trial=finished))
    best_table = learner.best
    assert best_table is not None
    trial_s = settings.steps * settings.automaton_period_s + settings.settle_s
    return WalkingGaResult(
        seed=seed, best_distance_m=best_table.fitness, best_table=np.asarray(best_table.parameters),
        best_per_generation=[g.best for g in learner.history],
        mean_per_generation=[g.mean for g in learner.history],
        evaluations=learner.evaluations, simulated_s=learner.evaluations * trial_s,
        wall_s=time.perf_counter() - started,
    )


def trial_distances(plan: BodyPlan, tables: Sequence[np.ndarray], settings: HexapodTrialSettings, *,
                    world: World | None = None, executor: Executor | None = None,
                    on_trial: Callable[[float], None] | None = None) -> list[float]:
    """:func:`trial_distance` of every table, in order: on ``executor``'s workers (each trial in
    a fresh world), or in this process (in ``world`` if given); ``on_trial`` after each."""
    if executor is None:
        distances = []
        for table in tables:
            distances.append(trial_distance(plan, table, settings, world))
            if on_trial is not None:
                on_trial(distances[-1])
        return distances
    futures = [executor.submit(trial_distance, plan, np.asarray(t), settings) for t in tables]
    for future in as_completed(futures):
        if on_trial is not None:
            on_trial(future.result())
    return [future.result() for future in futures]


def hexapod_coop_q_problem(start: str = COOP_Q_START) -> CoopQProblem:
    """The hexapod as cooperative Q-learning sees it: legs, shared tables, binary actions."""
    disc = discretization("binary")
    offsets = np.array(disc.table_offsets())[list(LEG_TABLE)]
    following = disc.next_in_cycle()

    def observe(configuration: np.ndarray) -> np.ndarray:
        return table_indices(configuration, disc) - offsets

    def transition(configuration: np.ndarray, actions: np.ndarray) -> np.ndarray:
        return np.where(actions == 1, following[configuration], configuration)

    return CoopQProblem(groups=LEG_TABLE, n_states=disc.table_sizes(), n_actions=2,
                        observe=observe, transition=transition, start=disc.parse_states(start))


@dataclass
class _ConfigurationMoves:
    """Window controllers that move the legs from the last configuration to the next."""

    brain: CaBrain
    previous: np.ndarray

    def __call__(self, configuration: Any) -> Any:
        controller = self.brain.move_controller(self.previous, configuration)
        self.previous = np.asarray(configuration)
        return controller


@dataclass(frozen=True, kw_only=True)
class CoopQResult:
    seed: int
    rewards_m: list[float]
    configurations: np.ndarray
    """(steps, 6) leg states after every learning step."""
    learned_table: np.ndarray
    windows: int
    simulated_s: float
    wall_s: float
    explore: list[float] = field(default_factory=list)

    @property
    def odometer_m(self) -> np.ndarray:
        return np.cumsum(self.rewards_m)


def learn_coop_q(plan: BodyPlan, settings: HexapodTrialSettings, seed: int,
                 on_window: Callable[[LivedWindow], None] | None = None,
                 **options: Any) -> CoopQResult:
    """Cooperative Q-learning on the simulated hexapod (module doc); deterministic."""
    started = time.perf_counter()
    learner: CoopQLearner = make_coop_q(hexapod_coop_q_problem(), np.random.default_rng(seed),
                                        **options)
    brain = settings.brain(COOP_Q_START)
    moves = _ConfigurationMoves(brain=brain, previous=brain.initial)
    explore: list[float] = []

    def seen(window: LivedWindow) -> None:
        explore.append(learner.exploration)
        if on_window is not None:
            on_window(window)

    with Simulation(plan, settings.episode()) as simulation:
        windows = live_windows(simulation, learner, window_s=settings.automaton_period_s,
                               controller_for=moves, on_window=seen)
        simulated = simulation.time_s
    return CoopQResult(
        seed=seed, rewards_m=learner.rewards, configurations=np.array(learner.configurations),
        learned_table=np.concatenate(learner.policy()), windows=windows, simulated_s=simulated,
        wall_s=time.perf_counter() - started, explore=explore,
    )


__all__ = [
    "COOP_Q_START",
    "CoopQResult",
    "HexapodTrialSettings",
    "WalkingGaProgress",
    "WalkingGaResult",
    "evolve_walking",
    "hexapod_coop_q_problem",
    "is_tripod_table",
    "learn_coop_q",
    "trial_distance",
    "trial_distances",
    "tripod_likeness",
    "walking_ga_learner",
    "walking_ga_trials",
]
