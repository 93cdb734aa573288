"""The brain registry: every brain for every body, rest at zero, determinism, vectorization."""

from __future__ import annotations

import pickle
import sys
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from brain_bodies import gecko_like, snake_like

from bodies.library import reference_plan
from bodies.plan import BodyPlan
from brains import (
    BODY_BRAINS,
    BRAIN_NAMES,
    BRAINS,
    brain_options,
    make_brain,
    map_parameters,
)
from brains.base import BrainError, BrainSpec, Controller, Sensors
from brains.cppn_mapping import CppnBrain
from genome.cppn import CppnGenome


def _sensors(n: int, angle: float = 0.0) -> Sensors:
    return Sensors(
        time_s=0.0, joint_angles_rad=np.full(n, angle), joint_velocities_rad_s=np.zeros(n)
    )


def _rest_vector(name: str, spec: BrainSpec) -> np.ndarray:
    """The parameters that mean 'no movement' for each brain."""
    if name in ("spline", "cppn-spline"):
        return np.full(spec.n_parameters, 0.5)
    return np.zeros(spec.n_parameters)  # hopf is built with learn_amplitudes: amplitudes 0


def _make(name: str, plan: BodyPlan) -> BrainSpec:
    options: dict[str, Any] = {"learn_amplitudes": True} if name == "hopf" else {}
    return make_brain(name, plan, **options)


def test_the_brains_for_any_body_and_for_one_body_are_these() -> None:
    assert BRAIN_NAMES == ("cpg", "hopf", "sine", "spline", "cppn-cpg", "cppn-spline", "hyperneat")
    assert BODY_BRAINS == ("ca", "walking-engine")
    assert {name: BRAINS[name].body for name in BODY_BRAINS} == {"ca": "hexapod",
                                                                 "walking-engine": "biped"}


@pytest.mark.parametrize("name", BRAINS)
def test_every_brain_makes_a_controller_for_a_body_it_accepts(name: str) -> None:
    entry = BRAINS[name]
    plan = reference_plan(entry.body or "spider")
    brain = make_brain(name, plan)
    assert (brain.name, brain.genome_kind) == (name, entry.genome_kind)
    controller = brain.controller_for(brain.born_candidate(brain.random_genome(
        np.random.default_rng(1))))
    n = len(plan.active_joints)
    targets = controller.control(1 / 60, _sensors(n))
    assert targets.shape == (n,) and np.all(np.isfinite(targets))


@pytest.mark.parametrize("name", BODY_BRAINS)
def test_a_brain_for_one_body_refuses_another(name: str) -> None:
    with pytest.raises(BrainError, match=BRAINS[name].body):
        make_brain(name, reference_plan("gecko"))


@pytest.mark.parametrize("name", BRAIN_NAMES)
def test_every_brain_fits_the_contract(name: str) -> None:
    plan = gecko_like()
    spec = make_brain(name, plan)
    assert spec.name == name
    names = spec.parameter_names()
    assert len(names) == spec.n_parameters == len(set(names))
    joints = {j.name for j in plan.active_joints}
    assert {n.split("/")[0] for n in names if "/" in n} == joints
    low, high = spec.bounds()
    for rng in (None, np.random.default_rng(0)):
        x0 = spec.initial_parameters(rng)
        assert x0.shape == (spec.n_parameters,)
        assert np.all((low <= x0) & (x0 <= high))
    controller = spec.controller(spec.initial_parameters())
    assert isinstance(controller, Controller)
    targets = controller.control(1 / 60, _sensors(6))
    assert targets.shape == (6,) and targets.dtype == float
    with pytest.raises(BrainError, match=f"brain '{spec.name}' expects {spec.n_parameters}"):
        spec.controller(np.zeros(spec.n_parameters + 1))


