"""Inheritance modes: what a child inherits of its parents' learning.

* ``darwinian``: no infancy at all; an individual's fitness is its born brain's, and a child
  inherits its parents' brain genomes (as born: there is nothing else).
* ``baldwinian``: infancy sets the fitness (and so selection), but a child inherits its parents'
  brain genomes **as born**; what they learned dies with them.
* ``lamarckian``: a child inherits its parents' **learned** brain genomes.

Lamarckian inheritance across different bodies:

* **CPPN brains** (``cppn-cpg``, ``cppn-spline``, ``hyperneat``): the brain genome is a CPPN,
  independent of the body (it is queried at the child's own joint coordinates), so the child
  inherits the learned CPPN itself and expresses it on whatever body it has (paper 001 sec. 2.6).
* **Direct brains** (``cpg``, ``sine``, ``spline``, ``hopf``): the brain genome holds one value per
  parameter *name*, and names are body-relative (``"<joint slot path>/<parameter>"``, e.g.
  ``"0.2.1/amplitude"``). :meth:`brains.direct.DirectBrain.express_genome` maps the inherited
  values onto the child's brain by name: where the child has a hinge at the same slot path as the
  parent, it gets the parent's (learned) values for it. Where the bodies do not correspond:

  - a child joint that the parent did not have (a new limb, a moved hinge) gets **fresh initial
    values**: the brain's ``initial_parameters`` drawn from the child's own BRAIN_INIT stream;
  - a parent joint that the child does not have is **dropped**;
  - brain-wide parameters (names without a joint, e.g. a shared frequency) are inherited like any
    other name.

  A value outside the child's bounds (the joint's range may differ) is clipped into them.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ecosystem.experiment.config import INHERITANCE_MODES, Inheritance
from ecosystem.experiment.run_rows import IndividualRow
from ecosystem.experiment.typed_toml import ConfigError
from genome.brain_genome import BrainGenome, brain_genome_from_json
from genome.genotype import Genotype


@dataclass(frozen=True, kw_only=True)
class Parent:
    """An individual as a parent: its id, the genotype it passes on to a child under the run's
    inheritance mode, and its fitness (for selection)."""

    id: int
    genotype: Genotype
    fitness: float


def check_mode(mode: str) -> Inheritance:
    """``mode`` if it is an inheritance mode, else ConfigError naming the modes."""
    if mode not in INHERITANCE_MODES:
        raise ConfigError(
            f"unknown inheritance mode {mode!r}; choose one of {', '.join(INHERITANCE_MODES)}"
        )
    return mode  # type: ignore[return-value]


def passes_on_learning(mode: Inheritance) -> bool:
    """Whether a child inherits its parents' learned brain genomes under ``mode``."""
    return check_mode(mode) == "lamarckian"


def passed_on(born: Genotype, learned: BrainGenome | None, mode: Inheritance) -> Genotype:
    """The genotype a child inherits from a parent born ``born`` that learned ``learned`` (None:
    not yet, or nothing): with the learned brain genome when ``mode`` passes learning on."""
    if learned is not None and passes_on_learning(mode):
        return replace(born, brain=learned)
    return born


def parent_from_row(row: IndividualRow, born: Genotype, mode: Inheritance) -> Parent:
    """The stored individual ``row`` (of genotype ``born``) as a parent under ``mode``: the
    learned brain genome is read from the row when the child inherits it."""
    learned = None
    if passes_on_learning(mode):
        learned = brain_genome_from_json(row.learned_brain, f"individual {row.id} learned brain")
    return Parent(id=row.id, genotype=passed_on(born, learned, mode), fitness=row.fitness)


__all__ = ["Parent", "check_mode", "parent_from_row", "passed_on", "passes_on_learning"]
