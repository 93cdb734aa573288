"""Learner set-up for an infancy: the one learner factory, with tuned per-(learner, brain) options.

:func:`make_infancy_learner` builds a learner for a brain: the learner says what it proposes
(:func:`learners.learner_genome_kind`), the brain what such a learner starts from
(:meth:`brains.base.Brain.learner_start`):

* direct brain + vector learner: bounds from the brain, ``x0`` default the brain's initial
  parameters;
* CPPN brain + CPPN learner (``neat``): the learner evolves CPPN genomes of the brain's
  ``cppn_config`` (``x0``, if given, is the seed CPPN genome);
* CPPN brain + vector learner: the learner tunes the CPPN brain's direct brain, starting from the
  expression of a random CPPN (drawn from ``start_rng``), or from ``x0``;
* with ``grow_splines``, a spline brain + ``power``/``power-es``: the splines grow during learning
  as in Revolve's RL PoWER (3 control points per joint to start unless ``x0`` is given, one more
  after every tenth of the budget; see :func:`spline_growth`).

Options are :data:`TUNED_OPTIONS` for the (learner, brain) pair, overridden by the caller's
(:func:`learner_options`); :func:`with_learner_options` writes them into a run's config, so that
the stored config records the options its infancies use.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from brains.base import Brain, Candidate, Resampler
from ecosystem.experiment.config import EvolveConfig, OptionValue
from learners import learner_genome_kind, make_learner
from learners.base import Learner
from learners.growth import Growth

GROWING_LEARNERS = ("power", "power-es")
"""Learners that can grow a spline brain's control points (``growth`` option)."""
INITIAL_SPLINE_POINTS = 3
"""Revolve's RL PoWER starts with 3 control points per spline (``INITIAL_SPLINE_SIZE``)."""
GROWTH_STAGES = 10
"""Revolve adds a point every 100 of its 1,000 evaluations: 10 stages, scaled to the budget."""

TUNED_OPTIONS: dict[tuple[str, str], dict[str, OptionValue]] = {
    ("es", "cpg"): {"sigma": 0.05},
    ("cmaes", "cpg"): {"sigma": 0.1},
    ("power-es", "cpg"): {"sigma": 0.1},
    ("power", "cpg"): {"sigma": 0.2},
}
"""(learner, brain) -> learner options that learn faster than the learner's defaults.

Why: the speed of a CPG gait is a rugged function of the 49 parameters of the gecko (a step of
2.5 % of the ranges can change the speed from 1.8 to 8 cm/s), so within 100 evaluations large
steps amount to random search and small steps climb. Measured on gecko, seed 1, 100 evaluations
of 10-s episodes (best speed, cm/s): es sigma 0.2 / 0.1 / 0.05: 4.3 / 6.2 / 9.4 (the last still
improving at evaluation 100); cmaes sigma 0.25 / 0.1: 4.2 / 5.5; power-es sigma 0.2 / 0.1: 4.9 /
5.5; power sigma 0.2: 5.0 (Revolve's 0.8 is for spline values, and amounts to random search here).
Sigmas are fractions of each parameter's range (see :mod:`learners.common`).

The default experiment's infancy (RL PoWER, 12 episodes of 4 s) keeps power's sigma 0.2: on its
newborns (generation 0 of seeds 1-5, 30 random RoboGen bodies and CPG brains; mean best speed
after infancy, born 0.66 cm/s) power sigma 0.05 / 0.1 / 0.2 / 0.4 reach 1.23 / 1.44 / 1.91 /
1.63, against es 1.40 (sigma 0.05) and 1.68 (0.1) and SPSA 1.15 at its defaults, 1.59 at c = 0.1,
a = 0.01, epsilon = 0.1 (``benchmarks/sweep_infancy_options.py``). Those SPSA gains are for this
short budget, so they are set in ``experiments/spsa.toml``, not here: paper 000's defaults stay
SPSA's for longer learning."""


@dataclass(frozen=True, kw_only=True)
class InfancySetup:
    """A learner ready for :func:`ecosystem.life.infancy.learn`, the brain its candidates are
    for, and the born candidate (None: the learner's first)."""

    learner: Learner
    brain: Brain
    initial: Candidate | None


def default_options(learner_name: str, brain_name: str) -> dict[str, OptionValue]:
    """Tuned learner options for a brain (empty: the learner's own defaults)."""
    return dict(TUNED_OPTIONS.get((learner_name, brain_name), {}))


