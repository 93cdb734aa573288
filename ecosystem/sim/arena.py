"""An arena: one PyBullet world, walls around it, many robots at once, each with its own clock.

Timing is the episode's (:class:`~ecosystem.sim.episode.EpisodeSettings`): physics steps every
``timestep_s``, every robot's controller runs every ``steps_per_control`` steps, and the validity
rules (:mod:`ecosystem.sim.validity`) run per robot (joints every control step, the base at
:data:`~ecosystem.sim.episode.CHECK_HZ`). One :meth:`ArenaWorld.step` is one control step of the
whole arena: every robot's step is a lone episode's (:class:`~ecosystem.sim.drive.RobotDrive`),
so its cost per robot is the same, plus the contacts between robots, which Bullet finds with its
broad phase (near-linear in the number of robots).

A robot is placed at a planar position and heading, rests with its servos at zero for the
episode's ``settle_s`` (a newborn falls into its pose as in a lone episode) and then runs its
controller, whose clock starts at 0 whenever a new controller is set. A robot that is flung, blows
up (NaN, exploding joints) or lies upside down for ``tipped_s`` is reported by :meth:`step` with
its reason; the caller removes it and the world goes on.

Checkpoints. :meth:`ArenaWorld.snapshot` returns the physical state of every robot (base pose and
velocity, every joint's angle and velocity) with its plan, clock and controller, as plain
picklable values; :meth:`ArenaWorld.restore` empties the world and rebuilds it from a snapshot in
the snapshot's order. A restored world is not bit-identical to the one that was saved (Bullet's
contact warm-start caches are not part of the state), but it is bit-identical to every other
world restored from the same snapshot: a caller that restores its own running world from each
snapshot it stores continues exactly as a process that resumes from that snapshot.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from types import TracebackType

import numpy as np

from bodies.plan import BodyPlan
from bodies.rotations import link_frame_orientations, up_in_inertial_frame, up_z, yaw_quat
from brains.base import Controller
from ecosystem.sim.build import BuiltBody, build_body
from ecosystem.sim.drive import RobotDrive
from ecosystem.sim.episode import EpisodeSettings
from ecosystem.sim.errors import SimError
from ecosystem.sim.robot_state import RobotState, link_frames, read_robot_state, write_robot_state
from ecosystem.sim.validity import OK, TIPPED
from ecosystem.sim.world import World

_WALL_FRICTION = 0.5


@dataclass(frozen=True, kw_only=True)
class ArenaSettings:
    """The arena's geometry and physics.

    * ``size_m``: side of the square floor inside the walls (m), centred on the origin.
    * ``wall_height_m`` / ``wall_thickness_m``: the four walls (m).
    * ``tipped_s``: a robot whose base's up axis points below the horizon this long (s) is
      removed as ``"tipped"``; 0 disables the check.
    * ``episode``: timestep, control rate, settling time, servo gain, validity thresholds and
      world constants (its ``seconds``, ``sample_hz`` and ``fitness`` are not used here).
    """

    size_m: float = 8.0
    wall_height_m: float = 0.3
    wall_thickness_m: float = 0.1
    tipped_s: float = 10.0
    episode: EpisodeSettings = field(default_factory=EpisodeSettings)

    def __post_init__(self) -> None:
        for name in ("size_m", "wall_height_m", "wall_thickness_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise SimError(f"ArenaSettings.{name} must be finite and > 0, got {value}")
        if not (math.isfinite(self.tipped_s) and self.tipped_s >= 0.0):
            raise SimError(f"ArenaSettings.tipped_s must be finite and >= 0, got {self.tipped_s}")

    @property
    def half_size_m(self) -> float:
        return 0.5 * self.size_m


@dataclass(kw_only=True)
class RobotRecord:
    """One robot in a snapshot: what :meth:`ArenaWorld.restore` needs to rebuild it."""

    key: int
    plan: BodyPlan
    state: RobotState
    controller: Controller | None
    clock_s: float
    settle_left_s: float
    upside_down_s: float
    position_m: tuple[float, float, float]
    """Base position at the last check tick (the next check measures its travel from it)."""


@dataclass(kw_only=True)
class ArenaSnapshot:
    """The arena's physical state at ``time_s`` (plain values; picklable)."""

    time_s: float
    step_index: int
    robots: list[RobotRecord]


@dataclass(eq=False)
class ArenaRobot:
    """A robot living in the arena (mutable; owned by its :class:`ArenaWorld`)."""

    key: int
    plan: BodyPlan
    body: BuiltBody
    drive: RobotDrive
    controller: Controller | None = None
    clock_s: float = 0.0
    """Time since its current controller was set (s); the controller's ``time_s``."""
    settle_left_s: float = 0.0
    """Settling time left (s): servos hold zero, the controller does not run."""
    upside_down_s: float = 0.0
    position_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Base (centre of mass) position at the last check tick (m)."""
    up_local: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    """World z axis of the development pose in the base's inertial frame."""

    @property
    def settled(self) -> bool:
        return self.settle_left_s <= 0.0


