"""Typed run configuration: frozen dataclasses loaded from TOML experiment files.

An experiment file has one table per section below; every key is optional (the built-in default
is used) and the built-in defaults are exactly ``experiments/default.toml``. An unknown section
or key, a value of the wrong type or out of range is a
:class:`~ecosystem.experiment.typed_toml.ConfigError` naming the file and the key
(``population.mu``). CLI options override keys (:func:`with_overrides`). The file format is
:data:`EVOLVE_TOML` (:mod:`ecosystem.experiment.typed_toml`).

Sections:

* ``[experiment]`` name, root ``seed``, ``inheritance`` (darwinian | baldwinian | lamarckian);
* ``[population]`` the scheme: ``plus`` (mu+lambda), ``comma`` (mu,lambda) or ``steady-state``
  (one birth at a time, the ``worst`` or ``oldest`` dies), sizes, tournament size;
* ``[body]`` the gene family and development limits of random and mutated bodies;
* ``[brain]`` the brain (``brains.make_brain`` name and options) and its variation rates;
* ``[infancy]`` the learner (``learners.make_learner`` name and options) and its budget;
* ``[episode]`` the simulation of one evaluation: the keys :data:`EPISODE_KEYS` of the
  simulator's :class:`~ecosystem.sim.episode.EpisodeSettings`, which the section is (checked by
  it), with 4-s episodes by default;
* ``[recording]`` what goes into the run's .rrd;
* ``[execution]`` where evaluations run. These keys never change results, so a run may be
  resumed with different ones; all other sections are the experiment's identity.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from ecosystem.experiment.inheritance_modes import INHERITANCE_MODES, Inheritance
from ecosystem.experiment.typed_toml import (
    ConfigError,
    TomlConfig,
    TomlSection,
    require,
    require_between,
    require_probability,
)
from ecosystem.sim.episode import EpisodeSettings
from genome.errors import TolError

PopulationScheme = Literal["plus", "comma", "steady-state"]
"""How a population turns over: mu+lambda, (mu,lambda), or one birth at a time."""
Death = Literal["worst", "oldest"]

OptionValue = bool | int | float | str | list[Any]


@dataclass(frozen=True, kw_only=True)
class ExperimentConfig:
    """What the run is called, its root seed and how children inherit their parents' learning."""

    name: str = "default"
    seed: int = 1
    inheritance: Inheritance = "lamarckian"


@dataclass(frozen=True, kw_only=True)
class PopulationConfig:
    """Population scheme and sizes.

    ``mu`` parents survive each generation; ``offspring`` (lambda) children are born per
    generation. ``plus`` keeps the best ``mu`` of parents and children, ``comma`` the best ``mu``
    of the children only (needs ``offspring >= mu``). ``steady-state`` starts from ``mu`` random
    individuals and then has ``births`` births one at a time; after each the ``death`` rule
    removes one individual (``worst`` fitness or ``oldest``); statistics are taken every
    ``offspring`` births (one "generation"). ``generations`` counts generations after the initial
    population (generational schemes only). ``tournament_size`` entrants per parent tournament;
    0 means the scheme's default: 2 for ``plus``/``comma``, 4 for ``steady-state`` (paper 001
    sec. 2.5); see :attr:`tournament`.
    """

    scheme: PopulationScheme = "plus"
    mu: int = 6
    offspring: int = 6
    generations: int = 5
    births: int = 30
    tournament_size: int = 0
    death: Death = "worst"

    @property
    def tournament(self) -> int:
        """The tournament size in effect (``tournament_size``, or the scheme's default)."""
        if self.tournament_size:
            return self.tournament_size
        return 4 if self.scheme == "steady-state" else 2


@dataclass(frozen=True, kw_only=True)
class BodyConfig:
    """Body genomes: encoding, gene family, development limits and the crossover probability.

    ``encoding`` is ``"tree"`` (direct module trees, :mod:`genome.body`) or ``"cppn"`` (bodies
    grown by a CPPN, :mod:`genome.cppn_body`; ``max_modules`` and ``max_depth`` are its growth
    limits). A child body is the crossover of its parents with probability
    ``crossover_probability`` (else a copy of the first parent), then one mutation. Random bodies
    are redrawn until they have an active joint; with ``allow_immobile = false`` a CPPN child is
    also re-varied until it has one (tree children are kept as they come).
    """

    encoding: str = "tree"
    family: str = "robogen"
    max_modules: int = 10
    max_depth: int = 4
    crossover_probability: float = 0.5
    allow_immobile: bool = False


