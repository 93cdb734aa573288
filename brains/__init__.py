"""Brains: controllers for any body plan, and the CPPN/HyperNEAT mapping onto them.

``make_brain(name, plan, **options)`` builds the brain ``name`` for a body, a
:class:`brains.base.Brain` (the one interface of every brain: its genome, its controllers, what
a learner starts from):

==============  ===========================================  =================================
name            spec                                         options (see each module's doc)
==============  ===========================================  =================================
``cpg``         :class:`brains.cpg.CpgSpec`                  frequency_hz, initial_amplitude,
                                                             state_limit, parametrization,
                                                             coupling_range
``hopf``        :class:`brains.hopf.HopfSpec`                omega_hz, mode, amplitude_rad,
                                                             gamma, coupling_weight,
                                                             feedback_weight, learn_amplitudes,
                                                             learn_frequency, initial_phase,
                                                             direction, initial_radius,
                                                             integrator
``sine``        :class:`brains.sine.SineSpec`                frequency_hz, learn_frequency
``spline``      :class:`brains.spline.SplineSpec`            n_points, period_s
``cppn-cpg``    :class:`CppnBrain` around ``CpgSpec``        cpg options, cppn_config
``cppn-spline`` :class:`CppnBrain` around ``SplineSpec``     spline options, cppn_config
``hyperneat``   :class:`CppnBrain` around ``SubstrateSpec``  omega_rad_s, cppn_config
``ca``          :class:`brains.ca.CaBrain` (hexapod only)    discretization,
                                                             automaton_period_s,
                                                             initial_states,
                                                             move_phase_fraction
``walking-      :class:`brains.walking_engine.               step_length_m, sub_action_s,
engine``        WalkingEngineSpec` (the biped only)          double_support, sway_gain,
                                                             crouch_s, start_steps
==============  ===========================================  =================================

:data:`BRAIN_NAMES` are the brains for any body (evolution draws from these); :data:`BODY_BRAINS`
those made for one reference body, which refuse any other (``ca``: the lookup-table automata of
paper 002 on the hexapod; ``walking-engine``: the walking engine of paper 003 on the biped).

Parameters are named ``"<joint name>/<parameter>"`` after :attr:`bodies.plan.Joint.name` (the
slot path), so :func:`map_parameters` carries learned values from one body to another.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from bodies.plan import BodyPlan
from brains.base import (
    Brain,
    BrainError,
    BrainSpec,
    Candidate,
    Controller,
    GenomeRules,
    GenomeVariation,
    LearnerStart,
    Sensors,
    check_parameters,
)
from brains.ca import CaBrain, make_ca_brain
from brains.cpg import CpgSpec
from brains.cppn_mapping import CPPN_BRAIN_NAMES, CppnBrain, make_cppn_brain
from brains.hopf import HopfSpec
from brains.sine import SineSpec
from brains.spline import SplineSpec
from brains.substrate import SubstrateSpec
from brains.topology import DEFAULT_COUPLING_RANGE, BrainTopology
from brains.walking_engine import WalkingEngineSpec

BRAIN_NAMES: tuple[str, ...] = (
    "cpg",
    "hopf",
    "sine",
    "spline",
    "cppn-cpg",
    "cppn-spline",
    "hyperneat",
)
"""Brains for any body (evolution draws from these)."""

BODY_BRAINS: tuple[str, ...] = ("ca", "walking-engine")
"""Brains for one body only (``make_brain`` raises BrainError for another body)."""

_DIRECT: dict[str, type] = {
    "cpg": CpgSpec,
    "hopf": HopfSpec,
    "sine": SineSpec,
    "spline": SplineSpec,
    "cppn-cpg": CpgSpec,
    "cppn-spline": SplineSpec,
    "hyperneat": SubstrateSpec,
    "walking-engine": WalkingEngineSpec,
}
_INTERNAL_FIELDS = frozenset({"topology", "brain_name", "plan"})


def brain_options(name: str) -> tuple[str, ...]:
    """The option names ``make_brain(name, ...)`` accepts."""
    if name == "ca":
        return tuple(f.name for f in dataclasses.fields(CaBrain) if f.init)
    if name not in _DIRECT:
        known = ", ".join(BRAIN_NAMES + BODY_BRAINS)
        raise BrainError(f"unknown brain {name!r}; known: {known}")
    fields = [f.name for f in dataclasses.fields(_DIRECT[name]) if f.name not in _INTERNAL_FIELDS]
    if _DIRECT[name] is CpgSpec:
        fields.append("coupling_range")
    if name in CPPN_BRAIN_NAMES:
        fields.append("cppn_config")
    return tuple(fields)


def make_brain(name: str, plan: BodyPlan, **options: Any) -> Brain:
    """The brain ``name`` for ``plan``; BrainError for an unknown name or option."""
    allowed = brain_options(name)
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        raise BrainError(
            f"brain {name!r} has no option {unknown[0]!r}; options: {', '.join(allowed)}"
        )
    if name == "ca":
        return make_ca_brain(plan, **options)
    if name == "walking-engine":
        return _walking_engine(plan, options)
    coupling_range = int(options.pop("coupling_range", DEFAULT_COUPLING_RANGE))
    cppn_config = options.pop("cppn_config", None)
    topology = BrainTopology.from_plan(plan, coupling_range=coupling_range)
    spec_type = _DIRECT[name]
    try:
        direct = spec_type(topology=topology, **options)
    except TypeError as error:
        raise BrainError(f"brain {name!r}: bad options {options}: {error}") from error
    if name in CPPN_BRAIN_NAMES:
        return make_cppn_brain(name, direct, cppn_config)
    brain: Brain = direct
    return brain


def _walking_engine(plan: BodyPlan, options: dict[str, Any]) -> Brain:
    try:
        engine = WalkingEngineSpec(plan=plan, **options)
    except TypeError as error:
        raise BrainError(f"brain 'walking-engine': bad options {options}: {error}") from error
    brain: Brain = engine
    return brain


def map_parameters(
    names: Sequence[str], values: np.ndarray, target: BrainSpec
) -> tuple[np.ndarray, int]:
    """Carry values onto ``target`` by parameter name (Lamarckian transfer across bodies).

    Entries of ``target`` whose name is among ``names`` take that value (clipped to the
    target's bounds); the others keep ``target.initial_parameters()``. Returns the vector and
    how many entries were carried over.
    """
    source = dict(zip(names, np.asarray(values, dtype=float).reshape(-1), strict=True))
    vector = target.initial_parameters()
    low, high = target.bounds()
    carried = 0
    for index, name in enumerate(target.parameter_names()):
        if name in source:
            vector[index] = float(np.clip(source[name], low[index], high[index]))
            carried += 1
    return vector, carried


__all__ = [
    "BODY_BRAINS",
    "BRAIN_NAMES",
    "Brain",
    "BrainError",
    "BrainSpec",
    "BrainTopology",
    "CaBrain",
    "Candidate",
    "Controller",
    "CpgSpec",
    "CppnBrain",
    "GenomeRules",
    "GenomeVariation",
    "HopfSpec",
    "LearnerStart",
    "Sensors",
    "SineSpec",
    "SplineSpec",
    "SubstrateSpec",
    "WalkingEngineSpec",
    "brain_options",
    "check_parameters",
    "make_brain",
    "map_parameters",
]
