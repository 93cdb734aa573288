"""Small geometry helpers for development: rotations, quaternions, oriented-box overlap.

All arrays are float64 numpy; lengths in metres, masses in kilograms.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from bodies.plan import BodyPlan, Quat, Vec3, quat_to_matrix, shape_half_extents

OVERLAP_TOLERANCE_M = 1e-6
"""Boxes count as overlapping only if they interpenetrate deeper than this (touching faces are
fine)."""


def matrix_to_quat(rotation: np.ndarray) -> Quat:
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


@functools.lru_cache(maxsize=64)
def rotation_about_x(angle_rad: float) -> np.ndarray:
    """Rotation by ``angle_rad`` about x (memoized; callers must not modify the result)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def frame_from_normal_tangent(normal: Vec3, tangent: Vec3) -> np.ndarray:
    """Rotation whose columns are x = normal, y = tangent x normal, z = tangent."""
    x = np.asarray(normal, dtype=float)
    z = np.asarray(tangent, dtype=float)
    y = np.array([z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]])
    return np.column_stack((x, y, z))


def vec3(values: np.ndarray) -> Vec3:
    """A plain tuple, rounded to 1e-12 (removes float dust like 6e-17 and -0.0)."""
    return (_clean(values[0]), _clean(values[1]), _clean(values[2]))


def _clean(value: float) -> float:
    return round(float(value), 12) + 0.0


def boxes_overlap(
    centers_a: np.ndarray,
    rotations_a: np.ndarray,
    halves_a: np.ndarray,
    centers_b: np.ndarray,
    rotations_b: np.ndarray,
    halves_b: np.ndarray,
    tolerance_m: float = OVERLAP_TOLERANCE_M,
) -> np.ndarray:
    """Which pairs of oriented boxes interpenetrate deeper than ``tolerance_m``.

    Box ``i`` of set a (centre (n,3), rotation (n,3,3) whose columns are its axes, half extents
    (n,3)) is tested against box ``i`` of set b: separating-axis test over the 15 candidate
    axes of each pair (3 face normals each, 9 edge cross products), vectorized over the pairs.
    Returns a boolean array (n,).
    """
    if centers_a.shape[0] == 0:
        return np.zeros(0, dtype=bool)
    a = np.transpose(rotations_a, (0, 2, 1))  # rows are box a's axes
    b = np.transpose(rotations_b, (0, 2, 1))
    u, v = a[:, :, None, :], b[:, None, :, :]
    cross = np.stack(
        (
            u[..., 1] * v[..., 2] - u[..., 2] * v[..., 1],
            u[..., 2] * v[..., 0] - u[..., 0] * v[..., 2],
            u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0],
        ),
        axis=-1,
    ).reshape(-1, 9, 3)
    axes = np.concatenate((a, b, cross), axis=1)  # (n, 15, 3), not normalized
    norms = np.sqrt(np.einsum("nkl,nkl->nk", axes, axes))
    offset = centers_b - centers_a
    distance = np.abs(np.einsum("nkl,nl->nk", axes, offset))
    radius_a = np.einsum("nki,ni->nk", np.abs(np.einsum("nkl,nil->nki", axes, a)), halves_a)
    radius_b = np.einsum("nki,ni->nk", np.abs(np.einsum("nkl,nil->nki", axes, b)), halves_b)
    separated = (norms > 1e-9) & (distance - radius_a - radius_b > -tolerance_m * norms)
    return ~np.any(separated, axis=1)



def overlapping_module_pairs(
    plan: BodyPlan, tolerance_m: float = OVERLAP_TOLERANCE_M
) -> list[tuple[int, int]]:
    """Pairs of distinct modules of ``plan`` whose solids interpenetrate deeper than
    ``tolerance_m`` at the development pose (touching faces allowed), sorted."""
    shapes = plan.shapes()
    if len(shapes) < 2:
        return []
    centers = np.array([s.position_m for s in shapes])
    rotations = np.array([quat_to_matrix(s.orientation_xyzw) for s in shapes])
    halves = np.array([shape_half_extents(s) for s in shapes])
    owners = np.array([s.module_index for s in shapes])
    i, j = np.triu_indices(len(owners), k=1)
    aabb = np.einsum("kij,kj->ki", np.abs(rotations), halves)
    near = np.all(np.abs(centers[i] - centers[j]) < aabb[i] + aabb[j], axis=1)
    keep = (owners[i] != owners[j]) & near
    i, j = i[keep], j[keep]
    hit = boxes_overlap(centers[i], rotations[i], halves[i], centers[j], rotations[j], halves[j],
                        tolerance_m=tolerance_m)
    return sorted({(int(owners[a]), int(owners[b])) for a, b in zip(i[hit], j[hit], strict=True)})

__all__ = [
    "OVERLAP_TOLERANCE_M",
    "boxes_overlap",
    "frame_from_normal_tangent",
    "matrices_to_quats",
    "matrix_to_quat",
    "overlapping_module_pairs",
    "rotation_about_x",
    "vec3",
]
