"""Mass, centre of mass and inertia of rigid links made of primitive solids (box, cylinder, sphere).

Each solid's inertia tensor about its centre (:func:`solid_moments`, in its own frame) is turned
into the world frame (``R I R^T``) and moved to its link's centre of mass by the parallel-axis
theorem, ``m (|d|^2 E - d d^T)``; the sums per link are diagonalized into principal moments and
axes (:func:`principal_inertias`; a tensor that is already diagonal keeps its axes). Lengths in
metres, masses in kilograms, moments in kg m^2.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from bodies.plan import Link, Quat, Shape, ShapeKind, Vec3
from bodies.rotations import matrices_to_quats, quat_to_matrix


def box_inertia(size_m: np.ndarray, mass_kg: float) -> np.ndarray:
    """Inertia tensor (3, 3) of a solid box of edges ``size_m`` about its centre, own frame."""
    a, b, c = size_m
    return mass_kg / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


def cylinder_inertia(radius_m: float, length_m: float, mass_kg: float) -> np.ndarray:
    """Inertia tensor (3, 3) of a solid cylinder (axis along its z) about its centre."""
    side = mass_kg * (3.0 * radius_m**2 + length_m**2) / 12.0
    return np.diag([side, side, 0.5 * mass_kg * radius_m**2])


def sphere_inertia(radius_m: float, mass_kg: float) -> np.ndarray:
    """Inertia tensor (3, 3) of a solid sphere about its centre."""
    return np.eye(3) * 0.4 * mass_kg * radius_m**2


def solid_moments(kind: ShapeKind, size_m: Vec3, mass_kg: float) -> np.ndarray:
    """Principal moments (3,) of a solid about its centre, in its own frame.

    ``size_m`` as in :class:`bodies.plan.Shape`: box edges; cylinder (radius, length, -);
    sphere (radius, -, -).
    """
    a, b, _ = size_m
    if kind == "box":
        tensor = box_inertia(np.asarray(size_m, dtype=float), mass_kg)
    elif kind == "cylinder":
        tensor = cylinder_inertia(a, b, mass_kg)
    else:
        tensor = sphere_inertia(a, mass_kg)
    return np.diag(tensor).copy()


def principal_inertias(tensors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Principal moments (n, 3) and principal-axis orientations (n, 4; x, y, z, w) of inertia
    tensors (n, 3, 3). Tensors that are already diagonal keep their axes (identity)."""
    sym = 0.5 * (tensors + np.transpose(tensors, (0, 2, 1)))
    moments, axes = np.linalg.eigh(sym)
    flip = np.linalg.det(axes) < 0.0
    axes[flip, :, 2] *= -1.0
    quats = matrices_to_quats(axes)
    off = np.abs(sym[:, 0, 1]) + np.abs(sym[:, 0, 2]) + np.abs(sym[:, 1, 2])
    diagonal = off <= 1e-12 * np.trace(sym, axis1=1, axis2=2)
    moments[diagonal] = np.diagonal(sym, axis1=1, axis2=2)[diagonal]
    quats[diagonal] = (0.0, 0.0, 0.0, 1.0)
    return np.maximum(moments, 0.0), quats


@dataclass(frozen=True, kw_only=True)
class Solids:
    """Solids of several links as arrays (world frame): ``links[k]`` is solid k's link index."""

    links: np.ndarray
    masses_kg: np.ndarray
    centers_m: np.ndarray
    rotations: np.ndarray
    """(k, 3, 3) rotations of the solids' own frames."""
    moments_kg_m2: np.ndarray
    """(k, 3) principal moments of each solid about its centre, in its own frame."""


@dataclass(frozen=True, kw_only=True)
class LinkMasses:
    """Per link: mass (L,), centre of mass (L, 3), principal moments (L, 3) and axes (L, 4)."""

    masses_kg: np.ndarray
    coms_m: np.ndarray
    moments_kg_m2: np.ndarray
    axes_xyzw: np.ndarray


def link_masses(solids: Solids, n_links: int) -> LinkMasses:
    """Mass, centre of mass and principal inertia of every link (see the module docstring)."""
    links, masses, centers = solids.links, solids.masses_kg, solids.centers_m
    link_mass = np.bincount(links, weights=masses, minlength=n_links)
    weighted = np.stack([np.bincount(links, weights=masses * centers[:, k], minlength=n_links)
                         for k in range(3)], axis=1)
    com = weighted / link_mass[:, None]
    offsets = centers - com[links]
    squared = np.einsum("kl,kl->k", offsets, offsets)
    rotations = solids.rotations
    own = np.einsum("nij,nj,nkj->nik", rotations, solids.moments_kg_m2, rotations)
    per_solid = own + masses[:, None, None] * (
        squared[:, None, None] * np.eye(3) - offsets[:, :, None] * offsets[:, None, :]
    )
    tensors = np.zeros((n_links, 3, 3))
    np.add.at(tensors, links, per_solid)
    moments, axes = principal_inertias(tensors)
    return LinkMasses(masses_kg=link_mass, coms_m=com, moments_kg_m2=moments, axes_xyzw=axes)


@dataclass(frozen=True, kw_only=True)
class LinkInertia:
    """One link's mass (kg), centre of mass (m), principal moments (kg m^2) and their axes."""

    mass_kg: float
    com_m: Vec3
    moments_kg_m2: Vec3
    axes_xyzw: Quat


def shapes_inertia(shapes: Sequence[Shape]) -> LinkInertia:
    """The mass properties of one link made of plan ``shapes`` (world frame)."""
    solids = Solids(
        links=np.zeros(len(shapes), dtype=np.int64),
        masses_kg=np.array([s.mass_kg for s in shapes], dtype=float),
        centers_m=np.array([s.position_m for s in shapes], dtype=float).reshape(-1, 3),
        rotations=np.array([quat_to_matrix(s.orientation_xyzw) for s in shapes]).reshape(-1, 3, 3),
        moments_kg_m2=np.array([solid_moments(s.kind, s.size_m, s.mass_kg) for s in shapes])
        .reshape(-1, 3),
    )
    result = link_masses(solids, 1)
    return LinkInertia(
        mass_kg=float(result.masses_kg[0]),
        com_m=tuple(float(v) for v in result.coms_m[0]),  # type: ignore[arg-type]
        moments_kg_m2=tuple(float(v) for v in result.moments_kg_m2[0]),  # type: ignore[arg-type]
        axes_xyzw=tuple(float(v) for v in result.axes_xyzw[0]),  # type: ignore[arg-type]
    )


def link_of_shapes(index: int, name: str, shapes: Sequence[Shape]) -> Link:
    """A rigid link made of ``shapes``, with their mass, centre of mass and inertia."""
    inertia = shapes_inertia(shapes)
    return Link(index=index, name=name, shapes=tuple(shapes), mass_kg=inertia.mass_kg,
                com_m=inertia.com_m, inertia_diag_kg_m2=inertia.moments_kg_m2,
                inertia_orientation_xyzw=inertia.axes_xyzw)


__all__ = [
    "LinkInertia",
    "LinkMasses",
    "Solids",
    "box_inertia",
    "cylinder_inertia",
    "link_masses",
    "link_of_shapes",
    "principal_inertias",
    "shapes_inertia",
    "solid_moments",
    "sphere_inertia",
]
