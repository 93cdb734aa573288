"""Brains: controllers for any body plan, and the CPPN/HyperNEAT mapping onto them.

``make_brain(name, plan, **options)`` builds the brain ``name`` for a body from its entry in
:data:`BRAINS` (:mod:`brains.registry`), a :class:`brains.base.Brain` (the one interface of
every brain: its genome, its controllers, what a learner starts from):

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

An entry says the brain's genome kind and the body it drives: :data:`BRAIN_NAMES` are the
brains for any body (evolution draws from these); :data:`BODY_BRAINS` those made for one
reference body, which refuse any other (``ca``: the lookup-table automata of paper 002 on the
hexapod; ``walking-engine``: the walking engine of paper 003 on the biped).

Parameters are named ``"<joint name>/<parameter>"`` after :attr:`bodies.plan.Joint.name` (the
slot path), so :func:`map_parameters` carries learned values from one body to another.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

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
from brains.ca import CaBrain
from brains.cpg import CpgSpec
from brains.cppn_mapping import CppnBrain
from brains.hopf import HopfSpec
from brains.registry import (
    BODY_BRAINS,
    BRAIN_NAMES,
    BRAINS,
    BrainEntry,
    brain_entry,
    brain_options,
    make_brain,
)
from brains.sine import SineSpec
from brains.spline import SplineSpec
from brains.substrate import SubstrateSpec
from brains.topology import BrainTopology
from brains.walking_engine import WalkingEngineSpec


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
    "BRAINS",
    "BRAIN_NAMES",
    "Brain",
    "BrainEntry",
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
    "brain_entry",
    "brain_options",
    "check_parameters",
    "make_brain",
    "map_parameters",
]
