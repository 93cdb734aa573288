"""The cellular-automaton brain ``ca`` of paper 002: six leg automata on the hexapod.

Every ``automaton_period_s`` seconds all six legs update synchronously
(:func:`brains.automaton.step_states`): each leg looks up its next basis behaviour in its
table from its own and its coupled neighbours' states. A basis behaviour is a fixed move of
the leg's two joints to a zone (:class:`brains.automaton.Discretization`: each zone is a swing
angle and a lift angle), done within the period in two phases:

* a move that raises the foot first lifts it (the first ``move_phase_fraction`` of the period),
  then swings it to the zone's angle;
* a move that lowers the foot first swings it in the air, then lowers it;
* a move at one height (a stance push, a swing in the air) moves both joints at once.

The servos then hold the zone until the next update. In the first period the legs move from
the standing pose to ``initial_states``. The defaults put the two tripod sets apart, as the
paper's stance "C, B, C, B, C, B" (legs listed left side then right side): in this project's
leg order ``FL FR CL CR RL RR`` that is ``CBBCCB`` (3-zone, binary), and ``DCCDDC`` (4-zone).

The brain's candidates are integer tables (``"table"`` genomes, :mod:`genome.table`, whose
``layout`` is the discretization's name); its parameter names are ``"forward/<i>"``,
``"centre/<i>"``, ``"rear/<i>"``. It needs the hexapod's joints (``bodies.hexapod``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bodies.hexapod import HEXAPOD_LEGS
from bodies.plan import BodyPlan
from brains.automaton import (
    Discretization,
    check_table,
    discretization,
    step_states,
)
from brains.base import (
    Brain,
    BrainError,
    Candidate,
    Controller,
    GenomeRules,
    GenomeVariation,
    LearnerStart,
    Resampler,
    Sensors,
)
from brains.ca_tables import always_advance_table, phase_locking_table
from genome.brain_genome import BrainGenome, GenomeKind
from genome.table import TableGenome, crossover_table, mutate_table, random_table

DEFAULT_INITIAL: dict[str, str] = {"4-zone": "DCCDDC", "3-zone": "CBBCCB", "binary": "CBBCCB"}
"""The default initial configuration of each discretization (see the module doc)."""


@dataclass(frozen=True, kw_only=True)
class CaBrain:
    """The ``ca`` brain for the hexapod (see the module doc)."""

    discretization: str = "binary"
    automaton_period_s: float = 0.5
    initial_states: str = ""
    """Zone letters in leg order; empty: :data:`DEFAULT_INITIAL`."""
    move_phase_fraction: float = 0.4
    name: str = field(default="ca", init=False)

    def __post_init__(self) -> None:
        disc = discretization(self.discretization)
        if not self.automaton_period_s > 0.0:
            raise BrainError(f"brain 'ca': automaton_period_s must be > 0, got "
                             f"{self.automaton_period_s}")
        if not 0.0 < self.move_phase_fraction < 1.0:
            raise BrainError("brain 'ca': move_phase_fraction must be in (0, 1)")
        disc.parse_states(self.initial_states or DEFAULT_INITIAL[disc.name])

    @property
    def disc(self) -> Discretization:
        return discretization(self.discretization)

    @property
    def initial(self) -> np.ndarray:
        """The initial configuration (leg states)."""
        return self.disc.parse_states(self.initial_states or DEFAULT_INITIAL[self.discretization])

    # -- spec ------------------------------------------------------------------------------
    @property
    def n_parameters(self) -> int:
        return self.disc.table_size

    def parameter_names(self) -> tuple[str, ...]:
        sizes = self.disc.table_sizes()
        return tuple(f"{table}/{i}" for table, size in zip(("forward", "centre", "rear"), sizes,
                                                          strict=True) for i in range(size))

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        size = self.n_parameters
        return np.zeros(size), np.full(size, float(self.disc.n_outputs - 1))

    def initial_parameters(self, rng: np.random.Generator | None = None) -> np.ndarray:
        """The hand-designed table (always advance; phase locking), or a random one."""
        if rng is not None:
            return rng.integers(0, self.disc.n_outputs, size=self.n_parameters)
        if self.disc.advance:
            return always_advance_table()
        return phase_locking_table(self.discretization)

    def controller(self, parameters: np.ndarray) -> CaController:
        table = check_table(parameters, self.disc)
        return CaController(brain=self, table=table)

    def move_controller(self, previous: np.ndarray, states: np.ndarray) -> ZoneMoves:
        """A controller that moves the legs from configuration ``previous`` to ``states`` (the
        basis behaviours of one automaton step) and holds them there."""
        return ZoneMoves(brain=self, previous=np.asarray(previous), states=np.asarray(states))

    # -- Brain -----------------------------------------------------------------------------
    @property
    def genome_kind(self) -> GenomeKind:
        return "table"

    def random_genome(self, rng: np.random.Generator) -> BrainGenome:
        disc = self.disc
        return random_table(disc.name, disc.n_outputs, disc.table_size, rng)

    def child_genome(self, a: BrainGenome, b: BrainGenome, rng: np.random.Generator,
                     fresh_rng: np.random.Generator, variation: GenomeVariation) -> BrainGenome:
        first, second = self._table_genome(a), self._table_genome(b)
        child = crossover_table(first, second, rng) if (
            rng.random() < variation.crossover_probability) else first
        return mutate_table(child, rng, rate=variation.mutation_rate)

    def bodiless(self) -> GenomeRules:
        return self

    def born_candidate(self, genome: BrainGenome) -> Candidate:
        return self._table_genome(genome).array()

    def learned_genome(self, candidate: Candidate) -> BrainGenome:
        disc = self.disc
        return TableGenome.from_array(disc.name, disc.n_outputs, self._table(candidate))

    def controller_for(self, candidate: Candidate) -> Controller:
        return self.controller(self._table(candidate))

    def learner_start(self, kind: GenomeKind, x0: Candidate | None, rng: np.random.Generator
                      ) -> LearnerStart:
        if kind != "table":
            raise BrainError("brain 'ca' takes lookup tables: use a table learner (ga)")
        start = self.initial_parameters() if x0 is None else self._table(x0)
        return LearnerStart(brain=self, initial=None if x0 is None else start, x0=start,
                            bounds=self.bounds())

    def growing(self, points: int) -> tuple[Brain, Resampler] | None:
        return None

    def _table(self, candidate: Candidate) -> np.ndarray:
        if not isinstance(candidate, np.ndarray | list | tuple):
            raise BrainError("brain 'ca' takes a lookup table (a list of integers)")
        return check_table(np.asarray(candidate), self.disc)

    def _table_genome(self, genome: BrainGenome) -> TableGenome:
        if not isinstance(genome, TableGenome):
            raise BrainError("brain 'ca' takes a table genome")
        if genome.layout != self.discretization:
            raise BrainError(f"brain 'ca' ({self.discretization}) got a table genome of layout "
                             f"{genome.layout!r}")
        check_table(genome.array(), self.disc)
        return genome


@dataclass(frozen=True, kw_only=True)
class MoveTargets:
    """The joint targets (12,) in active-joint order of one move between two configurations:
    ``early`` before ``move_phase_fraction`` of the period, ``late`` after it (read-only)."""

    early: np.ndarray
    late: np.ndarray
    move_phase_fraction: float

    def at(self, phase: float) -> np.ndarray:
        """The targets at ``phase`` in [0, 1) of the move's period."""
        return self.early if phase < self.move_phase_fraction else self.late


