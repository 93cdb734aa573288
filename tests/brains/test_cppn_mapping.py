"""CPPN brains: one CPPN gives valid parameters for any body; express semantics."""

from __future__ import annotations

import numpy as np
import pytest
from brain_bodies import gecko_like

from bodies.develop import develop
from bodies.library import reference_plan
from bodies.plan import BodyPlan
from brains import BRAINS, make_brain
from brains.base import BrainError, Sensors
from brains.cppn_mapping import CppnBrain
from genome.body import BodyLimits, random_body
from genome.cppn import (
    CppnConfig,
    CppnConnection,
    CppnGenome,
    CppnNode,
    connection_innovation,
    mutate_cppn,
)
from genome.cppn_network import cppn_network

CPPN_BRAIN_NAMES = tuple(name for name, entry in BRAINS.items() if entry.genome_kind == "cppn")


def _brain(name: str, plan: BodyPlan, **options) -> CppnBrain:  # type: ignore[no-untyped-def]
    brain = make_brain(name, plan, **options)
    assert isinstance(brain, CppnBrain)
    return brain


def _grown_cppn(brain: CppnBrain, seed: int) -> CppnGenome:
    rng = np.random.default_rng(seed)
    cppn = brain.random_genome(rng)
    assert isinstance(cppn, CppnGenome)
    for _ in range(15):
        cppn = mutate_cppn(cppn, brain.cppn_config, rng)
    return cppn


def _bodies() -> list[BodyPlan]:
    """Gecko, spider and 100 random bodies of all families (robogen, yamor, locokit)."""
    rng = np.random.default_rng(2024)
    plans = [reference_plan("gecko"), reference_plan("spider")]
    families = ("robogen", "robogen", "yamor", "locokit")
    while len(plans) < 102:
        family = families[len(plans) % len(families)]
        plan = develop(random_body(family, rng, BodyLimits()))
        if plan.active_joints:
            plans.append(plan)
    return plans


@pytest.mark.parametrize("name", CPPN_BRAIN_NAMES)
def test_one_cppn_makes_valid_brains_for_gecko_spider_and_100_random_bodies(name: str) -> None:
    bodies = _bodies()
    cppn = _grown_cppn(_brain(name, bodies[0]), seed=1)
    for plan in bodies:
        brain = _brain(name, plan)
        vector = brain.express(cppn)
        low, high = brain.bounds()
        assert vector.shape == (brain.n_parameters,)
        assert np.all(np.isfinite(vector))
        assert np.all((vector >= low) & (vector <= high))
        named = {n.split("/")[0] for n in brain.parameter_names()}
        assert {j.name for j in plan.active_joints} <= named  # every hinge gets parameters
    n = len(bodies[0].active_joints)
    controller = _brain(name, bodies[0]).controller_for(cppn)
    sensors = Sensors(time_s=0, joint_angles_rad=np.zeros(n), joint_velocities_rad_s=np.zeros(n))
    targets = np.array([controller.control(1 / 60, sensors) for _ in range(300)])
    assert np.all(np.isfinite(targets))


def _constant_cppn(config: CppnConfig, value: float) -> CppnGenome:
    """A CPPN without connections whose outputs are identity(bias) = ``value``."""
    nodes = tuple(
        CppnNode(key=k, bias=value, response=1.0, activation="identity", aggregation="sum")
        for k in range(config.num_outputs)
    )
    return CppnGenome(key=0, nodes=nodes, connections=())


@pytest.mark.parametrize("name", CPPN_BRAIN_NAMES)
def test_cppn_outputs_map_affinely_onto_bounds(name: str) -> None:
    brain = _brain(name, gecko_like())
    low, high = brain.bounds()
    config = brain.cppn_config
    np.testing.assert_allclose(brain.express(_constant_cppn(config, 0.0)), (low + high) / 2)
    np.testing.assert_allclose(brain.express(_constant_cppn(config, 7.0)), high)
    np.testing.assert_allclose(brain.express(_constant_cppn(config, -1.0)), low)


def test_zero_cppn_spline_and_hyperneat_hold_rest() -> None:
    for name in ("cppn-spline", "hyperneat"):
        brain = _brain(name, gecko_like())
        controller = brain.controller_for(_constant_cppn(brain.cppn_config, 0.0))
        sensors = Sensors(
            time_s=0, joint_angles_rad=np.zeros(6), joint_velocities_rad_s=np.zeros(6)
        )
        assert all(np.all(controller.control(1 / 60, sensors) == 0.0) for _ in range(60))


def _echo_cppn(config: CppnConfig, input_index: int) -> CppnGenome:
    """A CPPN whose output 0 is its input ``input_index`` (0-based); the other outputs are 0."""
    base = _constant_cppn(config, 0.0)
    key = -(input_index + 1)  # neat's key of that input
    link = CppnConnection(
        input_key=key,
        output_key=0,
        weight=1.0,
        enabled=True,
        innovation=connection_innovation(key, 0),
    )
    return CppnGenome(key=0, nodes=base.nodes, connections=(link,))


