"""Typed configuration of an arena run (``tol arena``): many robots living in one world.

An arena file has the ``[experiment]``, ``[body]``, ``[brain]`` and ``[infancy]`` sections of an
evolution experiment (:mod:`ecosystem.experiment.config`, same keys and meanings; the infancy
budget ``evaluations`` counts *windows* of the robot's own life) and these:

* ``[arena]`` the world and the life of a robot in it: ``scheme`` (``central`` selection,
  paper 001 sec. 2.4, or ``autonomous`` reproduction, sec. 2.2), the floor's side ``size_m``,
  ``initial_population``, ``max_population``, the learning window ``window_s``, physics timing,
  the tipping rule, the checkpoint interval of simulated time;
* ``[central]`` insertion of one child every ``insertion_interval_s`` of simulated time, parents
  by ``tournament_size``-tournament, placement uniformly within ``placement_radius_m`` of the
  origin, the run ends after ``births`` births;
* ``[autonomous]`` mating within ``mating_distance_m`` after infancy, ``cooldown_s`` between two
  matings of a robot, the birth clinic (``clinic = "fixed"`` at (``clinic_x_m``, ``clinic_y_m``),
  or ``"parents"``: near the parents' midpoint), death at ``max_age_s``, reseeding with random
  robots when the population falls below ``min_population``, the run ends after ``duration_s``;
* ``[recording]`` the run's Rerun recording: ``rrd`` (``RUN/arena.rrd``), ``sample_hz`` of the
  robots' link poses.

Every key is optional; the defaults are the paper's where it gives one (15-s insertion,
4-tournament, 2-m circle, 100 births, 1-m mating distance, 12 robots at the start, at most 50).
Errors name the file and the key, like the evolution experiment's.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from ecosystem.experiment.config import (
    BodyConfig,
    BrainConfig,
    EvolveConfig,
    ExperimentConfig,
    InfancyConfig,
    PopulationConfig,
    check_components,
)
from ecosystem.experiment.typed_toml import (
    ConfigError,
    TomlConfig,
    require,
    require_probability,
)

ArenaScheme = Literal["central", "autonomous"]
"""How an arena breeds: central selection inserts children, or robots mate where they meet."""
Clinic = Literal["fixed", "parents"]


@dataclass(frozen=True, kw_only=True)
class ArenaSection:
    """The arena and a robot's life in it.

    * ``scheme``: ``central`` or ``autonomous`` (module doc).
    * ``size_m``: side of the square floor inside the walls (m), centred on the origin.
    * ``initial_population``: random robots at t = 0; ``max_population``: the cap (a central
      insertion into a full arena removes the least fit adult, ``culled``; an autonomous mating
      in a full arena is not fertile).
    * ``window_s``: one learning window (s of the robot's life; the learner's "episode"), and the
      window of the fitness measurement of an adult.
    * ``settle_s``: a newborn rests with its servos at zero this long before its brain runs (s).
    * ``timestep_s``, ``steps_per_control``: physics step (s) and control every N steps.
    * ``tipped_s``: a robot upside down this long is removed (``tipped``; 0: never).
    * ``spawn_clearance_m``: a newborn is placed at least this far (base to base) from every
      other robot; ``checkpoint_interval_s``: simulated time between two checkpoints.
    * ``founder_body``: a reference body (``tol bodies``) that every founder (initial or
      reseeded robot) has, with a random brain; empty: random bodies of ``body.family``.
    """

    scheme: ArenaScheme = "central"
    size_m: float = 8.0
    initial_population: int = 12
    max_population: int = 50
    window_s: float = 4.0
    settle_s: float = 1.0
    timestep_s: float = 1.0 / 240.0
    steps_per_control: int = 4
    tipped_s: float = 10.0
    spawn_clearance_m: float = 0.6
    checkpoint_interval_s: float = 60.0
    founder_body: str = ""


@dataclass(frozen=True, kw_only=True)
class CentralSection:
    """Central selection (paper 001 sec. 2.4)."""

    insertion_interval_s: float = 15.0
    tournament_size: int = 4
    placement_radius_m: float = 2.0
    births: int = 100


@dataclass(frozen=True, kw_only=True)
class AutonomousSection:
    """Autonomous reproduction (paper 001 sec. 2.2)."""

    mating_distance_m: float = 1.0
    cooldown_s: float = 30.0
    clinic: Clinic = "parents"
    clinic_x_m: float = 0.0
    clinic_y_m: float = 0.0
    clinic_radius_m: float = 1.0
    max_age_s: float = 200.0
    min_population: int = 6
    duration_s: float = 1000.0


@dataclass(frozen=True, kw_only=True)
class ArenaRecordingSection:
    """``rrd``: write ``RUN/arena.rrd`` as the run goes; ``sample_hz``: link poses per second of
    simulated time (a divisor of the check rate, 10 Hz)."""

    rrd: bool = True
    sample_hz: float = 2.0


@dataclass(frozen=True, kw_only=True)
class ArenaConfig:
    """A whole arena experiment (see the module doc for the sections)."""

    experiment: ExperimentConfig = field(default_factory=lambda: ExperimentConfig(name="arena"))
    arena: ArenaSection = field(default_factory=ArenaSection)
    central: CentralSection = field(default_factory=CentralSection)
    autonomous: AutonomousSection = field(default_factory=AutonomousSection)
    body: BodyConfig = field(default_factory=BodyConfig)
    brain: BrainConfig = field(default_factory=BrainConfig)
    infancy: InfancyConfig = field(default_factory=lambda: InfancyConfig(
        learner="power", evaluations=10))
    recording: ArenaRecordingSection = field(default_factory=ArenaRecordingSection)

    def breeding_config(self) -> EvolveConfig:
        """The evolution experiment whose variation and inheritance the arena uses (tournament
        size from ``[central]``)."""
        return EvolveConfig(
            experiment=self.experiment,
            population=PopulationConfig(scheme="steady-state",
                                        tournament_size=self.central.tournament_size),
            body=self.body,
            brain=self.brain,
            infancy=self.infancy,
        )


RUNTIME_SECTIONS = frozenset({"recording"})
"""Sections that do not change results: they may differ when a run is resumed."""


def validate_arena(config: ArenaConfig, source: str = "<config>") -> None:
    """Range checks; each error names its key. Body, brain and learner names are checked as in
    an evolution experiment."""
    a = config.arena
    require(a.size_m >= 1.0, source, "arena.size_m", "must be at least 1 m", a.size_m)
    require(a.size_m <= 1000.0, source, "arena.size_m", "must be at most 1000 m", a.size_m)
    require(a.initial_population >= 2, source, "arena.initial_population", "must be at least 2",
            a.initial_population)
    require(a.max_population >= a.initial_population, source, "arena.max_population",
            f"must be >= arena.initial_population ({a.initial_population})", a.max_population)
    require(a.max_population <= 500, source, "arena.max_population", "must be at most 500",
            a.max_population)
    require(0.1 <= a.window_s <= 600.0, source, "arena.window_s", "must be in [0.1, 600] s",
            a.window_s)
    require(0.0 <= a.settle_s <= 60.0, source, "arena.settle_s", "must be in [0, 60] s",
            a.settle_s)
    require(1e-4 <= a.timestep_s <= 0.02, source, "arena.timestep_s",
            "must be in [0.0001, 0.02] s", a.timestep_s)
    require(1 <= a.steps_per_control <= 100, source, "arena.steps_per_control",
            "must be in [1, 100]", a.steps_per_control)
    require(a.tipped_s >= 0.0, source, "arena.tipped_s", "must be >= 0", a.tipped_s)
    require(0.0 <= a.spawn_clearance_m < 0.5 * a.size_m, source, "arena.spawn_clearance_m",
            "must be >= 0 and below half the arena size", a.spawn_clearance_m)
    require(a.checkpoint_interval_s >= a.window_s, source, "arena.checkpoint_interval_s",
            f"must be >= arena.window_s ({a.window_s})", a.checkpoint_interval_s)
    if a.founder_body:
        _check_founder_body(config, source)
    _validate_central(config, source)
    _validate_autonomous(config, source)
    i = config.infancy
    require(1 <= i.evaluations <= 100_000, source, "infancy.evaluations",
            "must be in [1, 100000] windows", i.evaluations)
    r = config.recording
    require(r.sample_hz > 0 and abs(10.0 / r.sample_hz - round(10.0 / r.sample_hz)) < 1e-9,
            source, "recording.sample_hz", "must divide the check rate of 10 Hz", r.sample_hz)
    breeding = config.breeding_config()
    require_probability(config.body.crossover_probability, source, "body.crossover_probability")
    require(config.experiment.seed >= 0, source, "experiment.seed", "must be >= 0",
            config.experiment.seed)
    check_components(breeding, source)


def _check_founder_body(config: ArenaConfig, source: str) -> None:
    from bodies.library import reference_genome
    from genome.errors import TolError

    try:
        genome = reference_genome(config.arena.founder_body)
    except TolError as error:
        raise ConfigError(f"{source}: key 'arena.founder_body': {error}") from None
    require(genome.family == config.body.family, source, "arena.founder_body",
            f"must be of body.family {config.body.family!r}", config.arena.founder_body)
    require(config.body.encoding == "tree", source, "arena.founder_body",
            "is a module tree: it needs body.encoding = \"tree\"", config.arena.founder_body)


def _validate_central(config: ArenaConfig, source: str) -> None:
    c, half = config.central, 0.5 * config.arena.size_m
    require(c.insertion_interval_s > 0.0, source, "central.insertion_interval_s",
            "must be positive", c.insertion_interval_s)
    require(c.tournament_size >= 1, source, "central.tournament_size", "must be at least 1",
            c.tournament_size)
    require(0.0 < c.placement_radius_m < half, source, "central.placement_radius_m",
            f"must be positive and inside the arena (half size {half} m)", c.placement_radius_m)
    require(1 <= c.births <= 1_000_000, source, "central.births", "must be in [1, 1000000]",
            c.births)


def _validate_autonomous(config: ArenaConfig, source: str) -> None:
    u, half = config.autonomous, 0.5 * config.arena.size_m
    require(u.mating_distance_m > 0.0, source, "autonomous.mating_distance_m",
            "must be positive", u.mating_distance_m)
    require(u.cooldown_s >= 0.0, source, "autonomous.cooldown_s", "must be >= 0", u.cooldown_s)
    require(abs(u.clinic_x_m) < half and abs(u.clinic_y_m) < half, source,
            "autonomous.clinic_x_m", "and clinic_y_m must lie inside the arena",
            (u.clinic_x_m, u.clinic_y_m))
    require(0.0 < u.clinic_radius_m < half, source, "autonomous.clinic_radius_m",
            f"must be positive and below the half size ({half} m)", u.clinic_radius_m)
    require(u.max_age_s > 0.0, source, "autonomous.max_age_s", "must be positive", u.max_age_s)
    require(u.min_population >= 0, source, "autonomous.min_population", "must be >= 0",
            u.min_population)
    if config.arena.scheme == "autonomous":
        initial = config.arena.initial_population
        require(u.min_population <= initial, source, "autonomous.min_population",
                f"must be <= arena.initial_population ({initial})", u.min_population)
    require(0.0 < u.duration_s <= 1e7, source, "autonomous.duration_s",
            "must be in (0, 1e7] s", u.duration_s)


ARENA_TOML: TomlConfig[ArenaConfig] = TomlConfig.of(
    ArenaConfig, validate_arena, runtime_sections=RUNTIME_SECTIONS
)
"""The arena file format (:mod:`ecosystem.experiment.typed_toml`)."""

load_arena_config = ARENA_TOML.load
parse_arena_config = ARENA_TOML.parse
arena_config_to_toml = ARENA_TOML.to_toml
with_arena_overrides = ARENA_TOML.with_overrides
arena_identity = ARENA_TOML.identity


__all__ = [
    "ARENA_TOML",
    "RUNTIME_SECTIONS",
    "ArenaConfig",
    "ArenaRecordingSection",
    "ArenaScheme",
    "ArenaSection",
    "AutonomousSection",
    "CentralSection",
    "Clinic",
    "arena_config_to_toml",
    "arena_identity",
    "load_arena_config",
    "parse_arena_config",
    "validate_arena",
    "with_arena_overrides",
]
