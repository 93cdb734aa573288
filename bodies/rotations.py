"""Rotations: quaternions (x, y, z, w, as PyBullet), rotation matrices, tilt and heading.

Pure numpy (and scipy's ``Rotation`` where noted); float64 arrays, angles in radians. Used by
development (:mod:`bodies.placement`, :mod:`bodies.inertia`), kinematics, the simulator and the
recordings alike.
"""

from __future__ import annotations

import functools
import math

import numpy as np

_Quat = tuple[float, float, float, float]


def quat_to_matrix(q: _Quat) -> np.ndarray:
    """Rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_to_quat(rotation: np.ndarray) -> _Quat:
    """Unit quaternion (x, y, z, w) of a proper rotation matrix (Shepperd's method), w >= 0."""
    m = rotation
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0.0:
        s = math.sqrt(trace + 1.0) * 2.0
        w, x = 0.25 * s, (m[2, 1] - m[1, 2]) / s
        y, z = (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2.0
        w, x = (m[2, 1] - m[1, 2]) / s, 0.25 * s
        y, z = (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2.0
        w, x = (m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s
        y, z = 0.25 * s, (m[1, 2] + m[2, 1]) / s
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2.0
        w, x = (m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s
        y, z = (m[1, 2] + m[2, 1]) / s, 0.25 * s
    sign = -1.0 if w < 0.0 else 1.0
    norm = math.sqrt(x * x + y * y + z * z + w * w) * sign
    return (float(x / norm), float(y / norm), float(z / norm), float(w / norm))


def matrices_to_quats(rotations: np.ndarray) -> np.ndarray:
    """Unit quaternions (n, 4) as (x, y, z, w), w >= 0, of proper rotation matrices (n, 3, 3).

    Vectorized Shepperd's method: per matrix, the largest of 4w^2, 4x^2, 4y^2, 4z^2 picks the
    numerically safe formula. Components are rounded to 1e-12.
    """
    m = rotations
    m00, m11, m22 = m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]
    candidates = np.stack(
        (1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22),
        axis=1,
    )
    best = np.argmax(candidates, axis=1)
    s = 2.0 * np.sqrt(np.maximum(candidates[np.arange(len(m)), best], 1e-300))
    d21, d02, d10 = m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]
    s01, s02, s12 = m[:, 0, 1] + m[:, 1, 0], m[:, 0, 2] + m[:, 2, 0], m[:, 1, 2] + m[:, 2, 1]
    quarter = 0.25 * s
    by_case = np.stack(
        (
            np.stack((d21 / s, d02 / s, d10 / s, quarter), axis=1),
            np.stack((quarter, s01 / s, s02 / s, d21 / s), axis=1),
            np.stack((s01 / s, quarter, s12 / s, d02 / s), axis=1),
            np.stack((s02 / s, s12 / s, quarter, d10 / s), axis=1),
        ),
        axis=0,
    )
    quats = by_case[best, np.arange(len(m))]
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    quats *= np.where(quats[:, 3:4] < 0.0, -1.0, 1.0)
    return np.round(quats, 12) + 0.0


def axis_angle_matrix(axis: np.ndarray, angle_rad: float) -> np.ndarray:
    """Rotation matrix of ``angle_rad`` about the unit ``axis`` (Rodrigues)."""
    x, y, z = axis
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + math.sin(angle_rad) * k + (1.0 - math.cos(angle_rad)) * (k @ k)


@functools.lru_cache(maxsize=64)
def rotation_about_x(angle_rad: float) -> np.ndarray:
    """Rotation by ``angle_rad`` about x (memoized; callers must not modify the result)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def frame_from_normal_tangent(
    normal: tuple[float, float, float], tangent: tuple[float, float, float]
) -> np.ndarray:
    """Rotation whose columns are x = normal, y = tangent x normal, z = tangent."""
    x = np.asarray(normal, dtype=float)
    z = np.asarray(tangent, dtype=float)
    y = np.array([z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]])
    return np.column_stack((x, y, z))


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton products ``a * b`` of (..., 4) quaternions (x, y, z, w)."""
    ax, ay, az, aw = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bx, by, bz, bw = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ], axis=-1)


def quat_rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(..., 3) vectors ``v`` rotated by unit quaternions ``q`` (..., 4)."""
    u, w = q[..., :3], q[..., 3:]
    t = 2.0 * _cross(u, v)
    return np.asarray(v + w * t + _cross(u, t))


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross products of (..., 3) arrays (faster than ``np.cross`` on small arrays)."""
    ax, ay, az = a[..., 0], a[..., 1], a[..., 2]
    bx, by, bz = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx], axis=-1)