@dataclass(frozen=True, kw_only=True)
class BrainConfig:
    """The brain (``brains.make_brain(name, plan, **options)``) and its variation.

    Direct brains: every parameter mutates with probability ``mutation_rate`` by Gaussian noise of
    ``mutation_sigma`` times its bound range; uniform crossover by parameter name with probability
    ``crossover_probability``. CPPN brains use ``genome.cppn``'s NEAT operators: crossover with
    probability ``crossover_probability``, then one ``mutate_cppn`` with probability
    ``mutation_rate`` (``mutation_sigma`` is not used).
    """

    name: str = "cpg"
    options: dict[str, OptionValue] = field(default_factory=dict)
    mutation_rate: float = 0.2
    mutation_sigma: float = 0.1
    crossover_probability: float = 0.5


@dataclass(frozen=True, kw_only=True)
class InfancyConfig:
    """The learner (``learners.make_learner(name, ..., **options)``) and its evaluation budget.

    ``evaluations`` is the number of episodes an infancy may use (ignored by darwinian runs, whose
    individuals are evaluated once, as born). ``options`` override the learner's tuned options
    for the brain (``ecosystem.life.learner_setup.TUNED_OPTIONS``); a run stores the merged ones.
    The default learner is RL PoWER (paper 001), chosen by measuring the default experiment with
    each learner (docs/results.md, "Mature life: the default experiment").
    """

    learner: str = "power"
    evaluations: int = 12
    options: dict[str, OptionValue] = field(default_factory=dict)


EPISODE_KEYS: tuple[str, ...] = (
    "seconds", "settle_s", "timestep_s", "steps_per_control", "fitness",
)
"""The :class:`~ecosystem.sim.episode.EpisodeSettings` fields an experiment file may set:
``seconds`` of controlled motion after ``settle_s`` seconds of settling, physics at
``timestep_s``, control every ``steps_per_control`` physics steps; fitness ``speed`` is the
planar speed in cm/s."""


def default_episode() -> EpisodeSettings:
    """The episodes of the default experiment: 4 s after 1 s of settling."""
    return EpisodeSettings(seconds=4.0)


@dataclass(frozen=True, kw_only=True)
class RecordingConfig:
    """The run recording: ``rrd`` appends each generation to ``run.rrd`` in the run directory
    as the run stores it (statistics, lineage), with each generation's best episode
    (``best_episodes``) and every individual's episode (``all_episodes``)."""

    rrd: bool = True
    best_episodes: bool = True
    all_episodes: bool = True


@dataclass(frozen=True, kw_only=True)
class ExecutionConfig:
    """Where evaluations run: ``local`` process pool of ``workers`` processes or ``dask``
    (``scheduler`` address ``tcp://HOST:PORT``; empty means a LocalCluster of ``workers``).

    The executor kinds are :data:`ecosystem.runs.executors.EXECUTOR_KINDS`, checked when the
    executor is made (before a run starts). ``infancy_checkpoint_every``: an infancy stores its
    checkpoint in the run store every that many evaluations (at the end of the learner's batch
    that reaches them), so a killed run resumes in the middle of an infancy; 0 = never (a killed
    run then redoes the unfinished infancies from their start). Results never depend on it."""

    executor: str = "local"
    workers: int = 2
    scheduler: str = ""
    infancy_checkpoint_every: int = 25


@dataclass(frozen=True, kw_only=True)
class EvolveConfig:
    """A whole experiment (see the module doc for the sections)."""

    experiment: ExperimentConfig = field(default_factory=ExperimentConfig)
    population: PopulationConfig = field(default_factory=PopulationConfig)
    body: BodyConfig = field(default_factory=BodyConfig)
    brain: BrainConfig = field(default_factory=BrainConfig)
    infancy: InfancyConfig = field(default_factory=InfancyConfig)
    episode: EpisodeSettings = field(default_factory=default_episode)
    recording: RecordingConfig = field(default_factory=RecordingConfig)
    execution: ExecutionConfig = field(default_factory=ExecutionConfig)


RUNTIME_SECTIONS = frozenset({"execution", "recording"})
"""Sections that do not change results: they may differ when a run is resumed."""


