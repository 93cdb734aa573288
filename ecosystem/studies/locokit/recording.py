"""A LocoKit robot's whole life (every reward window on one clock) as one Rerun recording."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from bodies.plan import BodyPlan
from ecosystem.sim.outcome import Outcome
from ecosystem.studies.locokit.robot import OnlineRobot


class LifeRecording:
    """Collects every window of a robot's life (an :class:`EpisodeRecorder`) and writes them as
    one continuous episode to a Rerun file, with the learning curve and the phase shifts."""

    def __init__(self) -> None:
        self._outcomes: list[Outcome] = []
        self._motions: list[np.ndarray] = []
        self._plan: BodyPlan | None = None

    def record_episode(
        self, plan: BodyPlan, outcome: Outcome, *, link_motions: np.ndarray | None = None
    ) -> None:
        if link_motions is None:
            raise ValueError("LifeRecording needs the link motions of every window")
        self._plan = plan
        self._outcomes.append(outcome)
        self._motions.append(link_motions)

    def combined(self) -> tuple[Outcome, np.ndarray]:
        """All windows as one Outcome on one clock, and their link motions.

        A window's first sample is the state the previous window ended in, so it is dropped
        from every window but the first.
        """
        if not self._outcomes:
            raise ValueError("nothing was recorded")
        offsets = np.cumsum([0.0] + [o.seconds_simulated for o in self._outcomes[:-1]])
        parts = [slice(0, None)] + [slice(1, None)] * (len(self._outcomes) - 1)

        def joined(name: str) -> np.ndarray:
            return np.concatenate([getattr(o, name)[part]
                                   for o, part in zip(self._outcomes, parts, strict=True)])

        times = np.concatenate([(o.times_s + t)[part] for o, t, part in
                                zip(self._outcomes, offsets, parts, strict=True)])
        outcome = replace(
            self._outcomes[-1],
            times_s=times,
            base_positions_m=joined("base_positions_m"),
            base_orientations_xyzw=joined("base_orientations_xyzw"),
            joint_angles_rad=joined("joint_angles_rad"),
            joint_targets_rad=joined("joint_targets_rad"),
            seconds_simulated=float(sum(o.seconds_simulated for o in self._outcomes)),
            wall_s=float(sum(o.wall_s for o in self._outcomes)),
        )
        motions = np.concatenate([m[part] for m, part in zip(self._motions, parts, strict=True)])
        return outcome, motions

    def write(self, path: str, robot: OnlineRobot, *, description: str = "") -> None:
        """Write the life (body motion, joints), the reward per window and the phase shifts."""
        from ecosystem.runs.blueprints import life_blueprint
        from ecosystem.runs.recorder import RerunRecorder, joint_names

        if self._plan is None:
            raise ValueError("nothing was recorded")
        outcome, motions = self.combined()
        with RerunRecorder(path, prefix="life", episode_layout=False) as recorder:
            recorder.record_episode(self._plan, outcome, link_motions=motions)
            recorder.send_blueprint(life_blueprint("life", joint_names(outcome)))
            window_s = robot.settings.window_s
            ends = window_s * np.arange(1, len(robot.windows) + 1)
            recorder.log_series("learning/reward_cm_s",
                                [w.velocity_cm_s for w in robot.windows],
                                timeline="sim_time", seconds=ends, name="reward (cm/s)")
            phases = np.array([w.phases for w in robot.windows])
            for index, joint in enumerate(robot.spec.topology.joint_names):
                recorder.log_series(f"learning/phase/{joint}", phases[:, index],
                                    timeline="sim_time", seconds=ends, name=joint)
            if description:
                recorder.log_text("life/description", description)


__all__ = ["LifeRecording"]
