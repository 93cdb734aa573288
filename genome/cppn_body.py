"""CPPN body genomes (CPPNWIN): a body grown by querying a CPPN at each free attachment site.

A :class:`CppnBodyGenome` is a family, a CPPN (:class:`genome.cppn.CppnGenome`, neat-python with
the project's private randomness) and the growth limits it carries (``max_modules`` in all,
``max_depth``: chain length from the core). Development (:mod:`bodies.cppn_growth`) queries the
network at every free slot, breadth-first from the core, with the inputs :data:`BODY_CPPN_INPUTS`
and reads its outputs through the family's :class:`BodyCppnLayout`:

* output 0 is "no module", outputs ``1..k`` the family's child module types: the largest wins;
* the next output chooses the rotation, the one after it the body's size, the rest one parameter
  each (the largest parameter count of the family's module types), all through
  :func:`unit_fraction`. The size output is read once, at the core's query (position 0, chain
  length 0): fraction ``f`` lets the body grow at most ``1 + floor(f * max_modules)`` modules
  (capped at ``max_modules``). Without it a random CPPN grows either the core alone or a body at
  the module limit (as Revolve2's CPPNWIN does); with it the size is a heritable trait of its own.

Body and brain are two networks: the body CPPN lives in the body genome, a CPPN brain's network in
the brain genome, so the inheritance modes (a Lamarckian child gets learned brain parameters
written back into its brain genome) and the brain interface work on brain genomes alone, whatever
the body encoding.

JSON (schema :data:`CPPN_BODY_SCHEMA`, kind :data:`CPPN_BODY_KIND`)::

    {"schema": 1, "kind": "cppn-body", "family": "robogen", "max_modules": 20, "max_depth": 10,
     "cppn": {"schema": "tol-cppn/1", ...}}
"""

from __future__ import annotations

import functools
import json
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from genome.body import DEFAULT_BODY_LIMITS, BodyLimits
from genome.cppn import CppnConfig, CppnGenome, crossover_cppn, mutate_cppn, random_cppn
from genome.errors import GenomeError
from genome.families import get_family

CPPN_BODY_KIND = "cppn-body"
CPPN_BODY_SCHEMA = 1
BODY_CPPN_INPUTS: tuple[str, ...] = ("x", "y", "z", "chain_length")
"""The query: the site's position relative to the core in grid units (see
:func:`bodies.cppn_growth.grid_unit_m`) and the new module's chain length (modules from the
core, the core's children have 1). Bias is each node's own gene."""

INITIAL_MUTATIONS = 5
"""Mutations applied to a fresh fully connected CPPN, so random bodies start with some hidden
structure (Revolve2's CPPNWIN uses 5 as well)."""


@dataclass(frozen=True, kw_only=True)
class BodyCppnLayout:
    """Which CPPN output means what for one family (see the module docstring)."""

    family: str
    module_types: tuple[str, ...]
    """The family's child module types; output ``1 + i`` votes for ``module_types[i]``."""
    num_params: int

    @property
    def rotation_output(self) -> int:
        return 1 + len(self.module_types)

    @property
    def size_output(self) -> int:
        return self.rotation_output + 1

    @property
    def params_output(self) -> int:
        """The first parameter output."""
        return self.size_output + 1

    @property
    def num_outputs(self) -> int:
        return self.params_output + self.num_params


@functools.cache
def body_cppn_layout(family: str) -> BodyCppnLayout:
    """The output layout of ``family``'s body CPPNs; GenomeError for an unknown family."""
    fam = get_family(family)
    kinds = fam.child_kinds()
    params = max(len(kind.params) for kind in fam.module_kinds)
    return BodyCppnLayout(
        family=fam.name, module_types=tuple(k.name for k in kinds), num_params=params
    )


@functools.cache
def body_cppn_config(family: str) -> CppnConfig:
    """The NEAT settings of ``family``'s body CPPNs (project defaults, this family's outputs)."""
    layout = body_cppn_layout(family)
    return CppnConfig(num_inputs=len(BODY_CPPN_INPUTS), num_outputs=layout.num_outputs)


def unit_fraction(values: np.ndarray) -> np.ndarray:
    """Map any real output into [0, 1): ``(tanh(v) + 1) / 2``, clipped below 1."""
    return np.minimum((np.tanh(values) + 1.0) / 2.0, np.nextafter(1.0, 0.0))


