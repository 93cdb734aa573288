"""One evaluation = one episode: the picklable task a worker process runs.

An :class:`EvaluationTask` holds everything an episode needs (body plan, brain, candidate
parameters, episode settings) as plain values, so any executor (a local process pool, Dask) can
ship it to a worker; :func:`evaluate` is a top-level function, importable by name in the worker.

A result never depends on which worker ran it or on what it ran before. Episodes run one after
the other may share one :class:`~ecosystem.sim.world.World`, which every episode resets: the
results are bit-identical to fresh worlds, and the episodes skip opening a physics client and
its ground (what that saves: ``python benchmarks/bench_episode.py --seconds 4 --repeats 15
[--keep-freed-memory]``, in docs/results.md). A caller hands
:func:`evaluate` its World; workers run :func:`evaluate_in_kept_world`, which keeps one World
per thread of the worker process for its next task (the only thing a worker keeps between
tasks; its client disconnects when the thread ends).
"""

from __future__ import annotations

import threading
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


_KEPT = threading.local()
"""Per thread of a worker process: ``world``, the World of its last episode."""


def evaluate_in_kept_world(task: EvaluationTask) -> Outcome:
    """:func:`evaluate` in this thread's kept World (opened at its first task, reset by every
    episode, left open for the next): what a worker process runs."""
    world: World | None = getattr(_KEPT, "world", None)
    if world is None or not world.is_open:
        world = World(task.episode.world, timestep_s=task.episode.timestep_s)
        _KEPT.world = world
    return evaluate(task, world)


__all__ = ["EvaluationTask", "evaluate", "evaluate_in_kept_world", "make_controller"]
