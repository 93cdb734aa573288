"""The experiments of paper 002 with their defaults, each as one JSON-ready report (run by ``tol
hexapod`` and ``tol learn hexapod --brain ca``).

* :func:`automaton_experiment`: the pure automaton GA of sec. 4 (:mod:`.automaton`);
* :func:`tripod_experiment`: the hand-designed tripod's forward travel in one trial;
* :func:`walking_ga_experiment`: the GA on the simulated hexapod of sec. 5
  (:class:`WalkingGaSettings`: P 50, K 15, pm 0.05, 23 generations of 30-step trials);
* :func:`coop_q_experiment`: cooperative Q-learning of sec. 7 (:data:`COOP_Q_EPISODES`
  episodes of 10 steps).

``curve`` is the GA's best distance per generation or coop-Q's odometer per learning step (m),
``best_table`` the best or the learned table (usable as ``tol simulate hexapod --brain ca
--params``); ``rrd_path`` records that table's trial with its gait diagram.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ecosystem.studies.hexapod.automaton import AutomatonSettings, GenerationCallback

if TYPE_CHECKING:  # the simulation loads when an experiment runs, not with the defaults
    from ecosystem.life.persistent_life import LivedWindow
    from ecosystem.studies.hexapod.walking import WalkingGaProgress

COOP_Q_EPISODES = 300
"""Episodes of cooperative Q-learning (sec. 7)."""
AUTOMATON_STARTS: tuple[str, ...] = ("random", "phase-locking")
"""First generations of the automaton GA: random tables (the paper) or the hand-designed
phase-locking table and its mutants."""


@dataclass(frozen=True, kw_only=True)
class WalkingGaSettings:
    """The GA of sec. 5 on the simulated hexapod: generations, population P, kept K and the
    mutation rate pm."""

    generations: int = 23
    population: int = 50
    keep: int = 15
    mutation_rate: float = 0.05


def automaton_experiment(seed: int, *, generations: int = AutomatonSettings().generations,
                         start: str = "random", shaping: str = "stepping",
                         progress: GenerationCallback | None = None) -> dict[str, Any]:
    """Sec. 4: the GA on the fraction of initial configurations that reach the tripod, from
    ``start`` (one of :data:`AUTOMATON_STARTS`)."""
    from brains.ca_tables import phase_locking_table
    from ecosystem.studies.hexapod.automaton import evolve_tripod

    table = tuple(int(v) for v in phase_locking_table()) if start != "random" else ()
    settings = AutomatonSettings(generations=generations, start_table=table, shaping=shaping)
    result = evolve_tripod(settings, seed, progress=progress)
    return {"experiment": "automaton", "seed": seed, "start": start, "shaping": shaping,
            "tripod_fitness": result.best_fitness,
            "generation_reached": result.generation_reached,
            "first_tripod_generation": result.first_tripod_generation,
            "evaluations": result.evaluations,
            "wall_s": round(result.wall_s, 3), "best_per_generation": result.best_per_generation,
            "mean_per_generation": result.mean_per_generation,
            "best_table": [int(v) for v in result.best_table]}


def tripod_experiment() -> dict[str, Any]:
    """The hand-designed tripod's forward travel in one trial."""
    from bodies.library import reference_plan
    from brains.ca_tables import always_advance_table
    from ecosystem.studies.hexapod.walking import HexapodTrialSettings, trial_distance

    settings = HexapodTrialSettings()
    distance = trial_distance(reference_plan("hexapod"), always_advance_table(), settings)
    return {"experiment": "tripod", "distance_m": distance, "steps": settings.steps,
            "per_step_m": distance / settings.steps,
            "automaton_period_s": settings.automaton_period_s}


