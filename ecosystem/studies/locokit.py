"""The LocoKit experiments of paper 000: online gait learning, actuator failures, leg design.

Online gait learning (sec. 4-6.1)
---------------------------------
The quadruped (:func:`bodies.locokit.quadruped_plan`) is driven by the Hopf CPG of room brains
(``make_brain("hopf", plan, omega_hz=0.7, mode="rotate")``: eight motor oscillators coupled to a
central clock, continuous rotation ``Theta = atan2(x, y)`` unwrapped). SPSA (room learners,
fixed gains) optimizes the eight phase shifts from all zeros. Learning is *online and
life-long*, as on the robot: one persistent :class:`ecosystem.sim.episode.Simulation`, never
reset; every SPSA candidate is simply switched in and run for ``T = 5 / omega`` seconds (five
steps, eq. 7), and its reward is ``|p(t+T) - p(t)| / T`` (horizontal distance; cm/s) measured on
that window. The CPG state carries over between windows (only the phase shifts change), so the
gait changes smoothly, like the robot's.

Falling over: the paper's robot learned on a boom and could not fall; ours can. A window that
ends with the body upside down scores 0 and the robot is put back on its feet where it lies
(:meth:`OnlineRobot.set_upright`, the experimenter's hand); results count these ``falls``.
Without this, learning finds that a robot on its back drives on its actuator disks like wheels.

*Learning velocity* is the mean reward of the learning windows over the last part of learning;
*playback velocity* is the velocity of the learned parameters (SPSA's ``theta``) run without
learning on the same persistent robot.

Leg design (sec. 6.3)
---------------------
SPSA over the six stick lengths of :class:`bodies.locokit.LegDesign` (unit-box coordinates inside
:class:`bodies.locokit.LegLimits`), from the manual design, maximizing eq. 8. The normalizing
extremes (A_max, S_max, L_min) come from three separate runs that optimize one term each
(:func:`find_leg_extremes`), as the paper did.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from bodies.locokit import (
    MANUAL_LEG,
    LegDesign,
    LegFitnessWeights,
    LegLimits,
    evaluate_leg,
)
from bodies.plan import BodyPlan
from brains import make_brain
from brains.hopf import HopfController, HopfSpec
from ecosystem.experiment.config import ConfigError
from ecosystem.sim.episode import EpisodeSettings, Outcome, Simulation
from learners import make_learner
from learners.spsa import SpsaLearner

# --------------------------------------------------------------------------------------------
# Leg-design optimization (sec. 6.3)
# --------------------------------------------------------------------------------------------

DEFAULT_LEG_LIMITS = LegLimits()


@dataclass(frozen=True, kw_only=True)
class LegSpsaSettings:
    """SPSA on the leg's six lengths, in unit-box coordinates (fractions of each stick's range).

    ``c = 0.025`` is the paper's perturbation (here 2.5 % of a stick's range, 1-4 mm);
    ``a = 0.05`` moves a length by 0.5 % of its range per 0.1 fitness-per-unit gradient;
    ``epsilon = 0.02`` caps a step at 2 % of the range. The paper does not give its gains for
    this run; these make its ~200-iteration budget enough to converge (Fig. 6).
    """

    iterations: int = 200
    a: float = 0.05
    c: float = 0.025
    epsilon: float = 0.02


@dataclass(frozen=True, kw_only=True)
class LegOptimization:
    """Result of one leg-design run: the start and end design, their evaluation, the curve."""

    start: LegDesign
    best: LegDesign
    start_fitness: float
    best_fitness: float
    curve: tuple[float, ...]
    """Fitness of the current design (SPSA's theta) after every iteration."""
    terms: dict[str, float] = field(default_factory=dict)


def optimize_leg(
    *,
    rng: np.random.Generator,
    start: LegDesign = MANUAL_LEG,
    objective: Callable[[LegDesign], float] | None = None,
    settings: LegSpsaSettings = LegSpsaSettings(),
    limits: LegLimits = DEFAULT_LEG_LIMITS,
) -> LegOptimization:
    """SPSA over the six stick lengths from ``start``; ``objective`` defaults to eq. 8."""
    weights = LegFitnessWeights()
    score = objective or (lambda design: evaluate_leg(design, weights, limits).fitness)
    low, high = limits.low_high()
    learner = make_learner(
        "spsa", x0=start.as_array(), bounds=(low, high), rng=rng,
        a=settings.a, c=settings.c, epsilon=settings.epsilon,
    )
    if not isinstance(learner, SpsaLearner):
        raise TypeError("the spsa learner must be learners.spsa.SpsaLearner")
    best, best_fitness = start, score(start)
    start_fitness = best_fitness
    curve: list[float] = []
    for _ in range(settings.iterations):
        candidates = learner.ask()
        learner.tell(candidates, [score(LegDesign.from_array(c)) for c in candidates])
        current = LegDesign.from_array(learner.theta)
        fitness = score(current)
        curve.append(fitness)
        if fitness > best_fitness:
            best, best_fitness = current, fitness
    evaluation = evaluate_leg(best, weights, limits)
    return LegOptimization(
        start=start, best=best, start_fitness=start_fitness, best_fitness=best_fitness,
        curve=tuple(curve),
        terms={"area_mm2": evaluation.area_mm2, "step_mm": evaluation.step_mm,
               "total_length_mm": evaluation.total_length_mm},
    )


def find_leg_extremes(
    *, rng: np.random.Generator, settings: LegSpsaSettings = LegSpsaSettings(),
    limits: LegLimits = DEFAULT_LEG_LIMITS,
) -> dict[str, float]:
    """A_max, S_max and L_min of eq. 8 by three separate SPSA runs, one term each (sec. 6.3).

    Each run maximizes its term relative to the manual design's value (``A/A0``, ``S/S0``,
    ``L0/L``) subject to the same hard constraints (0 if broken).
    """
    reference = evaluate_leg(MANUAL_LEG, limits=limits)

    def term(name: str) -> Callable[[LegDesign], float]:
        def value(design: LegDesign) -> float:
            e = evaluate_leg(design, limits=limits)
            if not e.feasible:
                return 0.0
            if name == "area":
                return e.area_mm2 / reference.area_mm2
            if name == "step":
                return e.step_mm / reference.step_mm
            return reference.total_length_mm / e.total_length_mm
        return value

    runs = {name: optimize_leg(rng=rng, objective=term(name), settings=settings, limits=limits)
            for name in ("area", "step", "length")}
    return {
        "area_max_mm2": runs["area"].best_fitness * reference.area_mm2,
        "step_max_mm": runs["step"].best_fitness * reference.step_mm,
        "length_min_mm": reference.total_length_mm / runs["length"].best_fitness,
    }




# --------------------------------------------------------------------------------------------
# Gaits: the hand-designed ones and the CPG on a persistent robot
# --------------------------------------------------------------------------------------------

PI = math.pi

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

    * ``omega_hz``: CPG frequency (0.7 Hz); ``steps_per_reward``: gait steps per reward
      window; the window is ``T = steps_per_reward / omega_hz`` (7.14 s, eq. 7).
    * ``spsa_a``, ``spsa_c``, ``spsa_epsilon``: SPSA gains in unit-box coordinates of the phase
      shifts (one unit = the range [-pi, pi], a full cycle). ``c = 0.025`` is +-9 degrees and
      ``a = 0.0015`` moves a phase 10.8 degrees per 1 cm/s velocity difference, as in sec. 5.2;
      ``epsilon = 0.05`` caps a step at 18 degrees.
    * ``episode``: physics settings of the persistent simulation (its ``seconds`` is unused).
    * ``loop_erp``: Bullet's error-reduction parameter for the knee loop constraints (set with
      ``setPhysicsEngineParameter(erp=...)`` on the robot's world after building; per-constraint
      ``changeConstraint(erp=...)`` has no effect on multibody point-to-point constraints).
      Bullet's default (0.2) lets a knee drift apart by up to 5 cm when a foot strikes; with 0.8
      the knees stay within about 4 mm over minutes of walking (``tests/ecosystem``).
    """

    omega_hz: float = 0.7
    steps_per_reward: int = 5
    spsa_a: float = 0.0015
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


def gait_brain(plan: BodyPlan, settings: GaitSettings = GaitSettings()) -> HopfSpec:
    """The Hopf CPG in rotate mode (8 motor oscillators + a central clock) for ``plan``.

    ``initial_phase="locked"`` starts every motor oscillator at its phase shift from the clock:
    started in phase with the clock, an oscillator asked for a shift of exactly pi would sit on
    the coupling's unstable equilibrium (sin(pi) = 0) for seconds before it moves away.
    """
    spec = make_brain("hopf", plan, omega_hz=settings.omega_hz, mode="rotate",
                      initial_phase="locked")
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
    ``T`` (eq. 7, cm/s), or 0 if the physics broke (``reason`` says why). ``recorder`` (optional)
    receives every window's Outcome, e.g. a :class:`LifeRecording`.
    """

    def __init__(
        self,
        plan: BodyPlan,
        settings: GaitSettings = GaitSettings(),
        *,
        initial_phases: tuple[float, ...] = ZERO_GAIT,
        recorder: LifeRecording | None = None,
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
        if self.broken:
            self.windows.append(Window(phases=vector, velocity_cm_s=0.0, reason=self.broken))
            return 0.0
        self.controller.retune(vector)
        outcome = self.simulation.run(self.controller, self.settings.window_s,
                                      recorder=self.recorder)
        velocity = float(outcome.terms["speed_cm_s"]) if outcome.ok else 0.0
        if not outcome.ok:
            self.broken = outcome.reason
        up = float(Rotation.from_quat(outcome.base_orientations_xyzw[-1]).as_matrix()[2, 2])
        reason = outcome.reason
        if outcome.ok and up < 0.0:
            velocity, reason = 0.0, FALLEN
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
        a=s.spsa_a, c=s.spsa_c, epsilon=s.spsa_epsilon, gains="fixed",
    )
    if not isinstance(learner, SpsaLearner):
        raise TypeError("the spsa learner must be learners.spsa.SpsaLearner")
    return learner


