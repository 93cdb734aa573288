"""The experiments of paper 003 on the simulated biped: learning a walking pattern with the
surrogate framework (Fig. 4) against hill climbing from a random and from the hand-tuned pattern
(Fig. 6), and the hand-tuned against the learned pattern (Table II).

Every evaluation is one 10-s episode of the walking engine with the ``walk`` fitness (eqs. 3-5),
from a fresh world. A learner's evaluation ends at a fall (``stop_at_fall``: its fitness is 0
whatever follows); Table II's episodes run their whole 10 s, since their speed and variances are
reported even for a pattern that falls. The surrogate learner's design, surface, argmax and
gradient ascent are deterministic (so is the simulation): it runs once, and its curve is the
same for every seed.
Hill climbing draws its neighbours (and, from a random start, the start) from the seed.
Each function returns JSON-able dicts (speeds in cm/s, variances in rad^2).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from bodies.library import reference_plan
from bodies.plan import BodyPlan
from brains import make_brain
from brains.walking_engine import FACTORS, HAND_TUNED, PAPER_LEARNED, WalkingEngineSpec
from ecosystem.runs.replicate_statistics import spread_json
from ecosystem.sim.episode import EpisodeSettings, run_episode
from ecosystem.sim.outcome import Outcome
from ecosystem.sim.world import World
from learners import make_learner

EPISODE = EpisodeSettings(seconds=10.0, fitness="walk")
"""The paper's evaluation: 10 s, fitness ``walk`` (alpha 0.8, beta 0.5)."""


@dataclass(frozen=True, kw_only=True)
class LearningBudget:
    """How long the learners run (evaluations of 10 s each)."""

    surrogate_evaluations: int = 50
    hillclimb_evaluations: int = 200
    """Hill climbing's budget; a run stops early once it has passed 50 evaluations and
    reached the surrogate's fitness after ``reference_evaluations``."""
    reference_evaluations: int = 30
    seeds: int = 5
    first_seed: int = 0


class Evaluator:
    """Patterns -> outcomes of the walk fitness on the biped, in one reused world: whole
    episodes (:meth:`outcome`), or the learners' fitness, ending at a fall (:meth:`fitness`)."""

    def __init__(self, settings: EpisodeSettings = EPISODE,
                 on_evaluation: Callable[[int, float], None] | None = None) -> None:
        """``on_evaluation(count, fitness)`` is called after every evaluation (progress)."""
        self.plan: BodyPlan = reference_plan("biped")
        brain = make_brain("walking-engine", self.plan)
        assert isinstance(brain, WalkingEngineSpec)
        self.brain = brain
        self.settings = settings
        self._world = World(settings.world, timestep_s=settings.timestep_s)
        self.count = 0
        self.on_evaluation = on_evaluation

    def outcome(self, pattern: np.ndarray, *, stop_at_fall: bool = False) -> Outcome:
        """The episode of ``pattern``, whole, or ended at a fall (the same fitness)."""
        self.count += 1
        controller = self.brain.controller(np.asarray(pattern, dtype=float))
        settings = replace(self.settings, stop_at_fall=stop_at_fall)
        outcome = run_episode(self.plan, controller, settings, world=self._world)
        if self.on_evaluation is not None:
            self.on_evaluation(self.count, float(outcome.fitness))
        return outcome

    def fitness(self, pattern: np.ndarray) -> float:
        """The walk fitness of ``pattern``, from an episode that ends at a fall."""
        return float(self.outcome(pattern, stop_at_fall=True).fitness)

    def close(self) -> None:
        self._world.close()

    def __enter__(self) -> Evaluator:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def pattern_report(evaluator: Evaluator, pattern: np.ndarray) -> dict[str, Any]:
    """Table II's columns for one pattern: the factors, speed, variances, stability, fitness."""
    outcome = evaluator.outcome(pattern)
    terms = outcome.terms
    return {
        "pattern": dict(zip(FACTORS, (float(v) for v in pattern), strict=True)),
        "fitness": float(outcome.fitness),
        "speed_cm_s": float(terms["forward_speed_cm_s"]),
        "sigma_fb_rad2": float(terms["sigma_fb_rad2"]),
        "sigma_lr_rad2": float(terms["sigma_lr_rad2"]),
        "stability": float(terms["stability"]),
        "fallen": bool(terms["fallen"]),
        "sideways_drift_m": float(terms["dy_m"]),
    }


def learning_curve(
    evaluate: Callable[[np.ndarray], float],
    learner_name: str,
    *,
    x0: np.ndarray,
    bounds: tuple[np.ndarray, np.ndarray],
    seed: int,
    evaluations: int,
    stop: Callable[[list[float]], bool] | None = None,
) -> tuple[list[float], np.ndarray]:
    """(fitness of every evaluation in order, best pattern) of one learner run.

    Batches are evaluated whole (a learner must be told all it asked); the curve and the best
    pattern keep the first ``evaluations`` of them.
    """
    learner = make_learner(learner_name, x0=x0, bounds=bounds, rng=np.random.default_rng(seed))
    curve: list[float] = []
    patterns: list[np.ndarray] = []
    while len(curve) < evaluations and not (stop is not None and stop(curve)):
        batch = learner.ask()
        values = [evaluate(candidate) for candidate in batch]
        learner.tell(batch, values)
        curve.extend(values)
        patterns.extend(np.asarray(candidate, dtype=float) for candidate in batch)
    curve, patterns = curve[:evaluations], patterns[:evaluations]
    return curve, patterns[int(np.argmax(curve))]


