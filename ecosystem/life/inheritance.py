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
  ``"0.2.1/amplitude"``). :func:`express_on` maps the inherited values onto the child's brain by
  name: where the child has a hinge at the same slot path as the parent, it gets the parent's
  (learned) values for it. Where the bodies do not correspond:

  - a child joint that the parent did not have (a new limb, a moved hinge) gets **fresh initial
    values**: the brain's ``initial_parameters`` drawn from the child's own BRAIN_INIT stream;
  - a parent joint that the child does not have is **dropped**;
  - brain-wide parameters (names without a joint, e.g. a shared frequency) are inherited like any
    other name.

  A value outside the child's bounds (the joint's range may differ) is clipped into them.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ecosystem.experiment.config import INHERITANCE_MODES, ConfigError, Inheritance
from ecosystem.experiment.store import IndividualRow
from genome.vector import VectorGenome


def check_mode(mode: str) -> Inheritance:
    """``mode`` if it is an inheritance mode, else ConfigError naming the modes."""
    if mode not in INHERITANCE_MODES:
        raise ConfigError(
            f"unknown inheritance mode {mode!r}; choose one of {', '.join(INHERITANCE_MODES)}"
        )
    return mode  # type: ignore[return-value]


def inherited_brain_json(parent: IndividualRow, mode: Inheritance) -> str:
    """The brain genome (JSON) a child inherits from ``parent`` under ``mode``."""
    check_mode(mode)
    return parent.learned_brain if mode == "lamarckian" else parent.brain_genome


def express_on(
    inherited: VectorGenome,
    brain: Any,
    rng: np.random.Generator,
) -> VectorGenome:
    """The inherited direct-brain genome mapped onto ``brain`` (the child's brain spec) by name.

    Matched names keep their inherited value (clipped into the child's bounds); unmatched child
    parameters get the brain's fresh initial values drawn from ``rng``. The result holds exactly
    the child's parameter names, in the child's order.
    """
    names = tuple(brain.parameter_names())
    fresh = np.asarray(brain.initial_parameters(rng), dtype=float)
    low, high = (np.asarray(b, dtype=float) for b in brain.bounds())
    values = np.clip(inherited.express(names, fresh), low, high)
    return VectorGenome.from_arrays(names, values)


__all__ = ["check_mode", "express_on", "inherited_brain_json"]