MAX_POPULATION = 10_000
"""The largest ``population.mu`` and ``population.offspring``."""
MAX_GENERATIONS = 10_000
"""The largest ``population.generations``."""
MAX_BIRTHS = 1_000_000
"""The most births a run may have (``population.births``, or mu + generations x offspring)."""
MAX_EVALUATIONS = 1_000_000
"""The largest ``infancy.evaluations``."""
MAX_MODULES = 1_000
"""The largest ``body.max_modules``."""
MAX_WORKERS = 1_024
"""The largest ``execution.workers``."""
EPISODE_RANGES: dict[str, tuple[float, float]] = {
    "seconds": (0.1, 3600.0),
    "settle_s": (0.0, 60.0),
    "timestep_s": (1e-4, 0.02),
    "steps_per_control": (1, 1000),
}
"""Valid [low, high] of the ``[episode]`` keys: at least one 10-Hz sample per episode, at most an
hour; physics between 10 kHz and 50 Hz (coarser steps fling every body, so every fitness would be
0). The control period (timestep_s x steps_per_control) must also divide into 10-Hz samples."""


def validate(config: EvolveConfig, source: str = "<config>") -> None:
    """Range checks that types alone cannot express; each error names its key."""
    _validate_population(config.population, source)
    b = config.body
    require_between(b.max_modules, 1, MAX_MODULES, source, "body.max_modules")
    require_between(b.max_depth, 0, MAX_MODULES, source, "body.max_depth")
    require_probability(b.crossover_probability, source, "body.crossover_probability")
    r = config.brain
    require_probability(r.mutation_rate, source, "brain.mutation_rate")
    require_probability(r.crossover_probability, source, "brain.crossover_probability")
    require_between(r.mutation_sigma, 0.0, 10.0, source, "brain.mutation_sigma")
    i = config.infancy
    require_between(i.evaluations, 1, MAX_EVALUATIONS, source, "infancy.evaluations")
    _validate_episode(config.episode, source)
    x = config.execution
    require_between(x.workers, 1, MAX_WORKERS, source, "execution.workers")
    require_between(x.infancy_checkpoint_every, 0, MAX_EVALUATIONS, source,
                    "execution.infancy_checkpoint_every")
    require(bool(config.experiment.name.strip()), source, "experiment.name",
            "must not be empty", config.experiment.name)
    require(config.experiment.seed >= 0, source, "experiment.seed", "must be >= 0",
            config.experiment.seed)


def _validate_population(p: PopulationConfig, source: str) -> None:
    """Sizes in their ranges, and a total number of births the run can hold."""
    require_between(p.mu, 1, MAX_POPULATION, source, "population.mu")
    require_between(p.offspring, 1, MAX_POPULATION, source, "population.offspring")
    require_between(p.generations, 0, MAX_GENERATIONS, source, "population.generations")
    require_between(p.births, 0, MAX_BIRTHS, source, "population.births")
    require(p.tournament_size >= 0, source, "population.tournament_size",
            "must be >= 0 (0: the scheme's default)", p.tournament_size)
    require(p.tournament_size <= MAX_POPULATION, source, "population.tournament_size",
            f"must be at most {MAX_POPULATION:,}", p.tournament_size)
    if p.scheme == "comma":
        require(p.offspring >= p.mu, source, "population.offspring",
                f"must be >= population.mu ({p.mu}) for the comma scheme", p.offspring)
    if p.scheme != "steady-state":
        total = p.mu + p.generations * p.offspring
        require(total <= MAX_BIRTHS, source, "population.generations",
                f"makes {total:,} births (mu + generations x offspring), more than "
                f"{MAX_BIRTHS:,}", p.generations)


def _validate_episode(e: EpisodeSettings, source: str) -> None:
    """The ``[episode]`` keys in :data:`EPISODE_RANGES`."""
    for key, (low, high) in EPISODE_RANGES.items():
        require_between(getattr(e, key), low, high, source, f"episode.{key}")


