"""JSON output of an infancy: the numbers of a result, and its candidates as JSON data."""

from __future__ import annotations

import numpy as np

from brains.base import Candidate
from ecosystem.life.learning import LearningResult
from genome.cppn import CppnGenome

JsonValue = float | int | str | None | list["JsonValue"] | dict[str, "JsonValue"]


def candidate_to_json(candidate: Candidate | None) -> JsonValue:
    """A candidate as JSON data: a list of floats for a vector, the genome's dict for a CPPN."""
    if candidate is None:
        return None
    if isinstance(candidate, CppnGenome):
        data: dict[str, JsonValue] = candidate.to_dict()
        return data
    return [float(v) for v in np.asarray(candidate, dtype=float).reshape(-1)]


def result_summary(result: LearningResult) -> dict[str, JsonValue]:
    """The numbers of a result (no candidates, no arrays): learner, evaluations, initial and best
    fitness, wall time (s)."""
    return {
        "learner": result.learner,
        "evaluations": result.evaluations,
        "initial_fitness": result.initial_fitness,
        "best_fitness": result.best_fitness,
        "wall_s": result.wall_s,
    }


__all__ = ["JsonValue", "candidate_to_json", "result_summary"]
