"""BodyPlan: what development makes of a body genome, and what the simulator builds.

Everything is expressed in one world frame at the *development pose*: the core at the origin,
unrotated, joints at angle zero. Lengths in metres, masses in kilograms, angles in radians,
quaternions as (x, y, z, w) like PyBullet.

A plan has three layers:

* ``modules``: one entry per developed module (for counting, overlap checks and reports);
* ``links``: the rigid bodies the simulator builds. Modules rigidly attached to each other fuse
  into one link; an active joint splits a module (e.g. a hinge) into two links. Link 0 is the
  base (the link holding the core module). Every other link has exactly one parent joint.
* ``joints``: one per non-base link, in link order (``joints[i]`` connects ``links[i + 1]`` to its
  parent). ``active`` joints are actuated servos or motors; the brain drives the active joints in
  the order of :attr:`BodyPlan.active_joints`, which is stable and documented: it is the order in
  which development placed them (depth-first, slot order).

``constraints`` close kinematic loops (LocoKit linkages): each pins a point of one link to a point
of another (a ball joint / JOINT_POINT2POINT in PyBullet).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from bodies.rotations import quat_to_matrix

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]

IDENTITY_QUAT: Quat = (0.0, 0.0, 0.0, 1.0)

ShapeKind = Literal["box", "cylinder", "sphere"]
JointKind = Literal["revolute", "continuous", "fixed"]


@dataclass(frozen=True, kw_only=True)
class Shape:
    """One primitive solid, placed in the world frame at the development pose.

    ``size_m`` is the full extent for a box (x, y, z in the shape's own frame); for a cylinder
    (radius, length, 0) with its axis along the shape's local z; for a sphere (radius, 0, 0).
    """

    kind: ShapeKind
    size_m: Vec3
    position_m: Vec3
    orientation_xyzw: Quat = IDENTITY_QUAT
    mass_kg: float
    module_index: int
    rgba: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)


@dataclass(frozen=True, kw_only=True)
class PlacedModule:
    """One developed module: its type, where it hangs in the tree, and its pose."""

    index: int
    family: str
    module_type: str
    parent: int | None
    parent_slot: int | None
    rotation: int
    position_m: Vec3
    orientation_xyzw: Quat
    mass_kg: float
    gene_id: int
    """Index of the gene this module came from in the genome's depth-first order."""


@dataclass(frozen=True, kw_only=True)
class Link:
    """A rigid body: the shapes it is made of and its mass properties.

    ``com_m`` is the centre of mass in the world frame; ``inertia_diag_kg_m2`` the principal
    moments about it, with principal axes given by ``inertia_orientation_xyzw`` (world frame).
    """

    index: int
    name: str
    shapes: tuple[Shape, ...]
    mass_kg: float
    com_m: Vec3
    inertia_diag_kg_m2: Vec3
    inertia_orientation_xyzw: Quat = IDENTITY_QUAT


@dataclass(frozen=True, kw_only=True)
class Joint:
    """The joint between ``parent_link`` and ``child_link``, located at ``position_m`` (world).

    ``axis`` is a unit vector in the world frame at the development pose. Position limits are
    ignored for ``continuous`` joints. ``max_torque_nm`` and ``max_speed_rad_s`` are the servo's.
    """

    index: int
    name: str
    kind: JointKind
    parent_link: int
    child_link: int
    position_m: Vec3
    axis: Vec3
    lower_rad: float
    upper_rad: float
    max_torque_nm: float
    max_speed_rad_s: float
    module_index: int
    active: bool = True


@dataclass(frozen=True, kw_only=True)
class LoopConstraint:
    """Pins ``point_m`` (world, development pose) of ``link_a`` to the same point of ``link_b``."""

    name: str
    link_a: int
    link_b: int
    point_m: Vec3
    max_force_n: float = 1000.0


@dataclass(frozen=True, kw_only=True)
class BodyPlan:
    """A developed body: modules, rigid links, joints and loop constraints (see module doc)."""

    family: str
    modules: tuple[PlacedModule, ...]
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    constraints: tuple[LoopConstraint, ...] = ()
    name: str = ""
    pruned_genes: int = 0
    """How many genes development dropped (overlap or a limit)."""

    def __post_init__(self) -> None:
        if not self.links:
            raise ValueError("a BodyPlan needs at least one link (the base)")
        if len(self.joints) != len(self.links) - 1:
            raise ValueError(
                f"a BodyPlan needs one joint per non-base link: {len(self.links)} links, "
                f"{len(self.joints)} joints"
            )

    @property
    def active_joints(self) -> tuple[Joint, ...]:
        """The actuated joints, in the stable order the brain drives them."""
        return tuple(j for j in self.joints if j.active)

    @property
    def mass_kg(self) -> float:
        return float(sum(link.mass_kg for link in self.links))

    def shapes(self) -> tuple[Shape, ...]:
        return tuple(s for link in self.links for s in link.shapes)

    def bbox_m(self) -> tuple[Vec3, Vec3]:
        """Axis-aligned bounding box (min corner, max corner) of all shapes, world frame."""
        corners = np.concatenate([shape_corners(s) for s in self.shapes()])
        low, high = corners.min(axis=0), corners.max(axis=0)
        return (tuple(float(v) for v in low), tuple(float(v) for v in high))  # type: ignore[return-value]

    def joint_xy_m(self) -> np.ndarray:
        """Top-down (x, y) position of every active joint, shape (n_active, 2)."""
        return np.array([j.position_m[:2] for j in self.active_joints], dtype=float).reshape(-1, 2)


def shape_half_extents(shape: Shape) -> np.ndarray:
    """Half extents of the shape's bounding box in its own frame."""
    a, b, _ = shape.size_m
    if shape.kind == "box":
        return np.asarray(shape.size_m, dtype=float) / 2.0
    if shape.kind == "cylinder":
        return np.array([a, a, b / 2.0])
    return np.array([a, a, a])


def shape_corners(shape: Shape) -> np.ndarray:
    """The 8 corners of the shape's oriented bounding box in the world frame, shape (8, 3)."""
    half = shape_half_extents(shape)
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    rot = quat_to_matrix(shape.orientation_xyzw)
    return (signs * half) @ rot.T + np.asarray(shape.position_m)


__all__ = [
    "IDENTITY_QUAT",
    "BodyPlan",
    "Joint",
    "JointKind",
    "Link",
    "LoopConstraint",
    "PlacedModule",
    "Quat",
    "Shape",
    "ShapeKind",
    "Vec3",
    "shape_corners",
]