class ArenaWorld:
    """One world with walls and many robots; use as a context manager (or :meth:`close`)."""

    def __init__(self, settings: ArenaSettings | None = None):
        self.settings = settings if settings is not None else ArenaSettings()
        episode = self.settings.episode
        self.world = World(episode.world, timestep_s=episode.timestep_s)
        self.robots: dict[int, ArenaRobot] = {}
        self.time_s = 0.0
        self.step_index = 0
        self._add_walls()

    # ------------------------------------------------------------------ population

    def add(
        self, key: int, plan: BodyPlan, *, x_m: float, y_m: float, yaw_rad: float = 0.0
    ) -> ArenaRobot:
        """Build ``plan`` standing at (``x_m``, ``y_m``) with heading ``yaw_rad``; it settles
        for the episode's ``settle_s`` before its controller runs."""
        if key in self.robots:
            raise SimError(f"arena already has a robot {key}")
        half = self.settings.half_size_m
        if not (abs(x_m) < half and abs(y_m) < half):
            raise SimError(f"robot {key} at ({x_m:.3f}, {y_m:.3f}) m is outside the arena")
        body = build_body(self.world, plan, position_gain=self.settings.episode.position_gain)
        self._place(body, x_m, y_m, yaw_rad)
        robot = ArenaRobot(key=key, plan=plan, body=body, drive=self._drive(body))
        robot.settle_left_s = self.settings.episode.settle_s
        robot.up_local = up_in_inertial_frame(body.base_com_orientation_xyzw)
        robot.position_m = self._base_position(robot)
        self.robots[key] = robot
        return robot

    def remove(self, key: int) -> None:
        """Take robot ``key`` out of the world."""
        robot = self.robots.pop(key)
        for constraint in robot.body.constraint_ids:
            self.world.call("removeConstraint", constraint)
        self.world.call("removeBody", robot.body.body_id)

    def set_controller(self, key: int, controller: Controller | None) -> None:
        """Run ``controller`` on robot ``key`` from now on, its clock starting at 0 (None: the
        servos hold zero)."""
        robot = self.robots[key]
        robot.controller = controller
        robot.clock_s = 0.0

    def positions_xy(self, keys: Iterable[int]) -> np.ndarray:
        """(n, 2) planar base positions at the last check tick (m), in ``keys`` order."""
        return np.array([self.robots[k].position_m[:2] for k in keys], dtype=float).reshape(-1, 2)

    # ------------------------------------------------------------------ stepping

    @property
    def control_period_s(self) -> float:
        return self.settings.episode.control_period_s

    @property
    def is_check_step(self) -> bool:
        """Whether the next :meth:`step` ends on a check tick (base poses are read)."""
        return (self.step_index + 1) % self.settings.episode.controls_per_check == 0

    def step(self) -> list[tuple[int, str]]:
        """One control step of every robot, then the physics; the robots that became invalid
        at this step, as (key, reason), in key order (still in the world: the caller removes
        them)."""
        failed = []
        period = self.control_period_s
        for key, robot in self.robots.items():
            reason = self._control(robot, period)
            if reason != OK:
                failed.append((key, reason))
        self.world.step(self.settings.episode.steps_per_control)
        self.step_index += 1
        self.time_s = self.step_index * period
        if self.step_index % self.settings.episode.controls_per_check == 0:
            failed.extend(self._check_bases({key for key, _ in failed}))
        return sorted(failed)

    def _control(self, robot: ArenaRobot, period: float) -> str:
        """One robot's control step (:class:`RobotDrive`): its controller once it has settled,
        servos at zero before; its reason (``"ok"`` if valid)."""
        drive = robot.drive
        reason, angles, velocities = drive.read_joints()
        if reason != OK:
            return reason
        if not drive.n:
            robot.settle_left_s -= period
            return OK
        if robot.settled and robot.controller is not None:
            sensors = drive.sensors(robot.clock_s, angles, velocities)
            try:
                reason, targets = drive.targets(robot.controller, period, sensors)
            except SimError as error:
                raise SimError(f"robot {robot.key}: {error}") from error
            robot.clock_s += period
            if reason != OK:
                return reason
        else:
            robot.settle_left_s -= period
            targets = drive.zeros
        drive.send(targets)
        return OK

    def _check_bases(self, already_failed: set[int]) -> list[tuple[int, str]]:
        """Read every base pose; travel, height and tipping checks."""
        settings = self.settings
        period_s = self.control_period_s * settings.episode.controls_per_check
        failed = []
        for key, robot in self.robots.items():
            position, orientation = robot.drive.base_pose()
            reason = robot.drive.rules.base(position, robot.position_m)
            robot.position_m = (float(position[0]), float(position[1]), float(position[2]))
            if key in already_failed:
                continue
            if reason == OK and settings.tipped_s > 0.0:
                upside_down = up_z(orientation, robot.up_local) < 0.0
                robot.upside_down_s = robot.upside_down_s + period_s if upside_down else 0.0
                if robot.upside_down_s >= settings.tipped_s:
                    reason = TIPPED
            if reason != OK:
                failed.append((key, reason))
        return failed

    # ------------------------------------------------------------------ link poses

    def link_poses(self, key: int) -> np.ndarray:
        """(L, 7) world frame (position, quaternion xyzw) of every link of robot ``key``'s plan,
        base first (the base link frame, not its inertial frame)."""
        body = self.robots[key].body
        poses = link_frames(self.world, body)
        poses[:1, 3:] = link_frame_orientations(poses[:1, 3:], body.base_com_orientation_xyzw)
        return poses

    # ------------------------------------------------------------------ checkpoints

    def snapshot(self) -> ArenaSnapshot:
        """Every robot's plan, physical state, controller and clocks (see the module doc)."""
        return ArenaSnapshot(
            time_s=self.time_s,
            step_index=self.step_index,
            robots=[self._record(robot) for robot in self.robots.values()],
        )

    def restore(self, snapshot: ArenaSnapshot) -> None:
        """Empty the world and rebuild it from ``snapshot`` (robots in the snapshot's order)."""
        episode = self.settings.episode
        self.world.reset(settings=episode.world, timestep_s=episode.timestep_s)
        self.robots = {}
        self._add_walls()
        self.time_s, self.step_index = snapshot.time_s, snapshot.step_index
        for record in snapshot.robots:
            body = build_body(self.world, record.plan, position_gain=episode.position_gain)
            write_robot_state(self.world, body, record.state)
            robot = ArenaRobot(
                key=record.key, plan=record.plan, body=body, drive=self._drive(body),
                controller=record.controller,
                clock_s=record.clock_s, settle_left_s=record.settle_left_s,
                upside_down_s=record.upside_down_s, position_m=record.position_m,
                up_local=up_in_inertial_frame(body.base_com_orientation_xyzw),
            )
            self.robots[record.key] = robot

    def _record(self, robot: ArenaRobot) -> RobotRecord:
        return RobotRecord(
            key=robot.key, plan=robot.plan, state=read_robot_state(self.world, robot.body),
            controller=robot.controller, clock_s=robot.clock_s,
            settle_left_s=robot.settle_left_s, upside_down_s=robot.upside_down_s,
            position_m=robot.position_m,
        )

    # ------------------------------------------------------------------ set-up

    def _add_walls(self) -> None:
        s = self.settings
        half, thick, height = s.half_size_m, s.wall_thickness_m, s.wall_height_m
        long_half = half + thick
        for cx, cy, hx, hy in (
            (half + 0.5 * thick, 0.0, 0.5 * thick, long_half),
            (-half - 0.5 * thick, 0.0, 0.5 * thick, long_half),
            (0.0, half + 0.5 * thick, long_half, 0.5 * thick),
            (0.0, -half - 0.5 * thick, long_half, 0.5 * thick),
        ):
            shape = self.world.call(
                "createCollisionShape", self.world.pybullet.GEOM_BOX,
                halfExtents=[hx, hy, 0.5 * height],
            )
            wall = self.world.call(
                "createMultiBody", baseMass=0.0, baseCollisionShapeIndex=shape,
                basePosition=[cx, cy, 0.5 * height],
            )
            self.world.call("changeDynamics", wall, -1, lateralFriction=_WALL_FRICTION,
                            restitution=0.0)

    def _place(self, body: BuiltBody, x_m: float, y_m: float, yaw_rad: float) -> None:
        position, orientation = self.world.call("getBasePositionAndOrientation", body.body_id)
        c, s = math.cos(yaw_rad), math.sin(yaw_rad)
        px, py, pz = position
        moved = [c * px - s * py + x_m, s * px + c * py + y_m, pz]
        turned = self.world.call(
            "multiplyTransforms", [0, 0, 0], yaw_quat(yaw_rad), [0, 0, 0], orientation
        )[1]
        self.world.call("resetBasePositionAndOrientation", body.body_id, moved, turned)

    def _drive(self, body: BuiltBody) -> RobotDrive:
        episode = self.settings.episode
        return RobotDrive(self.world, body, position_gain=episode.position_gain,
                          rules=episode.validity_rules)

    def _base_position(self, robot: ArenaRobot) -> tuple[float, float, float]:
        position = robot.drive.base_pose()[0]
        return (float(position[0]), float(position[1]), float(position[2]))

    def close(self) -> None:
        self.world.close()

    def __enter__(self) -> ArenaWorld:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()


__all__ = [
    "ArenaRobot",
    "ArenaSettings",
    "ArenaSnapshot",
    "ArenaWorld",
    "RobotRecord",
]
