"""The LocoKit quadruped plan and the leg's kinematic model (paper 000 Fig. 2, sec. 6.3)."""

from __future__ import annotations

import contextlib
import io
import math

import numpy as np
import pytest

from bodies.catalog import get_catalog
from bodies.catalog import locokit as catalog
from bodies.errors import BodyError
from bodies.library import REFERENCE_BODIES, reference_plan
from bodies.locokit import LEG_NAMES, quadruped_plan
from bodies.locokit_leg import (
    MANUAL_LEG,
    LegDesign,
    LegFitnessWeights,
    check_leg,
    evaluate_leg,
    foot_trajectory_mm,
    knee_and_foot_mm,
    max_step_length_mm,
    narrow_limits,
    reachable_area_mm2,
    scale_leg,
    step_length_mm,
)
from ecosystem.cli.main import main


def test_quadruped_is_a_reference_body_with_8_actuators_and_4_loops() -> None:
    assert "locokit-quadruped" in REFERENCE_BODIES
    plan = reference_plan("locokit-quadruped")
    assert plan.name == "locokit-quadruped"
    assert len(plan.active_joints) == 8
    assert all(j.kind == "continuous" for j in plan.joints)
    assert [j.name for j in plan.active_joints] == [
        f"{leg}.{crank}" for leg in LEG_NAMES for crank in ("front", "rear")
    ]
    assert len(plan.constraints) == 4
    assert plan.mass_kg == pytest.approx(catalog.QUADRUPED_MASS_KG)


def test_tol_bodies_lists_the_quadruped_with_8_actuators() -> None:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["bodies"]) == 0
    line = next(row for row in out.getvalue().splitlines() if row.startswith("locokit-quadruped"))
    assert line.split()[1:4] == ["locokit", "17", "8"]


def test_passive_pins_are_free_and_actuators_have_rx10_limits() -> None:
    plan = quadruped_plan()
    passive = [j for j in plan.joints if not j.active]
    assert len(passive) == 8 and all(j.max_torque_nm == 0.0 for j in passive)
    for joint in plan.active_joints:
        assert joint.parent_link == 0  # the actuators sit in the body
        assert joint.max_torque_nm == catalog.ACTUATOR_STALL_TORQUE_NM
        assert joint.axis == (0.0, 1.0, 0.0)


def test_loop_constraints_close_at_the_development_pose() -> None:
    plan = quadruped_plan()
    leg = MANUAL_LEG
    for constraint in plan.constraints:
        knee = np.asarray(constraint.point_m)
        front_pin = np.asarray(plan.joints[constraint.link_a - 1].position_m)
        rear_pin = np.asarray(plan.joints[constraint.link_b - 1].position_m)
        assert np.linalg.norm(knee - front_pin) * 1000 == pytest.approx(leg.front_coupler_mm)
        assert np.linalg.norm(knee - rear_pin) * 1000 == pytest.approx(leg.rear_coupler_mm)
        assert constraint.max_force_n > catalog.ACTUATOR_STALL_TORQUE_NM / 0.018


def test_parallel_equal_cranks_translate_the_foot_on_a_circle() -> None:
    """Equal cranks in phase keep p7 - p8 constant: the foot moves on a circle of the crank
    radius (a known answer of the kinematic model)."""
    foot = foot_trajectory_mm(MANUAL_LEG, 0.0)
    centre = foot.mean(axis=0)
    radii = np.linalg.norm(foot - centre, axis=1)
    np.testing.assert_allclose(radii, MANUAL_LEG.front_crank_mm, rtol=1e-6)
    r = MANUAL_LEG.front_crank_mm
    chord = 2 * math.sqrt(r * r - (r - 0.2 * 2 * r) ** 2)  # stance band: lowest 20 % of height
    assert step_length_mm(MANUAL_LEG, 0.0) == pytest.approx(chord, rel=0.01)