def walking_ga_experiment(
    seed: int, settings: WalkingGaSettings = WalkingGaSettings(), *,
    executor: Executor | None = None,
    progress: Callable[[WalkingGaProgress], None] | None = None, rrd_path: Path | None = None,
) -> dict[str, Any]:
    """Sec. 5: the GA on the simulated hexapod (same result on any ``executor``)."""
    from bodies.library import reference_plan
    from ecosystem.studies.hexapod.walking import (
        HexapodTrialSettings,
        evolve_walking,
        is_tripod_table,
    )
    walk = HexapodTrialSettings()
    result = evolve_walking(reference_plan("hexapod"), walk, seed,
                            generations=settings.generations, population=settings.population,
                            keep=settings.keep, mutation_rate=settings.mutation_rate,
                            executor=executor, progress=progress)
    if rrd_path is not None:
        _record(rrd_path, result.best_table, {"best_m": result.best_per_generation,
                                              "mean_m": result.mean_per_generation})
    return {"experiment": "ga", "seed": seed, "best_distance_m": result.best_distance_m,
            "best_is_tripod": is_tripod_table(result.best_table, walk),
            "evaluations": result.evaluations, "simulated_s": result.simulated_s,
            "wall_s": round(result.wall_s, 3), "curve": result.best_per_generation,
            "best_per_generation": result.best_per_generation,
            "mean_per_generation": result.mean_per_generation,
            "best_table": [int(v) for v in result.best_table]}


def coop_q_experiment(
    seed: int, *, episodes: int = COOP_Q_EPISODES, learner_options: Mapping[str, Any] = {},
    on_window: Callable[[LivedWindow], None] | None = None, rrd_path: Path | None = None,
) -> dict[str, Any]:
    """Sec. 7: cooperative Q-learning on the simulated hexapod, ``learner_options`` the other
    options of :mod:`learners.coop_q` (LearnerError naming a bad one)."""
    from bodies.library import reference_plan
    from ecosystem.studies.hexapod.walking import (
        HexapodTrialSettings,
        is_tripod_table,
        learn_coop_q,
        trial_distance,
    )
    plan, settings = reference_plan("hexapod"), HexapodTrialSettings()
    result = learn_coop_q(plan, settings, seed, on_window=on_window,
                          **{"episodes": episodes, **learner_options})
    odometer = result.odometer_m
    slope = cubic_slope(np.arange(1, len(odometer) + 1), odometer)
    if rrd_path is not None:
        _record(rrd_path, result.learned_table, {"odometer_m": list(odometer)})
    return {"experiment": "coop-q", "seed": seed, "odometer_m": float(odometer[-1]),
            "final_slope_m_per_step": float(slope[-1]),
            "learned_distance_m": trial_distance(plan, result.learned_table, settings),
            "learned_is_tripod": is_tripod_table(result.learned_table, settings),
            "windows": result.windows, "simulated_s": result.simulated_s,
            "wall_s": round(result.wall_s, 3), "curve": [float(v) for v in odometer],
            "slope_m_per_step": [float(v) for v in slope],
            "configurations": result.configurations.tolist(),
            "best_table": [int(v) for v in result.learned_table]}


def cubic_slope(steps: np.ndarray, odometer: np.ndarray) -> np.ndarray:
    """The derivative of a cubic fitted to the odometer (paper Fig. 6, middle), m per step
    (a lower degree for fewer than 4 steps)."""
    from numpy.polynomial import Polynomial

    fit = Polynomial.fit(steps, odometer, deg=min(3, len(steps) - 1))
    return np.asarray(fit.deriv()(steps), dtype=float)


def _record(path: Path, table: np.ndarray, curves: dict[str, list[float]]) -> None:
    from bodies.library import reference_plan
    from ecosystem.studies.hexapod.recording import record_trial
    from ecosystem.studies.hexapod.walking import HexapodTrialSettings

    record_trial(path, reference_plan("hexapod"), HexapodTrialSettings(), table, curves)


__all__ = [
    "AUTOMATON_STARTS",
    "COOP_Q_EPISODES",
    "WalkingGaSettings",
    "automaton_experiment",
    "coop_q_experiment",
    "cubic_slope",
    "tripod_experiment",
    "walking_ga_experiment",
]