@pytest.mark.parametrize("name", BRAIN_NAMES)
def test_rest_parameters_give_constant_zero_targets(name: str) -> None:
    spec = _make(name, gecko_like())
    controller = spec.controller(_rest_vector(name, spec))
    for step in range(300):
        assert np.all(controller.control(1 / 60, _sensors(6, angle=0.01 * step)) == 0.0)


@pytest.mark.parametrize("name", BRAIN_NAMES)
def test_same_parameters_same_targets(name: str) -> None:
    spec = make_brain(name, gecko_like())
    vector = spec.initial_parameters(np.random.default_rng(7))

    def run() -> np.ndarray:
        controller = spec.controller(vector)
        return np.array([controller.control(1 / 60, _sensors(6, 0.1)) for _ in range(200)])

    np.testing.assert_array_equal(run(), run())


def _python_calls(controller: Controller, sensors: Sensors) -> int:
    """How many Python and C function calls one control step makes."""
    controller.control(1 / 60, sensors)  # prepare per-dt caches first
    count = 0

    def profile(_frame: Any, event: str, _arg: Any) -> None:
        nonlocal count
        if event in ("call", "c_call"):
            count += 1

    previous: Callable[..., Any] | None = sys.getprofile()
    sys.setprofile(profile)
    try:
        controller.control(1 / 60, sensors)
    finally:
        sys.setprofile(previous)
    return count


@pytest.mark.parametrize("name", BRAIN_NAMES)
def test_control_is_vectorized_over_joints(name: str) -> None:
    """A 30-joint body costs the same number of calls per step as a 3-joint body."""
    counts = []
    for n in (3, 30):
        spec = make_brain(name, snake_like(n))
        controller = spec.controller(spec.initial_parameters(np.random.default_rng(0)))
        counts.append(_python_calls(controller, _sensors(n, 0.2)))
    assert counts[0] == counts[1]


def test_unknown_brain_and_option_are_brain_errors() -> None:
    with pytest.raises(BrainError, match="unknown brain 'cgp'; known: cpg, hopf"):
        make_brain("cgp", gecko_like())
    with pytest.raises(BrainError, match="brain 'sine' has no option 'frequency'; options:"):
        make_brain("sine", gecko_like(), frequency=1.0)
    assert "coupling_range" in brain_options("cppn-cpg")
    assert "cppn_config" in brain_options("hyperneat")


@pytest.mark.parametrize("name", BRAIN_NAMES)
def test_cppn_brains_are_cppn_brains(name: str) -> None:
    brain = make_brain(name, gecko_like())
    assert isinstance(brain, CppnBrain) == (BRAINS[name].genome_kind == "cppn")


def test_parameters_carry_over_to_another_body_by_joint_name() -> None:
    small, big = make_brain("sine", snake_like(3)), make_brain("sine", snake_like(5))
    learned = small.initial_parameters(np.random.default_rng(3))
    vector, carried = map_parameters(small.parameter_names(), learned, big)
    assert carried == small.n_parameters  # every joint of the small snake exists in the big one
    np.testing.assert_array_equal(vector[:9], learned[:9])
    np.testing.assert_array_equal(vector[9:15], big.initial_parameters()[9:15])
    assert vector[-1] == learned[-1]  # the shared frequency


@pytest.mark.parametrize("name", BRAIN_NAMES)
def test_specs_pickle_for_worker_processes(name: str) -> None:
    spec = make_brain(name, gecko_like())
    copy = pickle.loads(pickle.dumps(spec))
    vector = spec.initial_parameters(np.random.default_rng(2))
    a, b = spec.controller(vector), copy.controller(vector)
    for _ in range(30):
        np.testing.assert_array_equal(
            a.control(1 / 60, _sensors(6)), b.control(1 / 60, _sensors(6))
        )
    if isinstance(spec, CppnBrain):
        cppn = spec.random_genome(np.random.default_rng(0))
        assert isinstance(cppn, CppnGenome)
        np.testing.assert_array_equal(spec.express(cppn), copy.express(cppn))
