"""The brain registry: one entry per brain, saying its genome kind, the bodies it drives, its
options and how it is made for a body.

Every list of brains and every dispatch on a brain's name is derived from :data:`BRAINS`:
:data:`BRAIN_NAMES` (the brains for any body), :data:`BODY_BRAINS` (those made for one reference
body), :func:`brain_options` and :func:`make_brain`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any, TypeVar

from bodies.plan import BodyPlan
from brains.base import Brain, BrainError
from brains.ca import CaBrain, make_ca_brain
from brains.cpg import CpgSpec
from brains.cppn_mapping import CppnBrain, cppn_cpg_brain, cppn_spline_brain, hyperneat_brain
from brains.hopf import HopfSpec
from brains.sine import SineSpec
from brains.spline import SplineSpec
from brains.substrate import SubstrateSpec
from brains.topology import DEFAULT_COUPLING_RANGE, BrainTopology
from brains.walking_engine import WalkingEngineSpec
from genome.brain_genome import GenomeKind

BrainMaker = Callable[[BodyPlan, dict[str, Any]], Brain]
"""Makes a brain for a body from options (among its entry's :attr:`BrainEntry.options`);
BrainError for a body it does not drive or a bad option value."""

Built = TypeVar("Built")

_BUILT_FIELDS = frozenset({"topology", "plan", "brain_name"})
"""The fields of a spec that its maker fills in, never options."""


@dataclass(frozen=True, kw_only=True)
class BrainEntry:
    """One brain: its name, genome kind, the body it drives, its options and its maker.

    ``body`` is the reference body (:mod:`bodies.library`) the brain is made for, which refuses
    any other; None: the brain drives any body.
    """

    name: str
    genome_kind: GenomeKind
    body: str | None
    options: tuple[str, ...]
    make: BrainMaker


def init_options(made: type) -> tuple[str, ...]:
    """The option names of a brain dataclass: its init fields but those its maker fills."""
    return tuple(f.name for f in dataclasses.fields(made) if f.init and f.name not in _BUILT_FIELDS)


def _constructed(name: str, made: Callable[..., Built], options: dict[str, Any],
                 **filled: Any) -> Built:
    try:
        return made(**filled, **options)
    except TypeError as error:
        raise BrainError(f"brain {name!r}: bad options {options}: {error}") from error


def _on_topology(name: str, spec: Callable[..., Built], plan: BodyPlan,
                 options: dict[str, Any]) -> Built:
    """``spec`` on the plan's joint topology (option ``coupling_range``, where it is one)."""
    coupling_range = int(options.pop("coupling_range", DEFAULT_COUPLING_RANGE))
    topology = BrainTopology.from_plan(plan, coupling_range=coupling_range)
    return _constructed(name, spec, options, topology=topology)


def _on_plan(name: str, spec: Callable[..., Brain], plan: BodyPlan,
             options: dict[str, Any]) -> Brain:
    return _constructed(name, spec, options, plan=plan)


def _cppn_filled(name: str, spec: Callable[..., Any], fill: Callable[..., CppnBrain],
                 plan: BodyPlan, options: dict[str, Any]) -> Brain:
    """The CPPN brain ``fill`` makes around ``spec`` (option ``cppn_config``: its CPPN shape)."""
    cppn_config = options.pop("cppn_config", None)
    direct = _on_topology(name, spec, plan, options)
    return fill(direct) if cppn_config is None else fill(direct, cppn_config)


def direct_entry(name: str, spec: type, *, topology_options: tuple[str, ...] = ()) -> BrainEntry:
    """A direct brain for any body: ``spec`` on the body's joint topology."""
    return BrainEntry(name=name, genome_kind="vector", body=None,
                      options=(*init_options(spec), *topology_options),
                      make=partial(_on_topology, name, spec))


def cppn_entry(name: str, spec: type, fill: Callable[..., CppnBrain], *,
               topology_options: tuple[str, ...] = ()) -> BrainEntry:
    """A CPPN brain for any body: ``fill`` (:mod:`brains.cppn_mapping`) around ``spec``."""
    return BrainEntry(name=name, genome_kind="cppn", body=None,
                      options=(*init_options(spec), *topology_options, "cppn_config"),
                      make=partial(_cppn_filled, name, spec, fill))


_COUPLING = ("coupling_range",)

BRAINS: dict[str, BrainEntry] = {
    entry.name: entry
    for entry in (
        direct_entry("cpg", CpgSpec, topology_options=_COUPLING),
        direct_entry("hopf", HopfSpec),
        direct_entry("sine", SineSpec),
        direct_entry("spline", SplineSpec),
        cppn_entry("cppn-cpg", CpgSpec, cppn_cpg_brain, topology_options=_COUPLING),
        cppn_entry("cppn-spline", SplineSpec, cppn_spline_brain),
        cppn_entry("hyperneat", SubstrateSpec, hyperneat_brain),
        BrainEntry(name="ca", genome_kind="table", body="hexapod", options=init_options(CaBrain),
                   make=make_ca_brain),
        BrainEntry(name="walking-engine", genome_kind="vector", body="biped",
                   options=init_options(WalkingEngineSpec),
                   make=partial(_on_plan, "walking-engine", WalkingEngineSpec)),
    )
}
"""Every brain by name, in the order of the documentation."""

BRAIN_NAMES: tuple[str, ...] = tuple(name for name, entry in BRAINS.items() if entry.body is None)
"""Brains for any body (evolution draws from these)."""

BODY_BRAINS: tuple[str, ...] = tuple(name for name, entry in BRAINS.items() if entry.body)
"""Brains for one body only (``make_brain`` raises BrainError for another body)."""


def brain_entry(name: str) -> BrainEntry:
    """The registry entry of brain ``name``; BrainError (listing the known ones) if unknown."""
    if name not in BRAINS:
        raise BrainError(f"unknown brain {name!r}; known: {', '.join(BRAINS)}")
    return BRAINS[name]


def brain_options(name: str) -> tuple[str, ...]:
    """The option names ``make_brain(name, ...)`` accepts."""
    return brain_entry(name).options


def make_brain(name: str, plan: BodyPlan, **options: Any) -> Brain:
    """The brain ``name`` for ``plan``; BrainError for an unknown name or option."""
    entry = brain_entry(name)
    unknown = sorted(set(options) - set(entry.options))
    if unknown:
        raise BrainError(
            f"brain {name!r} has no option {unknown[0]!r}; options: {', '.join(entry.options)}"
        )
    return entry.make(plan, options)


__all__ = [
    "BODY_BRAINS",
    "BRAINS",
    "BRAIN_NAMES",
    "BrainEntry",
    "BrainMaker",
    "brain_entry",
    "brain_options",
    "cppn_entry",
    "direct_entry",
    "init_options",
    "make_brain",
]
