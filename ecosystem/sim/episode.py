"""Episodes: a body plan and a controller in a world, for T seconds, with fitness.

Timing. Physics steps every ``timestep_s`` (1/240 s); the controller runs every
``steps_per_control`` steps (``control_period_s = timestep_s * steps_per_control``, 60 Hz by
default). Before an episode the body *settles* for ``settle_s`` with all servos holding zero; the
fitness counts from the end of settling. At every control step the robot's
:class:`~ecosystem.sim.drive.RobotDrive` (the arena's too) reads the joint angles and velocities
(one ``getJointStates`` call, passive joints included), checks them, asks the controller for
targets and sends them in one ``setJointMotorControlArray`` call; the base pose
is read only when it is checked or sampled, or at every control step for a fitness that needs
the base's tilt (``"walk"``: its tilt series does not depend on ``sample_hz``, so recording an
episode leaves its fitness unchanged).

Sampling. The Outcome holds the state every ``1 / sample_hz`` seconds (``sample_hz`` divides the
control rate), starting at t = 0 (end of settling) and always including the final state:
base position (the base link's centre of mass) and orientation (the base link frame, which is the
world frame at the development pose), the joint angles read at that control step and the targets
sent at it (at the final sample, the last targets sent). ``times_s`` count from the start of the
run.

Validity. At every control step the joints, active and passive, are checked (NaN, the fastest
joint speed), and at :data:`CHECK_HZ` and at the final state the base (its travel since the last
check, and its height; see :mod:`ecosystem.sim.validity`), independently of
``sample_hz``. An invalid episode ends there with a reason and fitness 0; its arrays hold the
valid samples before the failure.

Stopping at a fall (``stop_at_fall``, fitness ``"walk"`` only): at :data:`CHECK_HZ` the tilt
series so far is checked for a fall (:func:`~ecosystem.sim.walk_fitness.has_fallen`); the first
check that sees one ends the episode there, with reason ``"ok"`` and its final sample. The walk
fitness of a fallen episode is 0 whatever follows the fall, so the fitness is the one of the
whole episode, in less time; the other terms (speed, variances) then cover the episode up to
the fall.

Locked joints (actuator failure): ``locked_joints`` are active-joint indices whose servos hold
the angle they had at the start of the run, whatever the controller asks.

Determinism. The same plan, controller and settings give bit-identical outcomes, in a fresh
world or in a reused one (:meth:`World.reset` before every :class:`Simulation`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from types import TracebackType
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from bodies.plan import BodyPlan
from bodies.rotations import link_frame_orientations, tilt_angles
from brains.base import Controller
from ecosystem.sim.boom import Boom, BoomMount
from ecosystem.sim.build import DEFAULT_POSITION_GAIN, BuiltBody, build_body
from ecosystem.sim.drive import RobotDrive
from ecosystem.sim.errors import SimError
from ecosystem.sim.fitness import NEEDS_TILT, check_fitness_name, trajectory_fitness
from ecosystem.sim.outcome import Outcome
from ecosystem.sim.recording import RECORDING_SAMPLE_HZ, EpisodeRecorder
from ecosystem.sim.robot_state import link_frames
from ecosystem.sim.validity import OK, ValidityRules
from ecosystem.sim.walk_fitness import WalkSettings, has_fallen
from ecosystem.sim.world import World, WorldSettings

CHECK_HZ = 10.0
"""Rate (Hz) at which the base's travel and height are checked (joints: every control step)."""