def _target_z_cppn(config: CppnConfig) -> CppnGenome:
    """Weight output = the target node's z (input 6); bias and gain outputs 0."""
    return _echo_cppn(config, 5)


def test_cpg_queries_follow_the_node_coordinates() -> None:
    """Target z is +1 for x, -1 for y, 0 for output nodes: a CPPN echoing it fixes the weights."""
    brain = _brain("cppn-cpg", gecko_like())
    topology = brain.direct.topology
    n, pairs = topology.n_joints, len(topology.coupled_pairs)
    vector = brain.express(_target_z_cppn(brain.cppn_config))
    per_joint = vector[: 7 * n].reshape(n, 7)
    np.testing.assert_array_equal(per_joint[:, 0], 1.0)  # w_yx: query y -> x, target z = +1
    np.testing.assert_array_equal(per_joint[:, 1], -1.0)  # w_xy: query x -> y, target z = -1
    np.testing.assert_array_equal(per_joint[:, 4], 0.0)  # w_xo: query x -> out, target z = 0
    np.testing.assert_array_equal(per_joint[:, [2, 3, 5]], 0.0)  # biases: output 0 -> middle
    np.testing.assert_array_equal(per_joint[:, 6], 1.0)  # gain in [0, 2]: output 0 -> 1
    np.testing.assert_array_equal(vector[7 * n :], np.ones(pairs))  # x_b -> x_a, z = +1


def test_spline_queries_are_the_knot_times() -> None:
    """A CPPN echoing its t input gives a_k = (t_k + 1) / 2 with t_k = k / n for every hinge."""
    brain = _brain("cppn-spline", gecko_like(), n_points=4)
    values = brain.express(_echo_cppn(brain.cppn_config, 2)).reshape(6, 4)
    np.testing.assert_allclose(values, np.tile((np.arange(4) / 4 + 1) / 2, (6, 1)))


def test_hyperneat_queries_follow_the_substrate_layers() -> None:
    brain = _brain("hyperneat", gecko_like())
    n = brain.direct.topology.n_joints
    vector = brain.express(_target_z_cppn(brain.cppn_config))
    w_in, b_hidden, w_out, b_out = brain.direct.unpack(vector)
    np.testing.assert_array_equal(w_in, np.zeros((n, n + 1)))  # hidden nodes at z = 0
    np.testing.assert_array_equal(w_out, np.full((n, n), 2.0))  # outputs at z = +1: upper bound
    np.testing.assert_array_equal(np.concatenate([b_hidden, b_out]), 0.0)


def test_cpg_parameters_are_the_cppn_at_the_hinge_nodes() -> None:
    """Recompute joint 2's parameters and one coupling by querying the CPPN by hand."""
    brain = _brain("cppn-cpg", reference_plan("spider"))
    cppn = _grown_cppn(brain, seed=5)
    network = cppn_network(cppn, brain.cppn_config)
    topology = brain.direct.topology
    x, y = topology.normalized_xy[2]

    def query(source_z: float, target_z: float) -> np.ndarray:
        raw = network.activate(np.array([[x, y, source_z, x, y, target_z]]))[0]
        return (np.clip(raw, -1, 1) + 1) / 2  # unit interval, mapped onto the bounds below

    vector = brain.express(cppn)
    low, high = brain.bounds()
    x_to_y, y_to_x, x_to_out = query(1, -1), query(-1, 1), query(1, 0)
    expected_unit = [y_to_x[0], x_to_y[0], y_to_x[1], x_to_y[1], *x_to_out]
    block = slice(7 * 2, 7 * 3)
    np.testing.assert_allclose(vector[block], low[block] + expected_unit * (high - low)[block])
    a, b = topology.coupled_pairs[0]
    (xa, ya), (xb, yb) = topology.normalized_xy[a], topology.normalized_xy[b]
    raw = network.activate(np.array([[xb, yb, 1.0, xa, ya, 1.0]]))[0, 0]
    index = 7 * topology.n_joints
    assert vector[index] == pytest.approx(low[index] + (np.clip(raw, -1, 1) + 1) / 2 * 2.0)


def test_wrong_cppn_shape_is_rejected() -> None:
    with pytest.raises(BrainError, match="needs a CPPN with 6 inputs and 3 outputs"):
        make_brain("cppn-cpg", gecko_like(), cppn_config=CppnConfig(num_inputs=3, num_outputs=1))


def test_cppn_brain_delegates_the_direct_spec() -> None:
    brain = _brain("cppn-cpg", gecko_like())
    assert brain.name == "cppn-cpg"
    assert brain.n_parameters == brain.direct.n_parameters
    assert brain.parameter_names() == brain.direct.parameter_names()
    np.testing.assert_array_equal(brain.initial_parameters(), brain.direct.initial_parameters())