def best_so_far(curve: list[float]) -> list[float]:
    return [float(v) for v in np.maximum.accumulate(np.asarray(curve, dtype=float))]


def first_reaching(curve: list[float], target: float) -> int | None:
    """The 1-based evaluation at which the best so far first reaches ``target`` (None: never)."""
    hits = np.flatnonzero(np.maximum.accumulate(np.asarray(curve)) >= target - 1e-12)
    return int(hits[0]) + 1 if hits.size else None


def surrogate_run(evaluator: Evaluator, budget: LearningBudget) -> dict[str, Any]:
    """The surrogate framework once (deterministic): curve, converged pattern and fitness."""
    low, high = evaluator.brain.bounds()
    curve, best = learning_curve(
        evaluator.fitness, "surrogate", x0=np.asarray(HAND_TUNED), bounds=(low, high), seed=0,
        evaluations=budget.surrogate_evaluations,
    )
    track = best_so_far(curve)
    final = track[-1]
    return {
        "curve": curve,
        "best_so_far": track,
        "best_pattern": best.tolist(),
        "best_fitness": final,
        "fitness_at_reference": track[min(budget.reference_evaluations, len(track)) - 1],
        "evaluations_to_99_percent": first_reaching(curve, final - 0.01 * abs(final)),
    }


def hillclimb_runs(
    evaluator: Evaluator, budget: LearningBudget, target: float, start: str
) -> list[dict[str, Any]]:
    """Hill climbing from ``start`` (``"random"`` or ``"hand-tuned"``) for every seed."""
    low, high = evaluator.brain.bounds()
    runs = []
    for seed in range(budget.first_seed, budget.first_seed + budget.seeds):
        rng = np.random.default_rng([seed, 3])
        x0 = rng.uniform(low, high) if start == "random" else np.asarray(HAND_TUNED)

        def stop(curve: list[float]) -> bool:
            return len(curve) >= 50 and max(curve) >= target - 1e-12

        curve, best = learning_curve(
            evaluator.fitness, "hillclimb", x0=x0, bounds=(low, high), seed=seed,
            evaluations=budget.hillclimb_evaluations, stop=stop,
        )
        track = best_so_far(curve)
        runs.append({
            "seed": seed,
            "start": x0.tolist(),
            "curve": curve,
            "best_so_far": track,
            "fitness_at_50": track[min(50, len(track)) - 1],
            "evaluations_to_target": first_reaching(curve, target),
            "best_pattern": best.tolist(),
            "evaluations_run": len(curve),
        })
    return runs


def compare_learners(
    budget: LearningBudget = LearningBudget(),
    on_evaluation: Callable[[int, float], None] | None = None,
) -> dict[str, Any]:
    """Figs. 4 and 6 and Table II in simulation (module doc); ``on_evaluation(count,
    fitness)`` after every episode."""
    with Evaluator(on_evaluation=on_evaluation) as evaluator:
        surrogate = surrogate_run(evaluator, budget)
        target = surrogate["fitness_at_reference"]
        climbs = {start: hillclimb_runs(evaluator, budget, target, start)
                  for start in ("random", "hand-tuned")}
        table = {
            "hand-tuned": pattern_report(evaluator, np.asarray(HAND_TUNED)),
            "surrogate": pattern_report(evaluator, np.asarray(surrogate["best_pattern"])),
            "paper-learned": pattern_report(evaluator, np.asarray(PAPER_LEARNED)),
        }
        evaluations = evaluator.count
    return {
        "budget": budget.__dict__,
        "episode_s": EPISODE.seconds,
        "surrogate": surrogate,
        "target_fitness": target,
        "hillclimb": {start: {"runs": runs, "summary": _climb_summary(runs, budget)}
                      for start, runs in climbs.items()},
        "table_ii": table,
        "evaluations": evaluations,
    }


def _climb_summary(runs: list[dict[str, Any]], budget: LearningBudget) -> dict[str, Any]:
    reached = [r["evaluations_to_target"] for r in runs]
    censored = [budget.hillclimb_evaluations + 1 if r is None else r for r in reached]
    return {
        "fitness_at_50": spread_json([r["fitness_at_50"] for r in runs]),
        "evaluations_to_target": spread_json([float(v) for v in censored]),
        "reached_target": sum(r is not None for r in reached),
        "runs": len(runs),
        "reached_by_50": sum(r is not None and r <= 50 for r in reached),
        "reached_by_3x_reference": sum(
            r is not None and r <= 3 * budget.reference_evaluations for r in reached
        ),
    }


__all__ = [
    "EPISODE",
    "Evaluator",
    "LearningBudget",
    "best_so_far",
    "compare_learners",
    "first_reaching",
    "hillclimb_runs",
    "learning_curve",
    "pattern_report",
    "surrogate_run",
]