def learner_options(
    learner_name: str, brain_name: str, options: Mapping[str, OptionValue] | None = None
) -> dict[str, OptionValue]:
    """The options an infancy of ``learner_name`` on brain ``brain_name`` uses: the tuned ones
    (:func:`default_options`), each overridden by ``options``."""
    return {**default_options(learner_name, brain_name), **(options or {})}


def with_learner_options(config: EvolveConfig) -> EvolveConfig:
    """``config`` with ``infancy.options`` replaced by the options its infancies use.

    Idempotent, and a no-op on a config whose options already hold the tuned keys; two configs
    that run the same infancies are equal after it (``{}`` and the tuned options alike).
    """
    infancy = config.infancy
    options = learner_options(infancy.learner, config.brain.name, infancy.options)
    return dataclasses.replace(config, infancy=dataclasses.replace(infancy, options=options))


def make_infancy_learner(
    learner_name: str,
    brain: Brain,
    *,
    rng: np.random.Generator,
    start_rng: np.random.Generator,
    x0: Candidate | None = None,
    options: Mapping[str, object] | None = None,
    evaluations: int | None = None,
    grow_splines: bool = False,
) -> InfancySetup:
    """Build ``learner_name`` for ``brain`` (pairings in the module doc).

    ``rng`` is the learner's generator, ``start_rng`` draws a random start where one is needed;
    ``evaluations`` is the budget (it paces spline growth). LearnerError for an unknown learner,
    BrainError for an impossible pairing or a wrong ``x0``.
    """
    merged: dict[str, object] = {**learner_options(learner_name, brain.name), **(options or {})}
    if grow_splines and learner_name in GROWING_LEARNERS and "growth" not in merged:
        grown = brain.growing(INITIAL_SPLINE_POINTS)
        if grown is not None:
            if x0 is None:
                brain = grown[0]
            merged["growth"] = spline_growth(grown[1], evaluations)
    start = brain.learner_start(learner_genome_kind(learner_name), x0, start_rng)
    learner = make_learner(learner_name, rng=rng, **{**start.arguments(), **merged})
    return InfancySetup(learner=learner, brain=start.brain, initial=start.initial)


def prepare_infancy(
    learner_name: str,
    brain: Brain,
    *,
    seed: int | np.random.SeedSequence,
    x0: Candidate | None = None,
    options: Mapping[str, object] | None = None,
    evaluations: int | None = None,
) -> InfancySetup:
    """:func:`make_infancy_learner` with growing splines, every random draw from ``seed``.

    ``seed`` (an int, or a SeedSequence with its spawn key) gives two child streams: the
    learner's and the random start's.
    """
    learner_seed, start_seed = seed_sequence(seed).spawn(2)
    return make_infancy_learner(
        learner_name,
        brain,
        rng=np.random.default_rng(learner_seed),
        start_rng=np.random.default_rng(start_seed),
        x0=x0,
        options=options,
        evaluations=evaluations,
        grow_splines=True,
    )


def seed_sequence(seed: int | np.random.SeedSequence) -> np.random.SeedSequence:
    """A fresh SeedSequence equal to ``seed`` (entropy and spawn key), or of the int ``seed``.

    A copy, so spawning from it never advances the caller's sequence.
    """
    if isinstance(seed, np.random.SeedSequence):
        return np.random.SeedSequence(
            seed.entropy, spawn_key=seed.spawn_key, pool_size=seed.pool_size
        )
    return np.random.SeedSequence(int(seed))


def spline_growth(resample: Resampler, evaluations: int | None) -> Growth:
    """RL PoWER's growth schedule: one more point every tenth of the budget.

    Revolve grows every 100 of 1,000 evaluations; with a budget of ``evaluations`` the step is
    ``max(1, evaluations // 10)`` (100 when the budget is unknown), at most 9 growths.
    """
    every = 100 if evaluations is None else max(1, evaluations // GROWTH_STAGES)
    return Growth(every_evaluations=every, resample=resample, max_growths=GROWTH_STAGES - 1)


__all__ = [
    "GROWING_LEARNERS",
    "GROWTH_STAGES",
    "INITIAL_SPLINE_POINTS",
    "TUNED_OPTIONS",
    "InfancySetup",
    "default_options",
    "learner_options",
    "make_infancy_learner",
    "prepare_infancy",
    "seed_sequence",
    "spline_growth",
    "with_learner_options",
]
