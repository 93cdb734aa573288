"""A boom that carries a robot around a circle (paper 000 sec. 5.1).

The paper's LocoKit quadruped learned on a boom of radius 1.5 m whose counterweights removed
665 g of its 1.62 kg (41 %), fastened through a universal joint: the robot could roll and pitch
and move up/down and forward/backward, but not sideways and not in yaw; an encoder measured its
position along the circle, and the boom kept it from falling over.

Modelled as a massless-as-possible *carriage*, a second multibody of PyBullet with no collision
shapes, whose last link is welded to the robot's base (``createConstraint`` JOINT_FIXED at the
mount point, ``mount_height_m`` above the base's centre of mass, i.e. on top of the body):

1. ``arm``: revolute about the vertical axis through the pivot, which sits ``radius_m`` to the
   robot's left (+y of the base at mounting), so walking forward (+x) goes around the circle.
   Its angle times ``radius_m`` is the encoder's distance along the circle (m).
2. ``lift``: prismatic along z at the arm's end (up/down). Its motor is a velocity motor with
   an unreachable target speed (:data:`LIFT_TARGET_SPEED_M_S`) and a maximum force of
   ``(lift_kg + carried mass) * g``: Bullet's motor then always pushes with exactly that force, a
   constant upward force at the mount point, like counterweights on a lever.
3. ``roll``, 4. ``pitch``: the universal joint (about the robot's forward axis, then its
   lateral axis), free within +-``tilt_limit_deg`` (the mechanical range that keeps the
   robot from falling over; the paper gives no number).

Sideways motion and yaw relative to the arm are what the weld removes. The carriage's links
need a positive mass in Bullet: each has ``link_mass_kg`` (10 g by default) and the inertia
:data:`LINK_INERTIA_KG_M2`; the weight of the three links the robot carries (lift, roll,
pitch) is added to the lift, so the robot's net relief is exactly ``lift_kg * g``. The boom's
own inertia (its arm and counterweights moving with the robot) is left out: the paper does not
give their masses.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from ecosystem.sim.build import BuiltBody
from ecosystem.sim.errors import SimError
from ecosystem.sim.world import World

LIFT_TARGET_SPEED_M_S = 1000.0
"""Target speed of the lift's velocity motor: never reached, so the motor force stays at its
maximum, the lift force."""

ARM, LIFT, ROLL, PITCH = 0, 1, 2, 3
"""Joint indices of the carriage."""

LINK_INERTIA_KG_M2 = 1e-3
"""Principal moments of inertia of each carriage link (kg m^2). The roll and pitch links turn
with the robot (LocoKit quadruped: 0.015 kg m^2 in roll, 0.026 in pitch), so they add about
14 % and 4 % to its inertia, the part of the boom's momentum this model keeps. Lighter links
leave Bullet's joint limits unenforced: the limit acts on the carriage link, the robot pushes
through the weld, and the solver's iterations do not converge for a link 1000 times lighter
than the robot (with
1e-5 kg m^2 a robot flipped 180 degrees past a 45-degree limit, with 1e-4 to 68 degrees, with
1e-3 it stops at 44)."""


@dataclass(frozen=True, kw_only=True)
class Boom:
    """The boom of paper 000 sec. 5.1 (see the module doc).

    * ``lift_kg``: weight the counterweights remove (kg; 0.665, 41 % of 1.62 kg); the upward
      force is ``lift_kg * g`` (6.52 N).
    * ``radius_m``: radius of the circle the mount point runs on (m; 1.5).
    * ``mount_height_m``: height of the mount point (the universal joint) above the base's
      centre of mass at mounting (m; 0.025, the top of the LocoKit frame box).
    * ``tilt_limit_deg``: range of the universal joint's roll and pitch (degrees, below 90, so
      the robot cannot end on its back).
    * ``link_mass_kg``: mass of each carriage link (kg; Bullet needs one > 0).
    * ``weld_max_force_n``: maximum force of the weld between carriage and robot (N).
    """

    lift_kg: float = 0.665
    radius_m: float = 1.5
    mount_height_m: float = 0.025
    tilt_limit_deg: float = 45.0
    link_mass_kg: float = 0.01
    weld_max_force_n: float = 1000.0

    def __post_init__(self) -> None:
        checks = {
            "lift_kg": self.lift_kg >= 0.0,
            "radius_m": self.radius_m > 0.0,
            "mount_height_m": math.isfinite(self.mount_height_m),
            "tilt_limit_deg": 0.0 < self.tilt_limit_deg < 90.0,
            "link_mass_kg": self.link_mass_kg > 0.0,
            "weld_max_force_n": self.weld_max_force_n > 0.0,
        }
        for name, ok in checks.items():
            if not (ok and math.isfinite(float(getattr(self, name)))):
                limits = {"lift_kg": ">= 0", "mount_height_m": "finite",
                          "tilt_limit_deg": "in (0, 90)"}.get(name, "> 0")
                raise SimError(f"Boom.{name} must be {limits}, got {getattr(self, name)!r}")

    def lift_n(self, gravity_m_s2: float) -> float:
        """The net upward force on the robot (N)."""
        return self.lift_kg * gravity_m_s2


class BoomMount:
    """A :class:`Boom` holding one built body in a world (create it before settling)."""

    def __init__(self, world: World, body: BuiltBody, boom: Boom):
        self.world, self.body, self.boom = world, body, boom
        com, inertial = world.call("getBasePositionAndOrientation", body.body_id)
        base = Rotation.from_quat(inertial) * Rotation.from_quat(
            body.base_com_orientation_xyzw).inv()
        forward, left = base.apply([1.0, 0.0, 0.0]), base.apply([0.0, 1.0, 0.0])
        forward[2] = left[2] = 0.0
        forward, left = forward / np.linalg.norm(forward), left / np.linalg.norm(left)
        self.mount_m = np.asarray(com) + np.array([0.0, 0.0, boom.mount_height_m])
        self.pivot_m = self.mount_m + boom.radius_m * left
        self.carriage_id = self._create_carriage(forward, left)
        self._set_motors()
        self.weld_id = self._weld(np.asarray(com), Rotation.from_quat(inertial))

    def arc_m(self) -> float:
        """Distance of the mount point along the circle since mounting (m; the encoder)."""
        return self.boom.radius_m * self.arm_yaw_rad()

    def mount_point_m(self) -> np.ndarray:
        """World position of the mount point now (m)."""
        return np.asarray(self.world.call("getLinkState", self.carriage_id, PITCH,
                                          computeForwardKinematics=True)[4])

    def arm_yaw_rad(self) -> float:
        """Yaw of the arm since mounting (rad): the robot's yaw follows it."""
        return float(self.world.call("getJointState", self.carriage_id, ARM)[0])

    def _create_carriage(self, forward: np.ndarray, left: np.ndarray) -> int:
        pb, mass = self.world.pybullet, self.boom.link_mass_kg
        out = (-self.boom.radius_m * left).tolist()
        zero, identity = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]
        carriage = self.world.call(
            "createMultiBody",
            baseMass=0.0,
            basePosition=self.pivot_m.tolist(),
            linkMasses=[mass] * 4,
            linkCollisionShapeIndices=[-1] * 4,
            linkVisualShapeIndices=[-1] * 4,
            linkPositions=[zero, out, zero, zero],
            linkOrientations=[identity] * 4,
            linkInertialFramePositions=[out, zero, zero, zero],
            linkInertialFrameOrientations=[identity] * 4,
            linkParentIndices=[0, 1, 2, 3],
            linkJointTypes=[pb.JOINT_REVOLUTE, pb.JOINT_PRISMATIC, pb.JOINT_REVOLUTE,
                            pb.JOINT_REVOLUTE],
            linkJointAxis=[[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], forward.tolist(), left.tolist()],
        )
        if carriage < 0:
            raise SimError("pybullet could not create the boom's carriage")
        limit = math.radians(self.boom.tilt_limit_deg)
        for link in range(-1, 4):
            self.world.call("changeDynamics", carriage, link, linearDamping=0.0,
                            angularDamping=0.0, jointDamping=0.0)
        for link in range(4):
            self.world.call("changeDynamics", carriage, link,
                            localInertiaDiagonal=[LINK_INERTIA_KG_M2] * 3)
        for link in (ROLL, PITCH):
            self.world.call("changeDynamics", carriage, link, jointLowerLimit=-limit,
                            jointUpperLimit=limit, jointLimitForce=1000.0)
        return int(carriage)

    def _set_motors(self) -> None:
        pb = self.world.pybullet
        gravity = self.world.settings.gravity_m_s2
        carried_kg = 3 * self.boom.link_mass_kg  # lift, roll and pitch links hang on the robot
        for joint in (ARM, ROLL, PITCH):
            self.world.call("setJointMotorControl2", self.carriage_id, joint,
                            pb.VELOCITY_CONTROL, targetVelocity=0.0, force=0.0)
        self.world.call("setJointMotorControl2", self.carriage_id, LIFT, pb.VELOCITY_CONTROL,
                        targetVelocity=LIFT_TARGET_SPEED_M_S,
                        force=self.boom.lift_n(gravity) + carried_kg * gravity)

    def _weld(self, com_m: np.ndarray, inertial: Rotation) -> int:
        """Weld the carriage's last link (a world-aligned frame at the mount point) to the base
        as they are now."""
        pb = self.world.pybullet
        weld = self.world.call(
            "createConstraint",
            parentBodyUniqueId=self.carriage_id, parentLinkIndex=PITCH,
            childBodyUniqueId=self.body.body_id, childLinkIndex=-1,
            jointType=pb.JOINT_FIXED, jointAxis=[0.0, 0.0, 0.0],
            parentFramePosition=[0.0, 0.0, 0.0],
            childFramePosition=inertial.inv().apply(self.mount_m - com_m).tolist(),
            parentFrameOrientation=[0.0, 0.0, 0.0, 1.0],
            childFrameOrientation=inertial.inv().as_quat().tolist(),
        )
        self.world.call("changeConstraint", weld, maxForce=self.boom.weld_max_force_n)
        return int(weld)


__all__ = ["LIFT_TARGET_SPEED_M_S", "Boom", "BoomMount"]
