"""A hexapod trial as a Rerun recording: the body walking beside its gait diagram.

Layout: ``trial/...`` the episode (:mod:`ecosystem.runs.recorder`: body, trajectory, joints),
``trial/gait/<leg>`` each leg's automaton state (zone index) per automaton step on the same
``sim_time`` timeline, ``learning/<name>`` the learning curve (``step`` timeline: generation or
automaton step) and ``learning/table`` the table as text. The file opens in the episode layout
with the gait diagram and the learning curves among its tabs.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from bodies.plan import BodyPlan
from brains.automaton import LEG_NAMES
from ecosystem.runs.blueprints import blueprint, episode_views, series_view
from ecosystem.runs.recorder import SIM_TIME, RerunRecorder, joint_names
from ecosystem.sim.episode import recording_settings, run_episode
from ecosystem.studies.hexapod.walking import HexapodTrialSettings


def record_trial(path: Path, plan: BodyPlan, settings: HexapodTrialSettings, table: np.ndarray,
                 curves: dict[str, list[float]]) -> None:
    """Write the trial of the binary ``table`` and the learning ``curves`` to ``path``."""
    brain = settings.brain()
    controller = brain.controller(table)
    with RerunRecorder(path, prefix="trial", episode_layout=False) as recorder:
        outcome = run_episode(plan, controller, recording_settings(settings.episode()),
                              recorder=recorder)
        states = np.array(controller.history)
        times = np.arange(len(states)) * settings.automaton_period_s
        for leg, name in enumerate(LEG_NAMES):
            recorder.log_series(f"trial/gait/{name}", states[:, leg], timeline=SIM_TIME,
                                seconds=times, name=name)
        for name, values in curves.items():
            recorder.log_series(f"learning/{name}", values, timeline="step", name=name)
        recorder.log_text("learning/table", json.dumps([int(v) for v in table]),
                          media_type="text/plain")
        recorder.send_blueprint(blueprint(episode_views(
            "trial", joint_names(outcome), name="hexapod",
            extra=[series_view("gait diagram (zone per leg)", "trial/gait"),
                   series_view("learning (per step)", "learning")])))


__all__ = ["record_trial"]
