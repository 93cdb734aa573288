"""URDF export: well-formed XML, and PyBullet's loadURDF gives back the same links, joints, limits
and mass (tests may import pybullet; the bodies package never does)."""

from __future__ import annotations

import contextlib
import io
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from bodies.develop import develop
from bodies.library import REFERENCE_BODIES, reference_plan
from bodies.plan import BodyPlan
from bodies.urdf import plan_to_urdf
from genome.body import BodyLimits, random_body


@pytest.fixture(scope="module")
def pybullet() -> Iterator[Any]:
    with contextlib.redirect_stdout(io.StringIO()):
        import pybullet as pb
    client = pb.connect(pb.DIRECT)
    yield pb, client
    pb.disconnect(client)


def _reload(
    pybullet: Any, plan: BodyPlan, path: Path
) -> tuple[int, int, float, list[Any]]:
    """Write, load (a fresh file name each time: PyBullet caches files by name) and measure."""
    pb, client = pybullet
    path.write_text(plan_to_urdf(plan), encoding="utf-8")
    body = pb.loadURDF(str(path), physicsClientId=client)
    joints = pb.getNumJoints(body, physicsClientId=client)
    mass = sum(pb.getDynamicsInfo(body, i, physicsClientId=client)[0] for i in range(-1, joints))
    info = [pb.getJointInfo(body, i, physicsClientId=client) for i in range(joints)]
    pb.removeBody(body, physicsClientId=client)
    return joints + 1, joints, mass, info


def _random_plans() -> list[BodyPlan]:
    rng = np.random.default_rng(31)
    return [develop(random_body(family, rng, BodyLimits(max_modules=20)))
            for family in ("robogen", "yamor") for _ in range(10)]


@pytest.mark.parametrize("name", list(REFERENCE_BODIES))
def test_reference_urdf_reloads_with_same_links_joints_and_mass(
    pybullet: Any, tmp_path: Path, name: str
) -> None:
    plan = reference_plan(name)
    links, joints, mass, info = _reload(pybullet, plan, tmp_path / f"{name}.urdf")
    assert links == len(plan.links)
    assert joints == len(plan.joints)
    assert mass == pytest.approx(plan.mass_kg, rel=1e-9)
    for joint, row in zip(plan.joints, info, strict=True):
        assert row[1].decode() == joint.name
        if joint.kind == "revolute":
            assert row[8:10] == pytest.approx((joint.lower_rad, joint.upper_rad))
        assert row[10] == pytest.approx(joint.max_torque_nm)
        assert row[11] == pytest.approx(joint.max_speed_rad_s)


def test_random_body_urdf_reloads(pybullet: Any, tmp_path: Path) -> None:
    for i, plan in enumerate(_random_plans()):
        links, joints, mass, _ = _reload(pybullet, plan, tmp_path / f"random{i}.urdf")
        assert (links, joints) == (len(plan.links), len(plan.joints))
        assert mass == pytest.approx(plan.mass_kg, rel=1e-9)


def test_urdf_is_well_formed_and_named() -> None:
    text = plan_to_urdf(reference_plan("spider"))
    assert text.startswith('<?xml version="1.0"?>\n')
    root = ET.fromstring(text)
    assert root.tag == "robot" and root.get("name") == "spider"
    joints = root.findall("joint")
    assert len(joints) == 8 and {j.get("type") for j in joints} == {"revolute"}
    assert all(j.find("limit") is not None for j in joints)
    assert len(root.findall("link")) == 9
    assert plan_to_urdf(reference_plan("spider"), robot_name="x").count('<robot name="x">') == 1


def test_rpy_reproduces_the_rotation_also_at_gimbal_lock() -> None:
    from scipy.spatial.transform import Rotation

    from bodies.rotations import quat_to_matrix
    from bodies.urdf import quat_to_rpy

    locked = Rotation.from_euler("y", 90, degrees=True) * Rotation.from_euler("x", 30, degrees=True)
    rotations = [*Rotation.random(50, random_state=3), locked,
                 Rotation.from_euler("zy", [40, -90], degrees=True)]
    for rotation in rotations:
        quat = tuple(rotation.as_quat())
        roll, pitch, yaw = quat_to_rpy(quat)  # type: ignore[arg-type]
        rebuilt = Rotation.from_euler("xyz", [roll, pitch, yaw]).as_matrix()
        assert rebuilt == pytest.approx(quat_to_matrix(quat), abs=1e-9)  # type: ignore[arg-type]


def test_urdf_links_sit_where_the_plan_puts_them(pybullet: Any, tmp_path: Path) -> None:
    """At random joint angles, every link's centre of mass, principal axes and moments in the
    loaded URDF equal the plan's (numpy forward kinematics): origins, axes and inertials are
    written in the right frames. (Without ``URDF_USE_INERTIA_FROM_FILE`` PyBullet replaces the
    file's inertia by one computed from the collision shapes.)"""
    from scipy.spatial.transform import Rotation

    from bodies.kinematics import trajectory_link_motions

    pb, client = pybullet
    rng = np.random.default_rng(5)
    for i, plan in enumerate(_random_plans()[::4]):
        path = tmp_path / f"placed{i}.urdf"
        path.write_text(plan_to_urdf(plan), encoding="utf-8")
        body = pb.loadURDF(str(path), flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=client)
        angles = rng.uniform(-0.8, 0.8, len(plan.active_joints))
        for joint, angle in zip(plan.active_joints, angles, strict=True):
            pb.resetJointState(body, joint.child_link - 1, float(angle), physicsClientId=client)
        motions = trajectory_link_motions(plan, np.array([plan.links[0].com_m]),
                                          np.array([[0.0, 0.0, 0.0, 1.0]]), angles[None])[0]
        for index, link in enumerate(plan.links):
            if index == 0:
                com, frame = pb.getBasePositionAndOrientation(body, physicsClientId=client)
            else:
                com, frame = pb.getLinkState(body, index - 1, computeForwardKinematics=True,
                                             physicsClientId=client)[:2]
            motion = Rotation.from_quat(motions[index, 3:])
            assert np.allclose(com, motion.apply(link.com_m) + motions[index, :3], atol=1e-9)
            expected = motion * Rotation.from_quat(link.inertia_orientation_xyzw)
            assert (expected.inv() * Rotation.from_quat(frame)).magnitude() < 1e-6
            moments = pb.getDynamicsInfo(body, index - 1, physicsClientId=client)[2]
            assert moments == pytest.approx(link.inertia_diag_kg_m2, rel=1e-6)
        pb.removeBody(body, physicsClientId=client)
