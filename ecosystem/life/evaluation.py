"""One evaluation = one episode: the picklable task a worker process runs.

An :class:`EvaluationTask` holds everything an episode needs (body plan, brain, candidate
parameters, episode settings) as plain values, so any executor (a local process pool, Dask) can
ship it to a worker; :func:`evaluate` is a top-level function, importable by name in the worker.
Nothing is cached between tasks, so a result never depends on which worker ran it or on what it
ran before. A caller that runs several tasks one after the other may hand them one
:class:`~ecosystem.sim.world.World`, which every episode resets: the results are bit-identical
to fresh worlds, and the episodes skip opening a physics client (``pybullet.connect``, 15-35 ms,
a tenth of a default evolution episode; ``resetSimulation`` takes 2 ms).
"""

from __future__ import annotations

from dataclasses import dataclass

from bodies.plan import BodyPlan
from brains.base import Brain, Candidate, Controller
from ecosystem.sim.episode import EpisodeSettings, Outcome, run_episode
from ecosystem.sim.world import World


@dataclass(frozen=True, kw_only=True)
class EvaluationTask:
    """One episode to run: ``parameters`` is a candidate of ``brain`` (a parameter vector, or a
    CPPN genome)."""

    plan: BodyPlan
    brain: Brain
    parameters: Candidate
    episode: EpisodeSettings


def make_controller(brain: Brain, parameters: Candidate) -> Controller:
    """A fresh controller of ``brain`` for the candidate ``parameters``
    (:meth:`brains.base.Brain.controller_for`)."""
    return brain.controller_for(parameters)


def evaluate(task: EvaluationTask, world: World | None = None) -> Outcome:
    """Run the task's episode and return its outcome (deterministic, bit for bit), in ``world``
    (reset first, left open) or in a world of its own."""
    controller = make_controller(task.brain, task.parameters)
    return run_episode(task.plan, controller, task.episode, world=world)


__all__ = ["EvaluationTask", "evaluate", "make_controller"]
