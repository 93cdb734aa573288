"""The LocoKit quadruped learning online in one persistent simulation (paper 000 sec. 4-6.1).

The quadruped (:func:`bodies.locokit.quadruped_plan`) is driven by the Hopf CPG of ``brains.hopf``
(``make_brain("hopf", plan, omega_hz=0.7, mode="rotate")``: eight motor oscillators coupled to a
central clock, continuous rotation ``Theta = atan2(x, y)``, an angle on the circle that the crank
servos reach the short way). SPSA (``learners.spsa``, fixed gains, phases wrapping) optimizes
the eight phase shifts from all zeros. Learning is *online and
life-long*, as on the robot: one persistent :class:`ecosystem.sim.episode.Simulation`, never
reset; every SPSA candidate is simply switched in and run for ``T = 5 / omega`` seconds (five
steps, eq. 7), and its reward is ``|p(t+T) - p(t)| / T`` (horizontal distance; cm/s) measured on
that window. The CPG state carries over between windows (only the phase shifts change), so the
gait changes smoothly, like the robot's.

Falling over: the paper's robot learned on a boom and could not fall; ours walks free by
default and can. A window that ends with the body upside down scores 0 and the robot is put back
on its feet where it lies (:meth:`OnlineRobot.set_upright`, the experimenter's hand); results
count these ``falls``. Without this, learning finds that a robot on its back drives on its
actuator disks like wheels.

The boom (:func:`on_boom`, ``tol locokit ... --boom``): the robot is mounted on the paper's boom
(:class:`ecosystem.sim.boom.Boom`: 665 g lifted at the top of the body, no sideways motion, no
yaw relative to the arm, roll and pitch limited so that it cannot fall), and the reward is the
encoder's distance along the circle over the window divided by ``T``.

*Learning velocity* is the mean reward of the learning windows over the last part of learning;
*playback velocity* is the velocity of the learned parameters (SPSA's ``theta``) run without
learning on the same persistent robot.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.spatial.transform import Rotation

from bodies.plan import BodyPlan
from brains import make_brain
from brains.hopf import HopfController, HopfSpec, Setpoint
from ecosystem.life.windows import WindowLearning
from ecosystem.sim.boom import Boom
from ecosystem.sim.episode import EpisodeSettings, Simulation
from ecosystem.sim.outcome import Outcome
from ecosystem.sim.recording import EpisodeRecorder
from learners import make_learner
from learners.spsa import SpsaLearner

PI = math.pi

SPSA_PAIR = 2
"""Reward windows per SPSA iteration: one ask is the pair ``theta +- c Delta``."""

ZERO_GAIT: tuple[float, ...] = (0.0,) * 8
"""The initial gait of learning (sec. 5.2): all eight phase shifts 0."""

PAPER_TROT: tuple[float, ...] = (PI, PI, -PI, -PI, -PI, -PI, PI, PI)
"""The trot vector as sec. 5.2 states it: four phase shifts pi, four -pi (diagonal legs equal).