def test_manual_leg_has_sensible_area_step_and_length() -> None:
    e = evaluate_leg(MANUAL_LEG)
    assert e.feasible and e.reason == "ok"
    assert e.total_length_mm == pytest.approx(356.0)
    front, rear = np.meshgrid(np.linspace(0, 2 * np.pi, 64), np.linspace(0, 2 * np.pi, 64))
    _, foot, _ = knee_and_foot_mm(MANUAL_LEG, front, rear)
    span = foot.reshape(-1, 2).max(axis=0) - foot.reshape(-1, 2).min(axis=0)
    assert 0.3 * span.prod() < e.area_mm2 < span.prod()
    assert 2 * MANUAL_LEG.front_crank_mm < e.step_mm <= span[0] + 1e-9
    step, shift = max_step_length_mm(MANUAL_LEG)
    assert step == e.step_mm and 0.0 <= shift < 2 * math.pi


def test_kinematic_terms_scale_with_the_leg() -> None:
    bigger = scale_leg(MANUAL_LEG, 1.5)
    assert reachable_area_mm2(bigger) == pytest.approx(2.25 * reachable_area_mm2(MANUAL_LEG),
                                                       rel=0.03)
    assert max_step_length_mm(bigger)[0] == pytest.approx(1.5 * max_step_length_mm(MANUAL_LEG)[0],
                                                          rel=0.02)
    assert bigger.total_length_mm == pytest.approx(1.5 * MANUAL_LEG.total_length_mm)


def test_area_does_not_depend_on_the_raster() -> None:
    fine, coarse = reachable_area_mm2(MANUAL_LEG, 1.0), reachable_area_mm2(MANUAL_LEG, 2.0)
    assert coarse == pytest.approx(fine, rel=0.02)


def test_eq8_is_the_weighted_sum_of_the_normalized_terms() -> None:
    w = LegFitnessWeights()
    assert (w.alpha, w.beta, w.gamma) == (0.6, 0.25, 0.15)
    e = evaluate_leg(MANUAL_LEG, w)
    expected = (w.alpha * e.area_mm2 / w.area_max_mm2 + w.beta * e.step_mm / w.step_max_mm
                + w.gamma * w.length_min_mm / e.total_length_mm)
    assert e.fitness == pytest.approx(expected)
    assert 0.0 < e.fitness < 1.0


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"front_crank_mm": 60.0}, "front_crank_mm = 60.0 mm outside"),
        ({"front_coupler_mm": 45.0, "rear_coupler_mm": 45.0}, "does not close"),
        ({"actuator_spacing_mm": 60.0, "front_crank_mm": 25.0, "rear_crank_mm": 25.0},
         "crank disks overlap"),
    ],
)
def test_hard_constraints_give_zero_fitness_and_say_why(change: dict, message: str) -> None:
    design = LegDesign(**{**vars(MANUAL_LEG), **change})
    assert message in check_leg(design)
    e = evaluate_leg(design)
    assert not e.feasible and e.fitness == 0.0 and message in e.reason


def test_leg_design_round_trips_through_its_array() -> None:
    assert LegDesign.from_array(MANUAL_LEG.as_array()) == MANUAL_LEG
    with pytest.raises(BodyError, match="6 lengths"):
        LegDesign.from_array(np.ones(5))


def test_catalog_stick_mass_follows_its_length_gene() -> None:
    geometry = get_catalog("locokit").geometry("stick", (0.1,))
    assert geometry.mass_kg == pytest.approx(0.1 * catalog.STICK_MASS_PER_M_KG)
    clipped = get_catalog("locokit").geometry("stick", (9.0,))
    assert clipped.slots[0].position_m[0] == catalog.STICK_LENGTH_LIMITS_M[1]
    actuator = get_catalog("locokit").geometry("actuator")
    assert actuator.joint is not None and actuator.joint.kind == "continuous"
    assert actuator.mass_kg > catalog.ACTUATOR_MASS_KG


def test_narrow_reachable_space_admits_the_manual_leg_and_rejects_a_long_foot() -> None:
    limits = narrow_limits()
    assert check_leg(MANUAL_LEG, limits) == "ok"
    long_foot = LegDesign(**{**vars(MANUAL_LEG), "foot_extension_mm": 120.0})
    assert check_leg(long_foot) == "ok"
    assert "legal reachable space" in check_leg(long_foot, limits)