@dataclass(frozen=True, kw_only=True)
class EpisodeSettings:
    """How one episode runs (see the module doc for the timing).

    * ``seconds``: evaluation time after settling (s); rounded to whole control periods.
    * ``timestep_s``: physics step (s). ``steps_per_control``: physics steps per control step.
    * ``settle_s``: time the body rests with servos at zero before the controller starts (s).
    * ``sample_hz``: trajectory sampling rate (Hz), a divisor of the control rate.
    * ``fitness``: name in :data:`ecosystem.sim.fitness.FITNESS_FUNCTIONS` (``"speed"``, cm/s;
      ``"walk"``, paper 003's speed and stability, with its settings in ``walk``).
    * ``locked_joints``: active-joint indices held at their start angle (actuator failure).
    * ``position_gain``: servo gain; commanded joint speed = gain * angle error / timestep,
      clamped to the servo's max speed (0.1 at 1/240 s is a 42 ms time constant).
    * ``flung_speed_m_s`` / ``flung_height_m``: the base moving faster than this on average between
      two checks (0.1 s apart), or its centre of mass higher than this, ends the episode as
      ``"flung"``.
    * ``exploding_joint_speed_rad_s``: a joint faster than this ends it as ``"exploding"``
      (servos top out near 6-10 rad/s).
    * ``stop_at_fall``: end a ``"walk"`` episode at the check that sees the robot fallen (module
      doc); the same fitness, shorter episodes.
    * ``boom``: mount the body on a :class:`~ecosystem.sim.boom.Boom` (paper 000's lift and
      guide, :mod:`ecosystem.sim.boom`) when it is built; the Outcome's terms then add
      ``boom_travel_m`` (signed distance along the circle) and ``boom_speed_cm_s``.
    """

    seconds: float = 30.0
    timestep_s: float = 1.0 / 240.0
    steps_per_control: int = 4
    settle_s: float = 1.0
    sample_hz: float = 10.0
    fitness: str = "speed"
    locked_joints: tuple[int, ...] = ()
    world: WorldSettings = field(default_factory=WorldSettings)
    position_gain: float = DEFAULT_POSITION_GAIN
    flung_speed_m_s: float = 5.0
    flung_height_m: float = 2.0
    exploding_joint_speed_rad_s: float = 100.0
    walk: WalkSettings = field(default_factory=WalkSettings)
    stop_at_fall: bool = False
    boom: Boom | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.seconds) and self.seconds >= 0.0):
            raise SimError(f"EpisodeSettings.seconds must be finite and >= 0, got {self.seconds}")
        if not self.timestep_s > 0.0:
            raise SimError(f"EpisodeSettings.timestep_s must be > 0, got {self.timestep_s}")
        if not (isinstance(self.steps_per_control, int) and self.steps_per_control >= 1):
            raise SimError(
                f"EpisodeSettings.steps_per_control must be an int >= 1, "
                f"got {self.steps_per_control!r}"
            )
        if not (math.isfinite(self.settle_s) and self.settle_s >= 0.0):
            raise SimError(f"EpisodeSettings.settle_s must be finite and >= 0, got {self.settle_s}")
        ratio = self.control_hz / self.sample_hz if self.sample_hz > 0 else 0.0
        if not (ratio >= 1.0 - 1e-9 and abs(ratio - round(ratio)) < 1e-6):
            raise SimError(
                f"EpisodeSettings.sample_hz ({self.sample_hz}) must divide the control rate "
                f"({self.control_hz:g} Hz)"
            )
        check_fitness_name(self.fitness)
        if self.stop_at_fall and self.fitness not in NEEDS_TILT:
            raise SimError(f"EpisodeSettings.stop_at_fall needs fitness 'walk', "
                           f"not {self.fitness!r}")
        if not self.position_gain > 0.0:
            raise SimError(f"EpisodeSettings.position_gain must be > 0, got {self.position_gain}")
        if any(int(i) != i or i < 0 for i in self.locked_joints):
            raise SimError(
                f"EpisodeSettings.locked_joints must be active-joint indices >= 0, "
                f"got {self.locked_joints}"
            )

    @property
    def validity_rules(self) -> ValidityRules:
        """The limits of a valid robot, its base checked every :attr:`controls_per_check`
        control steps."""
        return ValidityRules(
            max_joint_speed_rad_s=self.exploding_joint_speed_rad_s,
            max_base_travel_m=self.flung_speed_m_s * self.control_period_s
            * self.controls_per_check,
            max_base_height_m=self.flung_height_m,
        )

    @property
    def control_period_s(self) -> float:
        """Control period (s) = timestep_s * steps_per_control."""
        return self.timestep_s * self.steps_per_control

    @property
    def control_hz(self) -> float:
        return 1.0 / self.control_period_s

    @property
    def controls_per_sample(self) -> int:
        """Control steps between two trajectory samples."""
        return round(self.control_hz / self.sample_hz)

    @property
    def controls_per_check(self) -> int:
        """Control steps between two checks of the base (travel, height): about 10 Hz."""
        return max(1, round(self.control_hz / CHECK_HZ))

    @property
    def settle_steps(self) -> int:
        return round(self.settle_s / self.timestep_s)

    def control_steps(self, seconds: float) -> int:
        """Number of control steps that ``seconds`` of simulated time take (rounded)."""
        return round(seconds / self.control_period_s)


