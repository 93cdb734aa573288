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

from ecosystem.experiment.config import INHERITANCE_MODES, ConfigError, Inheritance
from ecosystem.experiment.store import IndividualRow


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


__all__ = ["check_mode", "inherited_brain_json"]