Phase shifts are angles, and pi and -pi are the same angle: this vector turns every actuator
half a turn relative to the all-zero gait, i.e. it *is* the all-zero gait shifted by half a
period. It is kept to report exactly that."""

DIAGONAL_TROT: tuple[float, ...] = (0.0, -PI / 2, PI, PI / 2, PI, PI / 2, 0.0, -PI / 2)
"""Our hand-designed trot (in active-joint order FL.front, FL.rear, FR..., HL..., HR...):
the diagonal pairs (FL, HR) and (FR, HL) half a period apart, and in every leg the rear crank's
phase shift a quarter period (pi/2) below the front crank's. Designed by hand in simulation:
with the opposite in-leg shift (+pi/2) the same trot walks at less than a third of the speed
(4.2 against 14.5 cm/s), so we kept this one."""

FALLEN = "fallen"
"""Window reason: the robot ended the window fallen over (reward 0, set back upright)."""

HIND_LEG_JOINTS: tuple[int, ...] = (4, 5)
"""Active-joint indices of the two actuators of the left hind leg (HL.front, HL.rear)."""

KNEE_JOINTS: tuple[int, ...] = (0, 2, 4, 6)
"""The four "knee" actuators: the front crank of every leg, which bends the knee p3 through
the front coupler (the rear crank swings the foot-carrying coupler, the "hip")."""


@dataclass(frozen=True, kw_only=True)
class GaitSettings:
    """Online gait learning (paper 000 sec. 4-5).

    * ``setpoint``: how the CPG's angle reaches the crank servos (``brains.hopf``): ``"circular"``
      (the paper's ``arctan`` setpoint, an angle on the circle that the servo reaches the short
      way) or ``"unwrapped"`` (whole turns counted: a crank that fell behind chases every lost
      turn at its torque limit, a hidden state the phase shifts do not describe).
    * ``wrap_phases``: SPSA treats the phase shifts as angles (``learners.spsa`` ``wrap``), so
      they move through pi = -pi instead of sticking to a bound.

    * ``omega_hz``: CPG frequency (0.7 Hz); ``steps_per_reward``: gait steps per reward
      window; the window is ``T = steps_per_reward / omega_hz`` (7.14 s, eq. 7).
    * ``spsa_a``, ``spsa_c``, ``spsa_epsilon``: SPSA gains in unit-box coordinates of the phase
      shifts (one unit = the range [-pi, pi], a full cycle). ``c = 0.025`` is +-9 degrees, as in
      sec. 5.2. The paper set ``a = 0.0015`` so that a *typical* velocity difference (1 cm/s on
      its robot) moves a phase 10.8 degrees; the typical difference here is about 2.5 times
      larger (``benchmarks/locokit_diagnostics.py``), so the same rule gives ``a = 0.0006``
      (with 0.0015 SPSA walks off even the trot). ``epsilon = 0.05`` caps a step at 18 degrees.
    * ``episode``: physics settings of the persistent simulation (its ``seconds`` is unused);
      its ``boom`` (:func:`on_boom`) mounts the robot on the paper's boom.
    * ``loop_erp``: Bullet's error-reduction parameter for the knee loop constraints (set with
      ``setPhysicsEngineParameter(erp=...)`` on the robot's world after building; per-constraint
      ``changeConstraint(erp=...)`` has no effect on multibody point-to-point constraints).
      Bullet's default (0.2) lets a knee drift apart by up to 5 cm when a foot strikes; with 0.8
      the knees stay within about 4 mm over minutes of walking (``tests/ecosystem/studies``).
    """

    omega_hz: float = 0.7
    steps_per_reward: int = 5
    setpoint: Setpoint = "circular"
    wrap_phases: bool = True
    spsa_a: float = 0.0006
    spsa_c: float = 0.025
    spsa_epsilon: float = 0.05
    loop_erp: float = 0.8
    episode: EpisodeSettings = field(
        default_factory=lambda: EpisodeSettings(settle_s=1.0, sample_hz=10.0)
    )

    @property
    def window_s(self) -> float:
        """Reward window T (s): ``steps_per_reward / omega_hz``."""
        return self.steps_per_reward / self.omega_hz

    @property
    def boom(self) -> Boom | None:
        """The boom the robot is mounted on (None: it walks free)."""
        return self.episode.boom


DEFAULT_GAIT_SETTINGS = GaitSettings()
"""The paper's settings (0.7 Hz, five-step windows, fixed SPSA gains, erp 0.8), free robot."""


def on_boom(settings: GaitSettings = DEFAULT_GAIT_SETTINGS, boom: Boom | None = None
            ) -> GaitSettings:
    """``settings`` with the robot mounted on ``boom`` (default: the paper's, :class:`Boom`)."""
    return replace(settings, episode=replace(settings.episode,
                                             boom=boom if boom is not None else Boom()))