def learn_online(robot: OnlineRobot, learner: SpsaLearner, iterations: int) -> LearningTrace:
    """``iterations`` SPSA iterations on the running robot: each one is two reward windows
    (``theta + c Delta``, then ``theta - c Delta``), run back to back."""
    rewards: list[float] = []
    thetas: list[tuple[float, ...]] = []
    for _ in range(iterations):
        candidates = learner.ask()
        fitness = [robot.window(candidate) for candidate in candidates]
        learner.tell(candidates, fitness)
        rewards.extend(fitness)
        thetas.append(tuple(float(v) for v in learner.theta))
    return LearningTrace(rewards_cm_s=tuple(rewards), thetas=tuple(thetas))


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
        from ecosystem.runs.recorder import RerunRecorder

        if self._plan is None:
            raise ValueError("nothing was recorded")
        outcome, motions = self.combined()
        with RerunRecorder(path, prefix="life") as recorder:
            recorder.record_episode(self._plan, outcome, link_motions=motions)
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


# --------------------------------------------------------------------------------------------
# Experiments
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, kw_only=True)
class GaitBudget:
    """Lengths of the gait experiments (SPSA iterations are two reward windows each)."""

    iterations: int = 50
    """Learning iterations per trial: 50 x 2 x 7.14 s = 11.9 simulated minutes (the robot
    learned for 20 minutes, converging in about 8)."""
    playback_windows: int = 6
    """Reward windows of a playback (42.9 s), after one window of transition."""
    failure_iterations: int = 40
    """Learning iterations after an actuator failure."""