def recording_settings(settings: EpisodeSettings) -> EpisodeSettings:
    """``settings`` sampled near :data:`~ecosystem.sim.recording.RECORDING_SAMPLE_HZ` (the
    nearest divisor of the control rate at or below it), for every recorded episode.

    Sampling only reads the state, so the episode itself (and its fitness) is unchanged.
    """
    per_sample = max(1, math.ceil(settings.control_hz / RECORDING_SAMPLE_HZ - 1e-9))
    return replace(settings, sample_hz=settings.control_hz / per_sample)


class _Samples:
    """Preallocated sample arrays of one run (and link frames when recording)."""

    def __init__(self, n: int, n_joints: int, n_links: int, with_links: bool):
        self.count = 0
        self.times = np.empty(n)
        self.positions = np.empty((n, 3))
        self.orientations = np.empty((n, 4))
        self.angles = np.empty((n, n_joints))
        self.targets = np.empty((n, n_joints))
        self.links = np.empty((n, n_links, 7)) if with_links else None
        self.control_poses: list[tuple[Any, Any]] = []
        """The base pose at every control step (only for fitness functions that need it)."""

    def add(
        self, t: float, pose: tuple[Any, Any], angles: np.ndarray, targets: list[float]
    ) -> int:
        row = self.count
        self.times[row] = t
        self.positions[row] = pose[0]
        self.orientations[row] = pose[1]
        self.angles[row] = angles
        self.targets[row] = targets
        self.count += 1
        return row