@dataclass(frozen=True, kw_only=True)
class CppnBodyGenome:
    """A body grown by a CPPN: family, network and growth limits (never mutated)."""

    family: str
    cppn: CppnGenome
    limits: BodyLimits = DEFAULT_BODY_LIMITS

    def check(self, source: str = "CPPN body genome") -> None:
        """GenomeError naming ``source`` unless the network fits the family's layout."""
        try:
            self.cppn.check_fits(body_cppn_config(self.family))
        except GenomeError as error:
            raise GenomeError(f"{source}: {error}") from None


def random_cppn_body(
    family: str, rng: np.random.Generator, limits: BodyLimits = DEFAULT_BODY_LIMITS
) -> CppnBodyGenome:
    """A random CPPN body: neat's fully connected start plus :data:`INITIAL_MUTATIONS` mutations."""
    config = body_cppn_config(family)
    cppn = random_cppn(config, rng)
    for _ in range(INITIAL_MUTATIONS):
        cppn = mutate_cppn(cppn, config, rng)
    return CppnBodyGenome(family=get_family(family).name, cppn=cppn, limits=limits)


def mutate_cppn_body(genome: CppnBodyGenome, rng: np.random.Generator) -> CppnBodyGenome:
    """A copy with a NEAT-mutated network (structure, weights, biases, activations)."""
    cppn = mutate_cppn(genome.cppn, body_cppn_config(genome.family), rng)
    return CppnBodyGenome(family=genome.family, cppn=cppn, limits=genome.limits)


def crossover_cppn_body(
    a: CppnBodyGenome, b: CppnBodyGenome, rng: np.random.Generator
) -> CppnBodyGenome:
    """NEAT crossover of the networks, ``a`` the fitter parent (family and limits are ``a``'s)."""
    if a.family != b.family:
        raise GenomeError(f"cannot cross a {a.family} CPPN body with a {b.family} one")
    cppn = crossover_cppn(a.cppn, b.cppn, body_cppn_config(a.family), rng)
    return CppnBodyGenome(family=a.family, cppn=cppn, limits=a.limits)


def cppn_body_to_dict(genome: CppnBodyGenome) -> dict[str, Any]:
    """The genome as a JSON-able dict (see the module docstring)."""
    return {
        "schema": CPPN_BODY_SCHEMA,
        "kind": CPPN_BODY_KIND,
        "family": genome.family,
        "max_modules": genome.limits.max_modules,
        "max_depth": genome.limits.max_depth,
        "cppn": genome.cppn.to_dict(),
    }


def cppn_body_from_dict(data: Mapping[str, Any], source: str = "<dict>") -> CppnBodyGenome:
    """Inverse of :func:`cppn_body_to_dict`; GenomeError naming ``source`` and the field."""
    if data.get("schema") != CPPN_BODY_SCHEMA:
        raise GenomeError(f"{source}: field 'schema' must be {CPPN_BODY_SCHEMA}")
    family = data.get("family")
    if not isinstance(family, str):
        raise GenomeError(f"{source}: field 'family' must be a string")
    try:
        get_family(family)
    except GenomeError as error:
        raise GenomeError(f"{source}: field 'family': {error}") from None
    limits = BodyLimits(
        max_modules=_int_field(data, "max_modules", 1, source),
        max_depth=_int_field(data, "max_depth", 0, source),
    )
    if "cppn" not in data:
        raise GenomeError(f"{source}: missing field 'cppn'")
    cppn = CppnGenome.from_dict(data["cppn"], source=f"{source}: cppn")
    genome = CppnBodyGenome(family=family, cppn=cppn, limits=limits)
    genome.check(source)
    return genome


def cppn_body_to_json(genome: CppnBodyGenome, *, indent: int | None = None) -> str:
    return json.dumps(cppn_body_to_dict(genome), indent=indent)


def _int_field(data: Mapping[str, Any], name: str, lowest: int, source: str) -> int:
    value = data.get(name)
    if isinstance(value, bool) or not isinstance(value, int) or value < lowest:
        raise GenomeError(f"{source}: field {name!r} must be an integer >= {lowest}, got {value!r}")
    return value


__all__ = [
    "BODY_CPPN_INPUTS",
    "CPPN_BODY_KIND",
    "CPPN_BODY_SCHEMA",
    "INITIAL_MUTATIONS",
    "BodyCppnLayout",
    "CppnBodyGenome",
    "body_cppn_config",
    "body_cppn_layout",
    "cppn_body_from_dict",
    "cppn_body_to_dict",
    "cppn_body_to_json",
    "crossover_cppn_body",
    "mutate_cppn_body",
    "random_cppn_body",
    "unit_fraction",
]