def fixed_gait_velocity(
    plan: BodyPlan, phases: tuple[float, ...], *, windows: int,
    settings: GaitSettings = GaitSettings(),
) -> float:
    """Mean velocity (cm/s) of a fixed gait on a fresh robot, after one window of start-up."""
    with OnlineRobot(plan, settings, initial_phases=phases) as robot:
        robot.window(np.asarray(phases))
        return robot.velocity(np.asarray(phases), windows)


def gait_trial(
    plan: BodyPlan, *, seed: int, budget: GaitBudget = GaitBudget(),
    settings: GaitSettings = GaitSettings(), rrd_path: str | None = None,
) -> dict[str, Any]:
    """One learning trial from all zeros: learning velocity, then playback of SPSA's theta.

    With ``rrd_path`` the whole life (learning and playback) is written there (Rerun).
    """
    rng = np.random.default_rng(seed)
    recording = LifeRecording() if rrd_path else None
    with OnlineRobot(plan, settings, recorder=recording) as robot:
        learner = spsa_for(robot, np.asarray(ZERO_GAIT), rng)
        trace = learn_online(robot, learner, budget.iterations)
        theta = trace.final_theta
        robot.window(theta)  # transition into playback
        playback = robot.velocity(theta, budget.playback_windows)
        if recording is not None and rrd_path:
            recording.write(rrd_path, robot, description=(
                f"LocoKit quadruped learning online (SPSA on 8 phase shifts, seed {seed}): "
                f"{budget.iterations} iterations, then playback of the learned gait."))
        return {
            "seed": seed,
            "learning_cm_s": trace.learning_velocity(),
            "playback_cm_s": playback,
            "learned_phases_rad": [float(v) for v in theta],
            "rewards_cm_s": list(trace.rewards_cm_s),
            "broken": robot.broken,
            "falls": robot.falls,
        }


