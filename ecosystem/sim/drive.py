"""The one per-robot control step: read the robot's state, check it, run its controller, send
the targets. A lone episode (:mod:`ecosystem.sim.episode`) drives one robot with it, the arena
(:mod:`ecosystem.sim.arena`) every robot of its world.

Lean on purpose (it runs for every robot at every control step): one ``getJointStates`` and one
``setJointMotorControlArray`` call per step, the base pose only when asked, the lists PyBullet
takes prepared once per built body, the validity checks on Python floats
(:class:`~ecosystem.sim.validity.ValidityRules`).

What a controller reads is filled in one place, :meth:`RobotDrive.sensors`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from brains.base import Controller, Sensors
from ecosystem.sim.build import BuiltBody
from ecosystem.sim.errors import SimError
from ecosystem.sim.validity import OK, ValidityRules
from ecosystem.sim.world import World

JointReading = tuple[str, list[float], list[float]]
"""(validity reason, active joint angles (rad), active joint velocities (rad/s))."""


class RobotDrive:
    """Reads, checks and commands one built body in its world (see the module doc).

    ``locked`` (active-joint indices) and ``held`` (their angles, rad): servos that hold these
    angles whatever the controller asks (actuator failure); none by default.
    """

    def __init__(
        self, world: World, body: BuiltBody, *, position_gain: float, rules: ValidityRules
    ):
        pb = world.pybullet
        self.rules = rules
        self.joints = list(body.joint_indices)
        self.read = self.joints + list(body.passive_joint_indices)
        """Active joints, then passive ones (read for the checks only)."""
        self.n = len(self.joints)
        self.forces = list(body.max_torques_nm)
        self.gains = [position_gain] * self.n
        self.zeros = [0.0] * self.n
        self.locked: list[int] = []
        self.held = np.zeros(0)
        self._client, self._body_id = world.client, body.body_id
        self._get_states, self._get_base = pb.getJointStates, pb.getBasePositionAndOrientation
        self._send, self._mode = pb.setJointMotorControlArray, pb.POSITION_CONTROL

    def read_joints(self) -> JointReading:
        """Every joint's state now, checked; the active joints' angles and velocities."""
        if not self.read:
            return OK, [], []
        states = self._get_states(self._body_id, self.read, physicsClientId=self._client)
        angles = [state[0] for state in states]
        velocities = [state[1] for state in states]
        reason = self.rules.joints(angles, velocities)
        if len(self.read) > self.n:
            angles, velocities = angles[: self.n], velocities[: self.n]
        return reason, angles, velocities

    def base_pose(self) -> tuple[Any, Any]:
        """(position of the base's centre of mass (m), its inertial frame's orientation xyzw)."""
        return self._get_base(self._body_id, physicsClientId=self._client)

    def sensors(
        self, time_s: float, angles_rad: list[float], velocities_rad_s: list[float]
    ) -> Sensors:
        """What the controller reads at this control step: its clock and the active joints."""
        return Sensors(
            time_s=time_s,
            joint_angles_rad=np.array(angles_rad),
            joint_velocities_rad_s=np.array(velocities_rad_s),
        )

    def targets(
        self, controller: Controller, period_s: float, sensors: Sensors
    ) -> tuple[str, list[float]]:
        """(validity reason, joint targets (rad)) that ``controller`` asks for, with the locked
        joints held. A wrong number of targets is a bug of the controller (:class:`SimError`)."""
        targets = np.asarray(controller.control(period_s, sensors), dtype=float)
        if self.locked:
            targets = targets.copy()
            targets[self.locked] = self.held
        target_list = targets.tolist()
        if len(target_list) != self.n:
            raise SimError(
                f"the controller returned {len(target_list)} targets for {self.n} active joints"
            )
        return self.rules.targets(target_list), target_list

    def send(self, targets_rad: list[float]) -> None:
        """Command the active joints' servos to ``targets_rad``."""
        if self.joints:
            self._send(self._body_id, self.joints, self._mode, targetPositions=targets_rad,
                       forces=self.forces, positionGains=self.gains, physicsClientId=self._client)


__all__ = ["JointReading", "RobotDrive"]
