"""The simulator's recording hook: what an episode hands to a recorder, and at what rate.

Recording is a hook: brains and bodies never call a recorder. ``run_episode(..., recorder=...)``
(and :meth:`ecosystem.sim.episode.Simulation.run`) takes an :class:`EpisodeRecorder` and, only
when one is given, samples every link's pose and hands the whole episode over at the end.
:class:`ecosystem.runs.recorder.RerunRecorder` implements it for Rerun files.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from bodies.plan import BodyPlan
from ecosystem.sim.outcome import Outcome

RECORDING_SAMPLE_HZ = 30.0
"""Sampling rate of every recorded episode (Hz): smooth in the viewer, cheap to write. Use
:func:`ecosystem.sim.episode.recording_settings` to sample an episode at it."""


@runtime_checkable
class EpisodeRecorder(Protocol):
    """What the simulator calls at the end of an episode when a recorder is given.

    ``link_motions`` (n, L, 7): for every sample and link, the translation (m) and quaternion
    (x, y, z, w) that carry the link from the plan's development pose to where it is.
    """

    def record_episode(
        self, plan: BodyPlan, outcome: Outcome, *, link_motions: np.ndarray | None = None
    ) -> None: ...


__all__ = ["RECORDING_SAMPLE_HZ", "EpisodeRecorder"]
