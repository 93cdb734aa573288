"""Geometry for development: oriented-box overlap of a plan's solids, clean coordinates.

Rotations and quaternions are :mod:`bodies.rotations`'.

All arrays are float64 numpy; lengths in metres, masses in kilograms.
"""

from __future__ import annotations

import numpy as np

from bodies.plan import BodyPlan, Vec3, shape_half_extents
from bodies.rotations import quat_to_matrix

OVERLAP_TOLERANCE_M = 1e-6
"""Boxes count as overlapping only if they interpenetrate deeper than this (touching faces are
fine)."""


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
    "overlapping_module_pairs",
    "vec3",
]