class Simulation:
    """A persistent world with one body, for episodes that continue each other (paper 000).

    The constructor builds ``plan`` (in ``world`` after :meth:`World.reset` if one is given, else
    in a new World that it owns and closes) and lets it settle. Each :meth:`run` continues from
    the current physical state with a fresh controller whose clock starts at 0.
    """

    def __init__(
        self, plan: BodyPlan, settings: EpisodeSettings | None = None, *, world: World | None = None
    ):
        self.settings = settings if settings is not None else EpisodeSettings()
        n_active = len(plan.active_joints)
        bad = [i for i in self.settings.locked_joints if i >= n_active]
        if bad:
            raise SimError(
                f"locked_joints {bad} out of range: plan {plan.name!r} has {n_active} active joints"
            )
        self._owns_world = world is None
        if world is None:
            world = World(self.settings.world, timestep_s=self.settings.timestep_s)
        else:
            world.reset(settings=self.settings.world, timestep_s=self.settings.timestep_s)
        self.world = world
        self.plan = plan
        try:
            self.body: BuiltBody = build_body(
                world, plan, position_gain=self.settings.position_gain
            )
            self.drive = RobotDrive(world, self.body, position_gain=self.settings.position_gain,
                                    rules=self.settings.validity_rules)
            self.boom: BoomMount | None = (
                BoomMount(world, self.body, self.settings.boom)
                if self.settings.boom is not None else None
            )
        except BaseException:
            self.close()
            raise
        self.time_s = 0.0
        """Simulated time since the body was built (s), settling included."""
        world.step(self.settings.settle_steps)
        self.time_s += self.settings.settle_steps * self.settings.timestep_s

    def run(
        self,
        controller: Controller,
        seconds: float | None = None,
        *,
        recorder: EpisodeRecorder | None = None,
    ) -> Outcome:
        """Run ``controller`` for ``seconds`` (default: the settings') and return the Outcome."""
        started = time.perf_counter()
        seconds = self.settings.seconds if seconds is None else float(seconds)
        if not (math.isfinite(seconds) and seconds >= 0.0):
            raise SimError(f"episode seconds must be finite and >= 0, got {seconds}")
        arc_m = self.boom.arc_m() if self.boom is not None else 0.0
        samples, reason, n_done = self._loop(controller, seconds, recorder is not None)
        outcome = self._outcome(samples, reason, n_done, time.perf_counter() - started)
        if self.boom is not None:
            outcome = self._with_boom_terms(outcome, self.boom.arc_m() - arc_m)
        if recorder is not None and samples.links is not None:
            recorder.record_episode(
                self.plan, outcome, link_motions=self._link_motions(samples.links[: samples.count])
            )
        return outcome

    def _loop(
        self, controller: Controller, seconds: float, with_links: bool
    ) -> tuple[_Samples, str, int]:
        """The control steps of one run (the robot's own step is its :class:`RobotDrive`'s):
        local names, the base pose read only when it is checked or sampled or its tilt
        needed."""
        s, drive = self.settings, self.drive
        n_control, per_sample = s.control_steps(seconds), s.controls_per_sample
        samples = _Samples(
            n_control // per_sample + 1 + (1 if n_control % per_sample else 0),
            drive.n, len(self.plan.links), with_links,
        )
        step, client = self.world.pybullet.stepSimulation, self.world.client
        period, steps_per_control = s.control_period_s, s.steps_per_control
        per_check, rules = s.controls_per_check, drive.rules
        drive.locked = list(s.locked_joints)
        drive.held = np.array(drive.read_joints()[1])[drive.locked]
        targets: list[float] = [0.0] * drive.n
        pose = drive.base_pose()
        checked = pose[0]
        reason, i = OK, 0
        every_pose = s.fitness in NEEDS_TILT
        poses = samples.control_poses
        watch_fall, fall_checked = s.stop_at_fall, 0
        for i in range(n_control + 1):
            reason, angle_list, velocity_list = drive.read_joints()
            if reason != OK:
                break
            last = i == n_control  # the final state is always sampled and checked
            sample, check = last or i % per_sample == 0, last or i % per_check == 0
            if sample or check or every_pose:
                pose = drive.base_pose()
                if every_pose:
                    poses.append(pose)
            if check:
                reason = rules.base(pose[0], checked)
                if reason != OK:
                    break
                checked = pose[0]
                if watch_fall and not last:
                    last = self._fall_seen(poses, fall_checked)  # a fall ends the episode here
                    fall_checked = len(poses)
            sensors = drive.sensors(i * period, angle_list, velocity_list)
            if last:
                self._sample(samples, i * period, pose, sensors.joint_angles_rad, targets)
                break
            reason, targets = drive.targets(controller, period, sensors)
            if reason != OK:
                break
            if sample:
                self._sample(samples, i * period, pose, sensors.joint_angles_rad, targets)
            drive.send(targets)
            for _ in range(steps_per_control):
                step(physicsClientId=client)
        self.time_s += i * period
        return samples, reason, i

    def _fall_seen(self, poses: list[tuple[Any, Any]], checked: int) -> bool:
        """Whether the control poses after the first ``checked`` show a fall (each pose's tilt
        is its own, so a fall among them is a fall of the whole series)."""
        tilts, heights = self._tilt_series(poses[checked:])
        start_height = float(poses[0][0][2])
        return bool(len(heights)) and has_fallen(tilts, heights, start_height, self.settings.walk)

    def _sample(
        self, samples: _Samples, t: float, pose: tuple[Any, Any], angles: np.ndarray,
        targets: list[float],
    ) -> None:
        row = samples.add(t, pose, angles, targets)
        if samples.links is not None:
            samples.links[row] = link_frames(self.world, self.body, pose)

    def _link_motions(self, frames: np.ndarray) -> np.ndarray:
        """(n, L, 7) rigid motions (translation, quaternion) from the development pose.

        A point ``x`` of link ``l`` at the plan's development pose is at
        ``R(q) @ x + t`` at that sample, with ``(t, q) = motions[sample, l]``.
        """
        motions = frames.copy()
        if len(frames) == 0:
            return motions
        motions[:, 0, 3:] = self._base_frames(frames[:, 0, 3:])
        origins = self.body.frame_origins_m - np.array([0.0, 0.0, self.body.lift_m])
        flat = motions.reshape(-1, 7)
        rotated = Rotation.from_quat(flat[:, 3:]).apply(np.tile(origins, (len(frames), 1)))
        flat[:, :3] -= rotated
        return flat.reshape(frames.shape)

    def _outcome(self, samples: _Samples, reason: str, n_done: int, wall_s: float) -> Outcome:
        n = samples.count
        seconds = n_done * self.settings.control_period_s
        positions = samples.positions[:n]
        duration = float(samples.times[n - 1]) if n and reason != OK else seconds
        tilts, heights = self._tilt_series(samples.control_poses)
        fitness, terms = trajectory_fitness(self.settings.fitness, positions, duration, reason,
                                  tilts_rad=tilts, heights_m=heights, walk=self.settings.walk)
        return Outcome(
            fitness=fitness,
            terms=terms,
            reason=reason,
            seconds_simulated=seconds,
            times_s=samples.times[:n],
            base_positions_m=positions,
            base_orientations_xyzw=self._base_frames(samples.orientations[:n]),
            joint_angles_rad=samples.angles[:n],
            joint_targets_rad=samples.targets[:n],
            wall_s=wall_s,
            joint_names=tuple(j.name for j in self.plan.active_joints),
        )

    @staticmethod
    def _with_boom_terms(outcome: Outcome, travel_m: float) -> Outcome:
        """``outcome`` with the boom's encoder terms: travel along the circle (m, signed) and
        its speed (cm/s, 0 for an invalid episode)."""
        duration = float(outcome.terms.get("duration_s", 0.0))
        speed = 100.0 * abs(travel_m) / duration if duration > 0.0 and outcome.ok else 0.0
        terms = {**outcome.terms, "boom_travel_m": travel_m, "boom_speed_cm_s": speed}
        return replace(outcome, terms=terms)

    def _base_frames(self, inertial_xyzw: np.ndarray) -> np.ndarray:
        """Base link frame orientations (n, 4) from PyBullet's base inertial-frame ones."""
        return link_frame_orientations(inertial_xyzw, self.body.base_com_orientation_xyzw)

    def _tilt_series(self, poses: list[tuple[Any, Any]]) -> tuple[np.ndarray, np.ndarray]:
        """(tilt angles (n, 3), base heights (n,)) of the base poses read at control steps."""
        if not poses:
            return np.zeros((0, 3)), np.zeros(0)
        quats = self._base_frames(np.array([pose[1] for pose in poses]))
        return tilt_angles(quats), np.array([pose[0][2] for pose in poses])

    def close(self) -> None:
        """Close the world if this Simulation created it (a borrowed world stays open)."""
        if self._owns_world:
            self.world.close()

    def __enter__(self) -> Simulation:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()


def run_episode(
    plan: BodyPlan,
    controller: Controller,
    settings: EpisodeSettings | None = None,
    *,
    recorder: EpisodeRecorder | None = None,
    world: World | None = None,
) -> Outcome:
    """Build ``plan``, settle it, run ``controller`` for ``settings.seconds``; the Outcome.

    ``world``: reuse this World (it is reset first and left open) instead of a fresh one; the
    result is bit-identical. ``wall_s`` covers the whole episode, building included.
    """
    started = time.perf_counter()
    with Simulation(plan, settings, world=world) as simulation:
        outcome = simulation.run(controller, recorder=recorder)
    return replace(outcome, wall_s=time.perf_counter() - started)


__all__ = ["EpisodeSettings", "Outcome", "Simulation", "recording_settings", "run_episode"]