def learning_experiment(
    plan: BodyPlan, *, trials: int = 5, seed: int = 0, budget: GaitBudget = GaitBudget(),
    settings: GaitSettings = GaitSettings(), rrd_path: str | None = None,
) -> dict[str, Any]:
    """Sec. 6.1 / Table 1: the fixed gaits (all-zero start, paper trot vector, our diagonal
    trot) and ``trials`` learning trials (seeds ``seed .. seed + trials - 1``).

    ``learning_cost`` is 1 - mean learning velocity / mean playback velocity (paper: 11.6 %).
    ``rrd_path`` records the first trial's life.
    """
    windows = budget.playback_windows
    fixed = {
        "zero_start_cm_s": fixed_gait_velocity(plan, ZERO_GAIT, windows=windows,
                                               settings=settings),
        "paper_trot_cm_s": fixed_gait_velocity(plan, PAPER_TROT, windows=windows,
                                               settings=settings),
        "diagonal_trot_cm_s": fixed_gait_velocity(plan, DIAGONAL_TROT, windows=windows,
                                                  settings=settings),
    }
    results = [
        gait_trial(plan, seed=seed + k, budget=budget, settings=settings,
                   rrd_path=rrd_path if k == 0 else None)
        for k in range(trials)
    ]
    learning = float(np.mean([r["learning_cm_s"] for r in results]))
    playback = float(np.mean([r["playback_cm_s"] for r in results]))
    return {
        "experiment": "learn",
        "window_s": settings.window_s,
        "iterations": budget.iterations,
        **fixed,
        "trials": results,
        "mean_learning_cm_s": learning,
        "mean_playback_cm_s": playback,
        "learning_cost": 1.0 - learning / playback if playback > 0 else math.nan,
        "playback_beats_zero_start_in_every_trial": all(
            r["playback_cm_s"] > fixed["zero_start_cm_s"] for r in results),
    }


FAILURES: dict[str, tuple[int, ...]] = {"hind-leg": HIND_LEG_JOINTS, "knees": KNEE_JOINTS}
"""The two failures of sec. 6.2 (active-joint indices that stop)."""


def failure_experiment(
    plan: BodyPlan, failure: str, *, seed: int = 0, budget: GaitBudget = GaitBudget(),
    settings: GaitSettings = GaitSettings(), rrd_path: str | None = None,
) -> dict[str, Any]:
    """Sec. 6.2 on one robot life: learn from all zeros, play the gait back (velocity before the
    failure), stop the ``failure``'s actuators where they are, play the same gait back (after,
    without learning), then keep learning (after, with learning: the learning velocity and the
    playback of the readapted gait)."""
    if failure not in FAILURES:
        raise ConfigError(f"unknown failure {failure!r} (known: {', '.join(FAILURES)})")
    rng = np.random.default_rng(seed)
    recording = LifeRecording() if rrd_path else None
    windows = budget.playback_windows
    with OnlineRobot(plan, settings, recorder=recording) as robot:
        learner = spsa_for(robot, np.asarray(ZERO_GAIT), rng)
        before_trace = learn_online(robot, learner, budget.iterations)
        theta = before_trace.final_theta
        robot.window(theta)
        before = robot.velocity(theta, windows)
        robot.fail(FAILURES[failure])
        robot.window(theta)
        after_no_learning = robot.velocity(theta, windows)
        after_trace = learn_online(robot, learner, budget.failure_iterations)
        readapted = after_trace.final_theta
        robot.window(readapted)
        after_playback = robot.velocity(readapted, windows)
        if recording is not None and rrd_path:
            recording.write(rrd_path, robot, description=f"LocoKit failure {failure}")
        return {
            "experiment": "failure",
            "failure": failure,
            "locked_joints": [robot.spec.topology.joint_names[i] for i in FAILURES[failure]],
            "seed": seed,
            "before_cm_s": before,
            "after_without_learning_cm_s": after_no_learning,
            "after_learning_cm_s": after_trace.learning_velocity(),
            "after_learned_playback_cm_s": after_playback,
            "broken": robot.broken,
            "falls": robot.falls,
        }


