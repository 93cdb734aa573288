"""build_body: one multibody whose frames, masses, joints, motors and loops follow the plan."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from bodies.plan import Shape
from ecosystem.sim.build import build_body, lowest_point_z, shape_lowest_z
from ecosystem.sim.errors import SimError
from ecosystem.sim.world import World
from tests.ecosystem import toy_plans


def lowest_aabb_z(world: World, body_id: int, n_links: int) -> float:
    return min(world.call("getAABB", body_id, i)[0][2] for i in range(-1, n_links - 1))


def test_multibody_matches_the_plan() -> None:
    plan = toy_plans.quadruped_plan()
    with World() as world:
        body = build_body(world, plan)
        assert world.call("getNumJoints", body.body_id) == len(plan.joints)
        for i, link in enumerate(plan.links):
            info = world.call("getDynamicsInfo", body.body_id, i - 1)
            assert info[0] == pytest.approx(link.mass_kg)
            assert info[2] == pytest.approx(link.inertia_diag_kg_m2)
            assert info[1] == pytest.approx(1.0)  # lateral friction
        for joint in plan.joints:
            info = world.call("getJointInfo", body.body_id, joint.child_link - 1)
            assert info[2] == world.pybullet.JOINT_REVOLUTE
            state = world.call("getLinkState", body.body_id, joint.child_link - 1)
            com_rotation = np.reshape(world.call("getMatrixFromQuaternion", state[1]), (3, 3))
            assert (com_rotation @ info[13]).tolist() == pytest.approx(joint.axis, abs=1e-9)
            expected = np.add(joint.position_m, (0.0, 0.0, body.lift_m))
            assert state[4] == pytest.approx(expected.tolist(), abs=1e-6)
            com = np.add(plan.links[joint.child_link].com_m, (0.0, 0.0, body.lift_m))
            assert state[0] == pytest.approx(com.tolist(), abs=1e-6)
        assert body.joint_indices == tuple(range(6))
        assert lowest_aabb_z(world, body.body_id, len(plan.links)) == pytest.approx(0.0, abs=1e-9)


def test_lowest_point_is_exact_for_rotated_primitives() -> None:
    s = np.sqrt(0.5)
    tilted = Shape(kind="cylinder", size_m=(0.02, 0.1, 0.0), position_m=(0.0, 0.0, 1.0),
                   orientation_xyzw=(s, 0.0, 0.0, s), mass_kg=0.1, module_index=0)
    assert shape_lowest_z(tilted) == pytest.approx(1.0 - 0.02)
    upright = dataclasses.replace(tilted, orientation_xyzw=(0.0, 0.0, 0.0, 1.0))
    assert shape_lowest_z(upright) == pytest.approx(1.0 - 0.05)
    box = Shape(kind="box", size_m=(0.1, 0.1, 0.1), position_m=(0.0, 0.0, 0.0),
                orientation_xyzw=(0.0, 0.3826834, 0.0, 0.9238795), mass_kg=0.1, module_index=0)
    assert shape_lowest_z(box) == pytest.approx(-0.05 * np.sqrt(2), rel=1e-6)
    assert lowest_point_z(toy_plans.brick_plan()) == pytest.approx(-0.045)


def test_servo_speed_and_torque_limits_hold_and_passive_joints_swing() -> None:
    plan = toy_plans.four_bar_plan()
    chain = toy_plans.chain_plan(1, axes=((0.0, 0.0, 1.0),))
    with World() as world:
        body = build_body(world, chain)
        assert body.max_speeds_rad_s == (toy_plans.SERVO_SPEED_RAD_S,)
        speeds = []
        for _ in range(30):
            world.call("setJointMotorControlArray", body.body_id, [0],
                       world.pybullet.POSITION_CONTROL, targetPositions=[1.5], forces=[1.0])
            world.step(1)
            speeds.append(world.call("getJointState", body.body_id, 0)[1])
        assert max(speeds) == pytest.approx(toy_plans.SERVO_SPEED_RAD_S, rel=1e-3)
        world.step(240)
        assert world.call("getJointState", body.body_id, 0)[0] == pytest.approx(1.5, abs=1e-3)
        for _ in range(240):  # beyond the joint limit (pi/2): the limit holds
            world.call("setJointMotorControlArray", body.body_id, [0],
                       world.pybullet.POSITION_CONTROL, targetPositions=[2.5], forces=[1.0])
            world.step(1)
        angle = world.call("getJointState", body.body_id, 0)[0]
        assert angle == pytest.approx(chain.joints[0].upper_rad, abs=2e-3)
        world.reset()
        body = build_body(world, plan)
        assert body.passive_joint_indices == (1,)
        assert len(body.constraint_ids) == 1 and world.call("getNumConstraints") == 1


def test_passive_joints_swing_freely_under_gravity() -> None:
    arm = toy_plans.chain_plan(1, axes=((0.0, 1.0, 0.0),))
    passive = dataclasses.replace(arm, joints=(dataclasses.replace(arm.joints[0], active=False),))
    for plan, swings in ((arm, False), (passive, True)):
        with World() as world:
            body = build_body(world, plan)
            world.step(120)
            angle = world.call("getJointState", body.body_id, 0)[0]
        assert (abs(angle) > 0.1) is swings, (plan.joints[0].active, angle)


def test_loop_constraint_pins_the_point_of_both_links() -> None:
    plan = toy_plans.four_bar_plan()
    pin = plan.constraints[0]
    with World() as world:
        body = build_body(world, plan)
        world.step(240)
        points = []
        for link_index in (pin.link_a, pin.link_b):
            if link_index == 0:
                pos, orn = world.call("getBasePositionAndOrientation", body.body_id)
            else:
                pos, orn = world.call("getLinkState", body.body_id, link_index - 1)[:2]
            link = plan.links[link_index]
            local_pos, local_orn = world.call(
                "multiplyTransforms", *world.call("invertTransform", link.com_m,
                                                  link.inertia_orientation_xyzw),
                pin.point_m, (0.0, 0.0, 0.0, 1.0))
            points.append(world.call("multiplyTransforms", pos, orn, local_pos, local_orn)[0])
        assert np.linalg.norm(np.subtract(*points)) < 1e-3


def test_a_plan_pybullet_cannot_build_is_a_clear_error() -> None:
    plan = toy_plans.chain_plan(2)
    light = dataclasses.replace(plan.links[1], mass_kg=0.0)
    bad = dataclasses.replace(plan, links=(plan.links[0], light, plan.links[2]))
    with World() as world, pytest.raises(SimError, match=r"segment0.*mass"):
        build_body(world, bad)


def test_non_adjacent_links_collide_instead_of_passing_through() -> None:
    plan = toy_plans.chain_plan(5, axes=((0.0, 0.0, 1.0),))  # a yaw chain that folds onto itself
    with World() as world:
        body = build_body(world, plan)
        for _ in range(480):
            world.call("setJointMotorControlArray", body.body_id, list(body.joint_indices),
                       world.pybullet.POSITION_CONTROL, targetPositions=[1.5] * 5,
                       forces=[1.0] * 5)
            world.step(1)
        contacts = world.call("getContactPoints", body.body_id, body.body_id)
        angles = [s[0] for s in world.call("getJointStates", body.body_id, body.joint_indices)]
    pairs = {tuple(sorted((c[3], c[4]))) for c in contacts}
    assert pairs and all(abs(a - b) > 1 for a, b in pairs)  # never parent and child
    assert min(c[8] for c in contacts) > -0.001  # no interpenetration beyond 1 mm
    assert min(angles) < 1.4  # the fold stopped at the contact
    assert body.non_colliding_pairs == ()


def test_links_touching_at_the_start_do_not_fight() -> None:
    quadruped = toy_plans.quadruped_plan()
    # move the second leg next to the first (they touch face to face) and into the third
    first, second = quadruped.links[1], quadruped.links[2]
    shape = first.shapes[0]
    moved = dataclasses.replace(
        shape, position_m=(shape.position_m[0] - 0.04, shape.position_m[1], shape.position_m[2]),
        module_index=second.shapes[0].module_index,
    )
    joint = dataclasses.replace(
        quadruped.joints[1], position_m=(moved.position_m[0], 0.045, 0.0), axis=(1.0, 0.0, 0.0)
    )
    links = list(quadruped.links)
    links[2] = dataclasses.replace(second, shapes=(moved,), com_m=moved.position_m)
    joints = list(quadruped.joints)
    joints[1] = joint
    plan = dataclasses.replace(quadruped, links=tuple(links), joints=tuple(joints))
    with World() as world:
        body = build_body(world, plan)
        assert body.non_colliding_pairs == ((1, 2), (2, 3))
        start = world.call("getBasePositionAndOrientation", body.body_id)[0]
        world.step(480)
        contacts = world.call("getContactPoints", body.body_id, body.body_id)
        end = world.call("getBasePositionAndOrientation", body.body_id)[0]
    assert not contacts
    assert np.linalg.norm(np.subtract(end, start)) < 1e-3


def test_frames_match_numpy_kinematics_for_rotated_inertia_and_deep_chains() -> None:
    """PyBullet's link centres of mass and inertial frames, at random joint angles, equal the
    plan's (forward kinematics in numpy): parent-relative link positions, joint axes and
    non-identity principal axes are all passed in the right frames."""
    from scipy.spatial.transform import Rotation

    from bodies.develop import develop
    from bodies.kinematics import trajectory_link_motions
    from genome.body import BodyLimits, random_body

    rng = np.random.default_rng(11)
    plans = [develop(random_body(family, np.random.default_rng(seed), BodyLimits(max_modules=20)))
             for family in ("robogen", "yamor") for seed in range(4)]
    plans = [plan for plan in plans if len(plan.links) > 2]
    rotated = sum(abs(link.inertia_orientation_xyzw[3]) < 0.999 for p in plans for link in p.links)
    deep = sum(joint.parent_link > 0 for p in plans for joint in p.joints)
    assert rotated > 5 and deep > 5  # the case this test is about is really there
    with World() as world:
        for plan in plans:
            world.reset()
            body = build_body(world, plan)
            angles = rng.uniform(-0.8, 0.8, len(body.joint_indices))
            for index, angle in zip(body.joint_indices, angles, strict=True):
                world.call("resetJointState", body.body_id, index, float(angle))
            position, inertial = world.call("getBasePositionAndOrientation", body.body_id)
            base = Rotation.from_quat(inertial) * Rotation.from_quat(
                body.base_com_orientation_xyzw).inv()
            motions = trajectory_link_motions(plan, np.array([position]), base.as_quat()[None],
                                              angles[None])[0]
            for i, link in enumerate(plan.links[1:], start=1):
                state = world.call("getLinkState", body.body_id, i - 1,
                                   computeForwardKinematics=True)
                motion = Rotation.from_quat(motions[i, 3:])
                assert np.allclose(state[0], motion.apply(link.com_m) + motions[i, :3],
                                   atol=1e-9)
                expected = motion * Rotation.from_quat(link.inertia_orientation_xyzw)
                assert (expected.inv() * Rotation.from_quat(state[1])).magnitude() < 1e-9