def yaw_quat(yaw_rad: float) -> _Quat:
    """The quaternion of a turn by ``yaw_rad`` about the world z axis."""
    return (0.0, 0.0, math.sin(0.5 * yaw_rad), math.cos(0.5 * yaw_rad))


def link_frame_orientations(
    inertial_xyzw: np.ndarray, inertia_orientation_xyzw: _Quat
) -> np.ndarray:
    """Link frame orientations (n, 4) from the orientations (n, 4) of its inertial frame (what
    PyBullet reports for a base), whose axes are turned by ``inertia_orientation_xyzw`` in the
    link frame (scipy)."""
    if len(inertial_xyzw) == 0:
        return inertial_xyzw
    from scipy.spatial.transform import Rotation  # 0.25 s: not at the import of the CLI parser

    principal = Rotation.from_quat(inertia_orientation_xyzw)
    return np.asarray((Rotation.from_quat(inertial_xyzw) * principal.inv()).as_quat())


def up_in_inertial_frame(inertia_orientation_xyzw: _Quat) -> np.ndarray:
    """The link frame's z axis in the link's inertial frame (whose axes are turned by
    ``inertia_orientation_xyzw``)."""
    return quat_to_matrix(inertia_orientation_xyzw).T @ np.array([0.0, 0.0, 1.0])


def up_z(orientation_xyzw: _Quat, up_local: np.ndarray) -> float:
    """World z component of the body axis ``up_local`` of a frame at ``orientation_xyzw``:
    below 0 the axis points below the horizon."""
    return float((quat_to_matrix(orientation_xyzw) @ up_local)[2])


def tilt_angles(orientations_xyzw: np.ndarray) -> np.ndarray:
    """(n, 3) forward-back tilt, left-right tilt and tilt from the vertical (rad) of frame
    orientations (n, 4; x, y, z, w): the frame's up axis, turned into its own heading (yaw
    removed), gives ``fb = atan2(up_x, up_z)`` and ``lr = atan2(up_y, up_z)`` (scipy)."""
    from scipy.spatial.transform import Rotation  # 0.25 s: not at the import of the CLI parser

    quats = np.asarray(orientations_xyzw, dtype=float).reshape(-1, 4)
    if len(quats) == 0:
        return np.zeros((0, 3))
    rotations = Rotation.from_quat(quats)
    up = rotations.apply([0.0, 0.0, 1.0])
    forward = rotations.apply([1.0, 0.0, 0.0])
    yaw = np.arctan2(forward[:, 1], forward[:, 0])
    cos, sin = np.cos(yaw), np.sin(yaw)
    up_x = cos * up[:, 0] + sin * up[:, 1]
    up_y = -sin * up[:, 0] + cos * up[:, 1]
    return np.column_stack([
        np.arctan2(up_x, up[:, 2]), np.arctan2(up_y, up[:, 2]),
        np.arccos(np.clip(up[:, 2], -1.0, 1.0)),
    ])


__all__ = [
    "axis_angle_matrix",
    "frame_from_normal_tangent",
    "link_frame_orientations",
    "matrices_to_quats",
    "matrix_to_quat",
    "quat_multiply",
    "quat_rotate",
    "quat_to_matrix",
    "rotation_about_x",
    "tilt_angles",
    "up_in_inertial_frame",
    "up_z",
    "yaw_quat",
]
