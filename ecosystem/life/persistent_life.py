"""A persistent life, lived window by window: one world that is never reset, and an online learner
(:class:`learners.online.OnlineLearner`) saying what each window runs.

:func:`live_windows` asks the learner what the next window runs, turns it into a controller,
runs the :class:`~ecosystem.sim.episode.Simulation` for ``window_s`` seconds from wherever the
previous window left the body (no reset, no settling), and hands the learner the window's
reward, until the learner is done. Cooperative Q-learning of the hexapod (paper 002) runs here
(a window is one automaton step); any ask/tell learner does too, wrapped in
:class:`ecosystem.life.windows.WindowLearning` (a window is one candidate's trial).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from brains.base import Controller
from ecosystem.sim.episode import Simulation
from ecosystem.sim.outcome import Outcome
from learners.online import OnlineLearner


def forward_progress_m(outcome: Outcome) -> float:
    """The window's travel of the base along the robot's own heading at the window's start
    (its body x axis, projected on the ground), metres: what a treadmill's odometer measures,
    whichever way a long life has turned the robot. 0 for a window without samples."""
    positions = np.asarray(outcome.base_positions_m, dtype=float)
    if len(positions) < 2:
        return 0.0
    heading = Rotation.from_quat(outcome.base_orientations_xyzw[0]).apply([1.0, 0.0, 0.0])[:2]
    norm = float(np.linalg.norm(heading))
    if norm < 1e-9:
        return 0.0
    return float(np.dot(positions[-1, :2] - positions[0, :2], heading / norm))


@dataclass(frozen=True, kw_only=True)
class LivedWindow:
    """One window of a life: what ran, what it earned, and its outcome."""

    index: int
    candidate: Any
    reward: float
    outcome: Outcome


WindowCallback = Callable[[LivedWindow], None]


def live_windows(
    simulation: Simulation,
    learner: OnlineLearner,
    *,
    window_s: float,
    controller_for: Callable[[Any], Controller],
    reward: Callable[[Outcome], float] = forward_progress_m,
    on_window: WindowCallback | None = None,
    max_windows: int | None = None,
) -> int:
    """Run ``learner`` in ``simulation`` until it is done (or ``max_windows``); windows run.

    ``controller_for`` turns a candidate into the window's controller; ``reward`` an outcome
    into what the learner observes (default: progress along the robot's heading, m);
    ``on_window`` sees every window (recording, progress).
    """
    index = 0
    while not learner.done and (max_windows is None or index < max_windows):
        candidate = learner.next_candidate()
        outcome = simulation.run(controller_for(candidate), window_s)
        value = reward(outcome)
        learner.observe(value)
        if on_window is not None:
            on_window(LivedWindow(index=index, candidate=candidate, reward=value, outcome=outcome))
        index += 1
    return index


__all__ = ["LivedWindow", "WindowCallback", "forward_progress_m", "live_windows"]