def move_targets(brain: CaBrain, previous: np.ndarray, states: np.ndarray) -> MoveTargets:
    """The targets of the move from configuration ``previous`` to ``states`` (module doc): a
    raising leg keeps its swing angle early on, a lowering leg keeps its lift angle."""
    disc = brain.disc
    swing, lift = np.asarray(disc.swing_rad), np.asarray(disc.lift_rad)
    s0, s1, l0, l1 = swing[previous], swing[states], lift[previous], lift[states]
    early = np.stack([np.where(l1 > l0, s0, s1), np.where(l1 < l0, l0, l1)], axis=-1)
    late = np.stack([s1, l1], axis=-1)
    targets = early.reshape(-1), late.reshape(-1)
    for array in targets:
        array.flags.writeable = False
    return MoveTargets(early=targets[0], late=targets[1],
                       move_phase_fraction=brain.move_phase_fraction)


@dataclass(kw_only=True)
class ZoneMoves:
    """Moves the legs from one configuration to the next and holds them (one window)."""

    brain: CaBrain
    previous: np.ndarray
    states: np.ndarray
    time_s: float = 0.0
    _targets: MoveTargets = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self._targets = move_targets(self.brain, self.previous, self.states)

    def control(self, dt_s: float, sensors: Sensors) -> np.ndarray:
        phase = self.time_s / self.brain.automaton_period_s
        self.time_s += dt_s
        return self._targets.at(min(phase, 0.999))


@dataclass(kw_only=True)
class CaController:
    """One episode of the automaton: the table, the leg states, their history."""

    brain: CaBrain
    table: np.ndarray
    time_s: float = 0.0
    history: list[np.ndarray] = field(default_factory=list)
    """The configuration of every automaton step so far, the initial one first."""
    _targets: MoveTargets = field(init=False, repr=False, compare=False)
    _targets_step: int = field(default=-1, init=False, repr=False, compare=False)
    """The automaton step whose move ``_targets`` holds (-1: none yet)."""

    def __post_init__(self) -> None:
        self.history.append(self.brain.initial)

    @property
    def states(self) -> np.ndarray:
        return self.history[-1]

    def control(self, dt_s: float, sensors: Sensors) -> np.ndarray:
        period = self.brain.automaton_period_s
        step = int(self.time_s / period + 1e-9)
        if step != self._targets_step:
            self._start_move(step)
        phase = self.time_s / period - step
        self.time_s += dt_s
        return self._targets.at(phase)

    def _start_move(self, step: int) -> None:
        """Extend the history to ``step`` and compute that step's move targets once."""
        while len(self.history) <= step:
            self.history.append(step_states(self.table, self.history[-1], self.brain.disc))
        previous = self.history[max(step - 1, 0)]
        self._targets = move_targets(self.brain, previous, self.history[step])
        self._targets_step = step


def make_ca_brain(plan: BodyPlan, options: dict[str, Any]) -> CaBrain:
    """The ``ca`` brain for ``plan`` (the hexapod); BrainError for another body or an option."""
    expected = tuple(f"{leg}.{joint}" for leg in HEXAPOD_LEGS for joint in ("swing", "lift"))
    if tuple(j.name for j in plan.active_joints) != expected:
        raise BrainError(f"brain 'ca' drives the hexapod's 12 leg joints; body {plan.name!r} "
                         "has other joints")
    try:
        return CaBrain(**options)
    except TypeError as error:
        raise BrainError(f"brain 'ca': bad options {sorted(options)}: {error}") from None


__all__ = [
    "DEFAULT_INITIAL",
    "CaBrain",
    "CaController",
    "MoveTargets",
    "ZoneMoves",
    "make_ca_brain",
    "move_targets",
]
