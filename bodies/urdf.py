"""URDF export of any :class:`~bodies.plan.BodyPlan` (our own writer; PyBullet has none).

Each link's URDF frame sits at its parent joint's anchor (the base's at the world origin),
aligned with the world frame at the development pose, so every joint origin is a pure
translation and its axis is the plan's world axis. Inertials use the plan's principal moments
with the principal-axis orientation as the inertial ``rpy`` (load with PyBullet's
``URDF_USE_INERTIA_FROM_FILE`` flag to keep them; by default it recomputes inertia from the
collision shapes). Shapes become matching
``<visual>`` and ``<collision>`` elements. Loop constraints have no URDF form; they are listed in
a comment (PyBullet users add them with ``createConstraint``).
"""

from __future__ import annotations

import math
from xml.sax.saxutils import escape, quoteattr

import numpy as np

from bodies.plan import BodyPlan, Joint, Link, Quat, Shape, Vec3
from bodies.rotations import quat_to_matrix


def plan_to_urdf(plan: BodyPlan, *, robot_name: str | None = None) -> str:
    """URDF text of ``plan``; the robot is named ``robot_name``, the plan's name, or "body"."""
    name = robot_name or plan.name or "body"
    origins = _link_origins(plan)
    lines = ['<?xml version="1.0"?>', f"<robot name={quoteattr(name)}>"]
    for link in plan.links:
        lines.extend(_link_xml(link, origins[link.index]))
    for joint in plan.joints:
        lines.extend(_joint_xml(plan, joint, origins))
    for constraint in plan.constraints:
        lines.append(
            f"  <!-- loop constraint {escape(constraint.name)}: link {constraint.link_a} and "
            f"link {constraint.link_b} pinned at {_xyz(constraint.point_m)} (world) -->"
        )
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def _link_origins(plan: BodyPlan) -> dict[int, np.ndarray]:
    origins = {0: np.zeros(3)}
    for joint in plan.joints:
        origins[joint.child_link] = np.asarray(joint.position_m, dtype=float)
    return origins


def _link_xml(link: Link, origin: np.ndarray) -> list[str]:
    com = np.asarray(link.com_m) - origin
    ixx, iyy, izz = link.inertia_diag_kg_m2
    lines = [
        f"  <link name={quoteattr(link.name)}>",
        "    <inertial>",
        f'      <origin xyz="{_xyz(com)}" rpy="{_rpy(link.inertia_orientation_xyzw)}"/>',
        f'      <mass value="{_num(link.mass_kg)}"/>',
        f'      <inertia ixx="{_num(ixx)}" ixy="0" ixz="0" iyy="{_num(iyy)}" iyz="0" '
        f'izz="{_num(izz)}"/>',
        "    </inertial>",
    ]
    for shape in link.shapes:
        lines.extend(_shape_xml("visual", shape, origin))
        lines.extend(_shape_xml("collision", shape, origin))
    lines.append("  </link>")
    return lines


def _shape_xml(element: str, shape: Shape, origin: np.ndarray) -> list[str]:
    position = np.asarray(shape.position_m) - origin
    lines = [
        f"    <{element}>",
        f'      <origin xyz="{_xyz(position)}" rpy="{_rpy(shape.orientation_xyzw)}"/>',
        f"      <geometry>{_geometry(shape)}</geometry>",
    ]
    if element == "visual":
        rgba = " ".join(_num(c) for c in shape.rgba)
        material = f"module{shape.module_index}"
        lines.append(f'      <material name="{material}"><color rgba="{rgba}"/></material>')
    lines.append(f"    </{element}>")
    return lines


def _geometry(shape: Shape) -> str:
    a, b, _ = shape.size_m
    if shape.kind == "box":
        return f'<box size="{_xyz(shape.size_m)}"/>'
    if shape.kind == "cylinder":
        return f'<cylinder radius="{_num(a)}" length="{_num(b)}"/>'
    return f'<sphere radius="{_num(a)}"/>'


def _joint_xml(plan: BodyPlan, joint: Joint, origins: dict[int, np.ndarray]) -> list[str]:
    offset = origins[joint.child_link] - origins[joint.parent_link]
    lines = [
        f'  <joint name={quoteattr(joint.name)} type="{joint.kind}">',
        f"    <parent link={quoteattr(plan.links[joint.parent_link].name)}/>",
        f"    <child link={quoteattr(plan.links[joint.child_link].name)}/>",
        f'    <origin xyz="{_xyz(offset)}" rpy="0 0 0"/>',
    ]
    if joint.kind != "fixed":
        lines.append(f'    <axis xyz="{_xyz(joint.axis)}"/>')
    if joint.kind == "revolute":
        lines.append(
            f'    <limit lower="{_num(joint.lower_rad)}" upper="{_num(joint.upper_rad)}" '
            f'effort="{_num(joint.max_torque_nm)}" velocity="{_num(joint.max_speed_rad_s)}"/>'
        )
    elif joint.kind == "continuous":
        lines.append(
            f'    <limit effort="{_num(joint.max_torque_nm)}" '
            f'velocity="{_num(joint.max_speed_rad_s)}"/>'
        )
    lines.append("  </joint>")
    return lines


def _rpy(quaternion: Quat) -> str:
    return _xyz(quat_to_rpy(quaternion))


def quat_to_rpy(quaternion: Quat) -> tuple[float, float, float]:
    """URDF roll, pitch, yaw (rad) of an (x, y, z, w) quaternion: R = Rz(yaw) Ry(pitch) Rx(roll).

    At gimbal lock (pitch = +-pi/2) roll is set to 0 and yaw carries the whole turn.
    """
    m = quat_to_matrix(quaternion)
    pitch = math.asin(max(-1.0, min(1.0, -m[2, 0])))
    if math.hypot(m[2, 1], m[2, 2]) > 1e-9:
        return math.atan2(m[2, 1], m[2, 2]), pitch, math.atan2(m[1, 0], m[0, 0])
    return 0.0, pitch, math.atan2(-m[0, 1], m[1, 1])


def _xyz(values: Vec3 | np.ndarray | tuple[float, float, float]) -> str:
    return " ".join(_num(float(v)) for v in values)


def _num(value: float) -> str:
    return f"{value + 0.0:.12g}"


__all__ = ["plan_to_urdf", "quat_to_rpy"]