def gait_brain(plan: BodyPlan, settings: GaitSettings = GaitSettings()) -> HopfSpec:
    """The Hopf CPG in rotate mode (8 motor oscillators + a central clock) for ``plan``.

    ``initial_phase="locked"`` starts every motor oscillator at its phase shift from the clock:
    started in phase with the clock, an oscillator asked for a shift of exactly pi would sit on
    the coupling's unstable equilibrium (sin(pi) = 0) for seconds before it moves away.
    """
    spec = make_brain("hopf", plan, omega_hz=settings.omega_hz, mode="rotate",
                      initial_phase="locked", setpoint=settings.setpoint)
    if not isinstance(spec, HopfSpec):
        raise TypeError("make_brain('hopf') must return a brains.hopf.HopfSpec")
    return spec


@dataclass(frozen=True, kw_only=True)
class Window:
    """One reward window: the phase shifts used, the velocity (eq. 7, cm/s) and the outcome."""

    phases: np.ndarray
    velocity_cm_s: float
    reason: str
    uprightness: float = 1.0
    """z component of the body's up axis at the end of the window (1 upright, -1 on its back)."""


class OnlineRobot:
    """The quadruped in one persistent simulation with one running CPG (life-long, no resets).

    :meth:`window` switches the CPG to new phase shifts (keeping its oscillator states) and runs
    one reward window; the reward is the horizontal distance the body covered in it divided by
    ``T`` (eq. 7, cm/s; on the boom the distance along its circle), or 0 if the physics broke
    (``reason`` says why). ``recorder`` (optional)
    receives every window's Outcome, e.g. a
    :class:`ecosystem.studies.locokit.recording.LifeRecording`.
    """

    def __init__(
        self,
        plan: BodyPlan,
        settings: GaitSettings = GaitSettings(),
        *,
        initial_phases: tuple[float, ...] = ZERO_GAIT,
        recorder: EpisodeRecorder | None = None,
        on_window: Callable[[], None] | None = None,
    ):
        self.plan = plan
        self.settings = settings
        self.spec = gait_brain(plan, settings)
        self.simulation = Simulation(plan, settings.episode)
        self.simulation.world.call("setPhysicsEngineParameter", erp=settings.loop_erp)
        self._start_height_m = float(self.simulation.world.call(
            "getBasePositionAndOrientation", self.simulation.body.body_id)[0][2])
        self.controller: HopfController = self.spec.controller(np.asarray(initial_phases))
        self.recorder = recorder
        self.on_window = on_window
        """Called after every window (progress)."""
        self.windows: list[Window] = []
        self.broken = ""
        """Why the physics broke (empty while fine); every later window then gives 0."""

    def window(self, phases: np.ndarray) -> float:
        """Run one window with ``phases``; its velocity (cm/s).

        A window that ends with the robot fallen over (body up-axis below horizontal) scores 0
        and the robot is set back on its feet (see :meth:`set_upright`): on the paper's boom it
        could not fall, and a robot on its back learns nothing about walking.
        """
        vector = np.asarray(phases, dtype=float)
        velocity = self._window(vector)
        if self.on_window is not None:
            self.on_window()
        return velocity

    def _window(self, vector: np.ndarray) -> float:
        if self.broken:
            self.windows.append(Window(phases=vector, velocity_cm_s=0.0, reason=self.broken))
            return 0.0
        self.controller.retune(vector)
        outcome = self.simulation.run(self.controller, self.settings.window_s,
                                      recorder=self.recorder)
        speed = "boom_speed_cm_s" if self.settings.boom is not None else "speed_cm_s"
        velocity = float(outcome.terms[speed]) if outcome.ok else 0.0
        if not outcome.ok:
            self.broken = outcome.reason
        up = float(Rotation.from_quat(outcome.base_orientations_xyzw[-1]).as_matrix()[2, 2])
        reason = outcome.reason
        if outcome.ok and up < 0.0:  # on the boom impossible (tilt limits below 90 degrees)
            velocity, reason = 0.0, FALLEN
            if self.settings.boom is None:
                self.set_upright(outcome)
        self.windows.append(Window(phases=vector, velocity_cm_s=velocity, reason=reason,
                                   uprightness=up))
        return velocity

    @property
    def falls(self) -> int:
        """How many windows ended with the robot fallen over (and set back on its feet)."""
        return sum(1 for w in self.windows if w.reason == FALLEN)

    def set_upright(self, outcome: Outcome) -> None:
        """Put the fallen body back on its feet where it lies, keeping its heading and joint
        angles: upright, 5 cm above its starting height, at rest (the experimenter's hand)."""
        world, body = self.simulation.world, self.simulation.body
        heading = Rotation.from_quat(outcome.base_orientations_xyzw[-1]).apply([1.0, 0.0, 0.0])
        yaw = Rotation.from_euler("z", math.atan2(heading[1], heading[0]))
        inertial = yaw * Rotation.from_quat(body.base_com_orientation_xyzw)
        x, y = (float(v) for v in outcome.base_positions_m[-1, :2])
        world.call("resetBasePositionAndOrientation", body.body_id,
                   [x, y, self._start_height_m + 0.05], inertial.as_quat().tolist())
        world.call("resetBaseVelocity", body.body_id, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])

    def fail(self, locked_joints: tuple[int, ...]) -> None:
        """Actuator failure: from the next window on these actuators stop where they are."""
        self.simulation.settings = replace(self.simulation.settings,
                                           locked_joints=tuple(locked_joints))

    def velocity(self, phases: np.ndarray, windows: int) -> float:
        """Mean velocity (cm/s) of ``windows`` windows with fixed ``phases`` (playback)."""
        return float(np.mean([self.window(phases) for _ in range(windows)]))

    def close(self) -> None:
        self.simulation.close()

    def __enter__(self) -> OnlineRobot:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@dataclass(frozen=True, kw_only=True)
