"""A robot living in the arena: its genotype, its body and brain, its learning and its fitness.

Life of a resident (all times simulated seconds):

1. **Birth**: conceived with a genotype (a value; JSON only in its stored row), placed in the
   arena, it rests with its servos at zero for ``arena.settle_s``.
2. **Infancy** (not in darwinian runs, nor for a body without brain parameters): its learner's
   candidates run one per *window* of ``arena.window_s`` on its own life (:mod:`ecosystem.life.
   windows`), ``infancy.evaluations`` windows in all. A window's fitness is the planar speed of
   the base over it, ``100 * |dxy| / window_s`` in cm/s (paper 001's R, on the window).
3. **Adulthood**: it runs the best candidate of its infancy (darwinian: the born brain) for the
   rest of its life, and its fitness is measured on the same consecutive windows.

**Fitness** (what selection and the store see) is the mean speed of its adult windows once it has
one; before that, the best window of its infancy; 0 before any window ended (such a robot is not
yet *measured* and never chosen as a parent).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from ecosystem.experiment.arena_rows import ArenaIndividual
from ecosystem.life.windows import WindowLearning
from genome.brain_genome import BrainGenome, brain_genome_to_json
from genome.genotype import Genotype, genotype_to_json

INFANT = "infant"
ADULT = "adult"


@dataclass(kw_only=True, eq=False)
class Resident:
    """One robot's life in the arena (mutable; picklable for checkpoints)."""

    id: int
    parents: tuple[int, ...]
    origin: str
    """``initial``, ``birth`` or ``reseed``."""
    born_s: float
    genotype: Genotype
    """As conceived."""
    plan: Any
    brain: Any
    """The brain the candidates are for (a direct spec, or the direct spec a CPPN fills)."""
    born_candidate: Any
    """What the born brain runs: a parameter vector, or a CPPN genome for CPPN learners."""
    descriptors: dict[str, float]
    learning: WindowLearning | None = None
    phase: str = INFANT
    learned: BrainGenome | None = None
    """The brain genome of what its infancy learned, once it has matured (None before, and
    without learning)."""
    window_start_s: float = math.nan
    window_start_xy: tuple[float, float] = (0.0, 0.0)
    infancy_fitness: float = 0.0
    adult_windows: list[float] = field(default_factory=list)
    last_mating_s: float = -math.inf

    @property
    def in_window(self) -> bool:
        return not math.isnan(self.window_start_s)

    @property
    def measured(self) -> bool:
        """True once a window of its life has ended (it has a fitness)."""
        return bool(self.adult_windows) or (
            self.learning is not None and bool(self.learning.curve)
        )

    @property
    def fitness(self) -> float:
        """Mean adult window speed, else the best infancy window, else 0 (cm/s)."""
        if self.adult_windows:
            return float(np.mean(self.adult_windows))
        if self.learning is not None and self.learning.curve:
            return float(self.learning.best_fitness)
        return 0.0

    @property
    def windows(self) -> int:
        """Windows lived so far (infancy and adult)."""
        infancy = len(self.learning.curve) if self.learning is not None else 0
        return infancy + len(self.adult_windows)

    def curve(self) -> tuple[float, ...]:
        """Every window's speed in order: infancy, then adulthood (cm/s)."""
        infancy = self.learning.curve if self.learning is not None else ()
        return infancy + tuple(self.adult_windows)

    def age_s(self, now_s: float) -> float:
        return now_s - self.born_s

    @cached_property
    def genotype_json(self) -> tuple[str, str]:
        """(body, brain) genome JSON of its genotype, for its stored rows (made once)."""
        return genotype_to_json(self.genotype)

    def record(self, *, died_s: float | None = None, cause: str | None = None) -> ArenaIndividual:
        """Its row in the arena store as of now."""
        body_json, brain_json = self.genotype_json
        learned_json = brain_json if self.learned is None else brain_genome_to_json(self.learned)
        return ArenaIndividual(
            id=self.id,
            parents=self.parents,
            origin=self.origin,
            born_s=self.born_s,
            died_s=died_s,
            cause=cause,
            body_genome=body_json,
            brain_genome=brain_json,
            learned_brain=learned_json,
            fitness=self.fitness,
            infancy_fitness=self.infancy_fitness,
            windows=self.windows,
            curve=self.curve(),
            descriptors=dict(self.descriptors),
        )


def window_speed_cm_s(start_xy: tuple[float, float], end_xy: tuple[float, float],
                      seconds: float) -> float:
    """Planar speed over a window: 100 * |end - start| / seconds (cm/s)."""
    if seconds <= 0.0:
        return 0.0
    return 100.0 * math.dist(start_xy, end_xy) / seconds


__all__ = ["ADULT", "INFANT", "Resident", "window_speed_cm_s"]