def legs_experiment(
    *, seed: int = 0, settings: LegSpsaSettings = LegSpsaSettings(),
    gait_budget: GaitBudget = GaitBudget(), gait: GaitSettings = GaitSettings(),
    rrd_path: str | None = None, narrow: bool = False,
) -> dict[str, Any]:
    """Sec. 6.3-6.4: SPSA on the six stick lengths (eq. 8) from the manual leg, then the
    quadruped with the optimized legs in PyBullet: the diagonal trot, and a learning trial
    (``rrd_path`` records it), next to the manual legs' trot. ``narrow`` adds sec. 6.4's narrow
    legal reachable space (:func:`bodies.locokit.narrow_limits`) to the hard constraints."""
    from bodies.locokit import QuadrupedDesign, narrow_limits, quadruped_plan

    limits = narrow_limits() if narrow else DEFAULT_LEG_LIMITS
    optimization = optimize_leg(rng=np.random.default_rng(seed), settings=settings,
                                limits=limits)
    start = evaluate_leg(optimization.start, limits=limits)
    best = evaluate_leg(optimization.best, limits=limits)
    manual_plan = quadruped_plan()
    optimized_plan = quadruped_plan(QuadrupedDesign(leg=optimization.best))
    windows = gait_budget.playback_windows
    walk = gait_trial(optimized_plan, seed=seed, budget=gait_budget, settings=gait,
                      rrd_path=rrd_path)
    return {
        "experiment": "legs",
        "seed": seed,
        "narrow": narrow,
        "iterations": settings.iterations,
        "manual": {"design_mm": vars(optimization.start), **_leg_terms(start)},
        "optimized": {"design_mm": vars(optimization.best), **_leg_terms(best)},
        "fitness_curve": list(optimization.curve),
        "manual_trot_cm_s": fixed_gait_velocity(manual_plan, DIAGONAL_TROT, windows=windows,
                                                settings=gait),
        "optimized_trot_cm_s": fixed_gait_velocity(optimized_plan, DIAGONAL_TROT,
                                                   windows=windows, settings=gait),
        "optimized_learning_cm_s": walk["learning_cm_s"],
        "optimized_playback_cm_s": walk["playback_cm_s"],
        "optimized_broken": walk["broken"],
        "optimized_falls": walk["falls"],
    }


def _leg_terms(evaluation: Any) -> dict[str, float]:
    return {"fitness": evaluation.fitness, "area_mm2": evaluation.area_mm2,
            "step_mm": evaluation.step_mm, "total_length_mm": evaluation.total_length_mm}


__all__ = [
    "DIAGONAL_TROT",
    "FAILURES",
    "HIND_LEG_JOINTS",
    "KNEE_JOINTS",
    "PAPER_TROT",
    "ZERO_GAIT",
    "GaitBudget",
    "GaitSettings",
    "LearningTrace",
    "LegOptimization",
    "LegSpsaSettings",
    "LifeRecording",
    "OnlineRobot",
    "failure_experiment",
    "find_leg_extremes",
    "fixed_gait_velocity",
    "gait_brain",
    "gait_trial",
    "learn_online",
    "learning_experiment",
    "legs_experiment",
    "optimize_leg",
    "spsa_for",
]