class LearningTrace:
    """Online SPSA on a robot: rewards of every window and SPSA's theta after every iteration."""

    rewards_cm_s: tuple[float, ...]
    thetas: tuple[tuple[float, ...], ...]

    @property
    def final_theta(self) -> np.ndarray:
        return np.asarray(self.thetas[-1])

    def learning_velocity(self, fraction: float = 0.25) -> float:
        """Mean reward over the last ``fraction`` of the windows (cm/s)."""
        n = max(1, round(len(self.rewards_cm_s) * fraction))
        return float(np.mean(self.rewards_cm_s[-n:]))


def spsa_for(robot: OnlineRobot, start: np.ndarray, rng: np.random.Generator) -> SpsaLearner:
    """SPSA over the robot's phase shifts with the settings' fixed gains, from ``start``."""
    s = robot.settings
    learner = make_learner(
        "spsa", x0=np.asarray(start, dtype=float), bounds=robot.spec.bounds(), rng=rng,
        a=s.spsa_a, c=s.spsa_c, epsilon=s.spsa_epsilon, gains="fixed", wrap=s.wrap_phases,
    )
    if not isinstance(learner, SpsaLearner):
        raise TypeError("the spsa learner must be learners.spsa.SpsaLearner")
    return learner


def learn_online(robot: OnlineRobot, learner: SpsaLearner, iterations: int) -> LearningTrace:
    """``iterations`` SPSA iterations on the running robot, window by window
    (:class:`ecosystem.life.windows.WindowLearning`): each one is two reward windows
    (``theta + c Delta``, then ``theta - c Delta``), run back to back."""
    learning = WindowLearning(learner=learner, budget=SPSA_PAIR * iterations)
    thetas: list[tuple[float, ...]] = []
    while not learning.done:
        learning.observe(robot.window(np.asarray(learning.next_candidate(), dtype=float)))
        if learning.between_batches:
            thetas.append(tuple(float(v) for v in learner.theta))
    return LearningTrace(rewards_cm_s=learning.curve, thetas=tuple(thetas))


__all__ = [
    "DEFAULT_GAIT_SETTINGS",
    "DIAGONAL_TROT",
    "FALLEN",
    "HIND_LEG_JOINTS",
    "KNEE_JOINTS",
    "PAPER_TROT",
    "SPSA_PAIR",
    "ZERO_GAIT",
    "GaitSettings",
    "LearningTrace",
    "OnlineRobot",
    "Window",
    "gait_brain",
    "learn_online",
    "on_boom",
    "spsa_for",
]