def check_components(config: EvolveConfig, source: str = "<config>") -> None:
    """Check the names of the body family, brain and learner, and that they go together.

    The learner must propose the brain's genome kind (:attr:`brains.base.Brain.genome_kind`):
    CPPN brains learn with ``neat`` (their genome is the CPPN, which Lamarckian inheritance passes
    on); direct brains learn with a vector learner.
    """
    from brains import BRAIN_NAMES
    from genome.body_encoding import ENCODINGS
    from genome.families import FAMILIES
    from learners import LEARNER_NAMES

    if config.body.family not in FAMILIES:
        raise ConfigError(f"{source}: key 'body.family' must be one of "
                          f"{', '.join(sorted(FAMILIES))}, got {config.body.family!r}")
    if config.body.encoding not in ENCODINGS:
        raise ConfigError(f"{source}: key 'body.encoding' must be one of "
                          f"{', '.join(ENCODINGS)}, got {config.body.encoding!r}")
    if config.brain.name not in BRAIN_NAMES:
        raise ConfigError(f"{source}: key 'brain.name' must be one of "
                          f"{', '.join(BRAIN_NAMES)}, got {config.brain.name!r}")
    if config.infancy.learner not in LEARNER_NAMES:
        raise ConfigError(f"{source}: key 'infancy.learner' must be one of "
                          f"{', '.join(LEARNER_NAMES)}, got {config.infancy.learner!r}")
    _check_options(config, source)


def _check_options(config: EvolveConfig, source: str) -> None:
    """Try the brain, the pairing and the learner options on a reference body (gecko)."""
    import numpy as np

    from bodies.library import reference_plan
    from brains import make_brain
    from learners import CPPN_LEARNERS, learner_genome_kind, make_learner

    try:
        brain = make_brain(config.brain.name, reference_plan("gecko"), **config.brain.options)
    except (TolError, TypeError) as error:
        raise ConfigError(f"{source}: key 'brain.options': {error}") from None
    kind = learner_genome_kind(config.infancy.learner)
    if kind != brain.genome_kind:
        cppn = " or ".join(repr(name) for name in CPPN_LEARNERS)
        wanted = cppn if brain.genome_kind == "cppn" else f"a vector learner (not {cppn})"
        raise ConfigError(
            f"{source}: key 'infancy.learner' must be {wanted} for brain "
            f"{config.brain.name!r}, got {config.infancy.learner!r}"
        )
    rng = np.random.default_rng(0)
    try:
        start = brain.learner_start(kind, None, rng)
        make_learner(config.infancy.learner, rng=rng, **start.arguments(), **config.infancy.options)
    except (TolError, TypeError) as error:
        raise ConfigError(f"{source}: key 'infancy.options': {error}") from None


# ---------------------------------------------------------------------------- the file format


EVOLVE_TOML: TomlConfig[EvolveConfig] = TomlConfig.of(
    EvolveConfig,
    validate,
    special={"episode": TomlSection(EpisodeSettings, EPISODE_KEYS, default_episode)},
    runtime_sections=RUNTIME_SECTIONS,
)
"""The experiment file format: ``[episode]`` is the simulator's settings, of which a file sets
:data:`EPISODE_KEYS` over :func:`default_episode`."""

load_config = EVOLVE_TOML.load
parse_config = EVOLVE_TOML.parse
config_to_toml = EVOLVE_TOML.to_toml
with_overrides = EVOLVE_TOML.with_overrides
experiment_identity = EVOLVE_TOML.identity


def identity_differences(a: EvolveConfig, b: EvolveConfig) -> list[str]:
    """Dotted keys whose values differ between two configs' identities, with both values."""
    left, right = experiment_identity(a), experiment_identity(b)
    differences = []
    for section, table in left.items():
        for key, value in table.items():
            other = right[section][key]
            if value != other:
                differences.append(f"{section}.{key} (run has {value!r}, given {other!r})")
    return differences


__all__ = [
    "EPISODE_KEYS",
    "EPISODE_RANGES",
    "EVOLVE_TOML",
    "INHERITANCE_MODES",
    "MAX_BIRTHS",
    "MAX_EVALUATIONS",
    "MAX_POPULATION",
    "RUNTIME_SECTIONS",
    "BodyConfig",
    "BrainConfig",
    "Death",
    "EvolveConfig",
    "ExecutionConfig",
    "ExperimentConfig",
    "InfancyConfig",
    "Inheritance",
    "OptionValue",
    "PopulationConfig",
    "PopulationScheme",
    "RecordingConfig",
    "check_components",
    "config_to_toml",
    "default_episode",
    "experiment_identity",
    "identity_differences",
    "load_config",
    "parse_config",
    "validate",
    "with_overrides",
]
