"""Leg design of paper 000 (sec. 6.3): SPSA on the six stick lengths, no simulation.

SPSA over the six stick lengths of :class:`bodies.locokit_leg.LegDesign` (unit-box coordinates
inside :class:`bodies.locokit_leg.LegLimits`), from the manual design, maximizing eq. 8. The
normalizing extremes (A_max, S_max, L_min) come from three separate runs that optimize one term
each (:func:`find_leg_extremes`), as the paper did.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from bodies.locokit_leg import (
    MANUAL_LEG,
    LegDesign,
    LegFitnessWeights,
    LegLimits,
    evaluate_leg,
)
from learners import make_learner
from learners.spsa import SpsaLearner

DEFAULT_LEG_LIMITS = LegLimits()


@dataclass(frozen=True, kw_only=True)
class LegSpsaSettings:
    """SPSA on the leg's six lengths, in unit-box coordinates (fractions of each stick's range).

    ``c = 0.025`` is the paper's perturbation (here 2.5 % of a stick's range, 1-4 mm);
    ``a = 0.05`` moves a length by 0.5 % of its range per 0.1 fitness-per-unit gradient;
    ``epsilon = 0.02`` caps a step at 2 % of the range. The paper does not give its gains for
    this run; these make its ~200-iteration budget enough to converge (Fig. 6).
    """

    iterations: int = 200
    a: float = 0.05
    c: float = 0.025
    epsilon: float = 0.02


DEFAULT_LEG_SPSA = LegSpsaSettings()
"""200 iterations with the unit-box gains above."""


@dataclass(frozen=True, kw_only=True)
class LegOptimization:
    """Result of one leg-design run: the start and end design, their evaluation, the curve."""

    start: LegDesign
    best: LegDesign
    start_fitness: float
    best_fitness: float
    curve: tuple[float, ...]
    """Fitness of the current design (SPSA's theta) after every iteration."""
    terms: dict[str, float] = field(default_factory=dict)


def optimize_leg(
    *,
    rng: np.random.Generator,
    start: LegDesign = MANUAL_LEG,
    objective: Callable[[LegDesign], float] | None = None,
    settings: LegSpsaSettings = LegSpsaSettings(),
    limits: LegLimits = DEFAULT_LEG_LIMITS,
    on_iteration: Callable[[], None] | None = None,
) -> LegOptimization:
    """SPSA over the six stick lengths from ``start``; ``objective`` defaults to eq. 8;
    ``on_iteration`` is called after every iteration (progress)."""
    weights = LegFitnessWeights()
    score = objective or (lambda design: evaluate_leg(design, weights, limits).fitness)
    low, high = limits.low_high()
    learner = make_learner(
        "spsa", x0=start.as_array(), bounds=(low, high), rng=rng,
        a=settings.a, c=settings.c, epsilon=settings.epsilon,
    )
    if not isinstance(learner, SpsaLearner):
        raise TypeError("the spsa learner must be learners.spsa.SpsaLearner")
    best, best_fitness = start, score(start)
    start_fitness = best_fitness
    curve: list[float] = []
    for _ in range(settings.iterations):
        candidates = learner.ask()
        learner.tell(candidates, [score(LegDesign.from_array(c)) for c in candidates])
        current = LegDesign.from_array(learner.theta)
        fitness = score(current)
        curve.append(fitness)
        if fitness > best_fitness:
            best, best_fitness = current, fitness
        if on_iteration is not None:
            on_iteration()
    evaluation = evaluate_leg(best, weights, limits)
    return LegOptimization(
        start=start, best=best, start_fitness=start_fitness, best_fitness=best_fitness,
        curve=tuple(curve),
        terms={"area_mm2": evaluation.area_mm2, "step_mm": evaluation.step_mm,
               "total_length_mm": evaluation.total_length_mm},
    )


def find_leg_extremes(
    *, rng: np.random.Generator, settings: LegSpsaSettings = LegSpsaSettings(),
    limits: LegLimits = DEFAULT_LEG_LIMITS, on_iteration: Callable[[], None] | None = None,
) -> dict[str, float]:
    """A_max, S_max and L_min of eq. 8 by three separate SPSA runs, one term each (sec. 6.3).

    Each run maximizes its term relative to the manual design's value (``A/A0``, ``S/S0``,
    ``L0/L``) subject to the same hard constraints (0 if broken).
    """
    reference = evaluate_leg(MANUAL_LEG, limits=limits)

    def term(name: str) -> Callable[[LegDesign], float]:
        def value(design: LegDesign) -> float:
            e = evaluate_leg(design, limits=limits)
            if not e.feasible:
                return 0.0
            if name == "area":
                return e.area_mm2 / reference.area_mm2
            if name == "step":
                return e.step_mm / reference.step_mm
            return reference.total_length_mm / e.total_length_mm
        return value

    runs = {name: optimize_leg(rng=rng, objective=term(name), settings=settings, limits=limits,
                               on_iteration=on_iteration)
            for name in ("area", "step", "length")}
    return {
        "area_max_mm2": runs["area"].best_fitness * reference.area_mm2,
        "step_max_mm": runs["step"].best_fitness * reference.step_mm,
        "length_min_mm": reference.total_length_mm / runs["length"].best_fitness,
    }


__all__ = [
    "DEFAULT_LEG_LIMITS",
    "DEFAULT_LEG_SPSA",
    "LegOptimization",
    "LegSpsaSettings",
    "find_leg_extremes",
    "optimize_leg",
]
