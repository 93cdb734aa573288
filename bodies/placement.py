"""Placing modules: a module type's compiled geometry, its pose at a parent's slot, and the
builder that keeps the solids placed so far for the overlap test.

Shared by tree development (:mod:`bodies.develop`) and CPPN growth (:mod:`bodies.cppn_growth`), so
both place modules and test overlaps with the same code. Lengths in m, rotations as 3x3 matrices
(module frame -> world frame).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from bodies.catalog import get_catalog
from bodies.catalog.base import ModuleGeometry, PartShape
from bodies.geometry import OVERLAP_TOLERANCE_M, boxes_overlap, vec3
from bodies.inertia import solid_moments
from bodies.plan import (
    Joint,
    PlacedModule,
    Shape,
    shape_half_extents,
)
from bodies.rotations import (
    frame_from_normal_tangent,
    matrix_to_quat,
    quat_to_matrix,
    rotation_about_x,
)
from genome.body import ModuleGene, path_name
from genome.families import Family


@dataclass(frozen=True, kw_only=True)
class DevelopLimits:
    """Limits development enforces by dropping subtrees.

    ``max_modules``: modules placed in all; ``max_depth``: tree depth below the root;
    ``max_active_joints``: actuated joints (``None``: no limit).
    """

    max_modules: int = 40
    max_depth: int = 20
    max_active_joints: int | None = None


DEFAULT_DEVELOP_LIMITS = DevelopLimits()


@dataclass(frozen=True)
class CompiledModule:
    """A module type's geometry as arrays in the module frame."""

    geometry: ModuleGeometry
    centers: np.ndarray
    rotations: np.ndarray
    halves: np.ndarray
    masses: np.ndarray
    inertias: np.ndarray
    """Principal moments of each solid about its centre, in the solid's own frame (k, 3)."""
    parts: np.ndarray
    slot_frames: dict[int, tuple[np.ndarray, np.ndarray, int]]
    """slot -> (rotation of the slot frame, position, part), module frame."""


@dataclass
class PlacedFrame:
    index: int
    rotation: np.ndarray
    position: np.ndarray
    compiled: CompiledModule
    part_links: tuple[int, int]
    path: tuple[int, ...]


@dataclass
class PosedSolids:
    """A candidate module's solids in the world frame."""

    centers: np.ndarray
    rotations: np.ndarray
    halves: np.ndarray
    aabb: np.ndarray


class PlacedSolids:
    """The solids placed so far, as growing arrays (world frame)."""

    def __init__(self, capacity: int = 64) -> None:
        self.count = 0
        self.centers = np.zeros((capacity, 3))
        self.rotations = np.zeros((capacity, 3, 3))
        self.halves = np.zeros((capacity, 3))
        self.aabb = np.zeros((capacity, 3))
        self.inertias = np.zeros((capacity, 3))
        self.masses = np.zeros(capacity)
        self.links = np.zeros(capacity, dtype=np.int64)
        self.modules = np.zeros(capacity, dtype=np.int64)
        self.parts: list[PartShape] = []

    def add(
        self, world: PosedSolids, compiled: CompiledModule, links: np.ndarray, module: int
    ) -> None:
        n = len(world.centers)
        if self.count + n > len(self.masses):
            self._grow(2 * (self.count + n))
        s = slice(self.count, self.count + n)
        self.centers[s] = world.centers
        self.rotations[s] = world.rotations
        self.halves[s] = compiled.halves
        self.aabb[s] = world.aabb
        self.inertias[s] = compiled.inertias
        self.masses[s] = compiled.masses
        self.links[s] = links
        self.modules[s] = module
        self.parts.extend(compiled.geometry.shapes)
        self.count += n

    def _grow(self, capacity: int) -> None:
        for name in ("centers", "rotations", "halves", "aabb", "inertias", "masses", "links",
                     "modules"):
            old = getattr(self, name)
            new = np.zeros((capacity, *old.shape[1:]), dtype=old.dtype)
            new[: self.count] = old[: self.count]
            setattr(self, name, new)


@dataclass
class PlanBuilder:
    family: Family
    limits: DevelopLimits
    modules: list[PlacedModule] = field(default_factory=list)
    joints: list[Joint] = field(default_factory=list)
    boxes: PlacedSolids = field(default_factory=PlacedSolids)
    link_count: int = 1
    pruned: int = 0
    active: int = 0

    def posed(
        self, compiled: CompiledModule, rotation: np.ndarray, position: np.ndarray
    ) -> PosedSolids:
        world_rotations = rotation @ compiled.rotations
        return PosedSolids(
            centers=compiled.centers @ rotation.T + position,
            rotations=world_rotations,
            halves=compiled.halves,
            aabb=np.einsum("kij,kj->ki", np.abs(world_rotations), compiled.halves),
        )

    def fits(self, world: PosedSolids) -> bool:
        """True if the solids interpenetrate none placed so far.

        Broad phase: world axis-aligned boxes (exact for axis-aligned solids); narrow phase: the
        separating-axis test on the pairs that survive.
        """
        n, boxes = self.boxes.count, self.boxes
        gaps = np.abs(world.centers[:, None, :] - boxes.centers[None, :n, :])
        reach = world.aabb[:, None, :] + boxes.aabb[None, :n, :] - OVERLAP_TOLERANCE_M
        new, old = np.nonzero(np.all(gaps < reach, axis=2))
        if new.size == 0:
            return True
        hit = boxes_overlap(
            world.centers[new],
            world.rotations[new],
            world.halves[new],
            boxes.centers[old],
            boxes.rotations[old],
            boxes.halves[old],
        )
        return not bool(hit.any())

    def place(
        self,
        gene: ModuleGene,
        gene_id: int,
        compiled: CompiledModule,
        world: PosedSolids,
        rotation: np.ndarray,
        position: np.ndarray,
        parent: PlacedFrame | None,
        link: int,
    ) -> PlacedFrame:
        geometry = compiled.geometry
        index = len(self.modules)
        path = () if parent is None else (*parent.path, gene.slot)
        self.modules.append(
            PlacedModule(
                index=index,
                family=self.family.name,
                module_type=gene.module_type,
                parent=None if parent is None else parent.index,
                parent_slot=None if parent is None else gene.slot,
                rotation=gene.rotation,
                position_m=vec3(position),
                orientation_xyzw=matrix_to_quat(rotation),
                mass_kg=geometry.mass_kg,
                gene_id=gene_id,
            )
        )
        moving_link = link
        if geometry.joint is not None:
            moving_link = self._add_joint(geometry, rotation, position, link, index, path)
        part_links = (link, moving_link)
        self.boxes.add(world, compiled, np.where(compiled.parts == 0, link, moving_link), index)
        return PlacedFrame(index=index, rotation=rotation, position=position, compiled=compiled,
                       part_links=part_links, path=path)

    def _add_joint(
        self,
        geometry: ModuleGeometry,
        rotation: np.ndarray,
        position: np.ndarray,
        parent_link: int,
        module_index: int,
        path: tuple[int, ...],
    ) -> int:
        spec = geometry.joint
        assert spec is not None
        child_link = self.link_count
        self.link_count += 1
        self.joints.append(
            Joint(
                index=len(self.joints),
                name=path_name(path),
                kind=spec.kind,
                parent_link=parent_link,
                child_link=child_link,
                position_m=vec3(rotation @ np.asarray(spec.position_m) + position),
                axis=vec3(rotation @ np.asarray(spec.axis, dtype=float)),
                lower_rad=spec.lower_rad,
                upper_rad=spec.upper_rad,
                max_torque_nm=spec.max_torque_nm,
                max_speed_rad_s=spec.max_speed_rad_s,
                module_index=module_index,
                active=spec.active,
            )
        )
        self.active += int(spec.active)
        return child_link

    def breaks_limits(self, compiled: CompiledModule, depth: int) -> bool:
        limits = self.limits
        if len(self.modules) >= limits.max_modules or depth > limits.max_depth:
            return True
        joint = compiled.geometry.joint
        return (
            limits.max_active_joints is not None
            and joint is not None
            and joint.active
            and self.active >= limits.max_active_joints
        )


@functools.lru_cache(maxsize=1024)
def compile_module(family: str, module_type: str, params: tuple[float, ...]) -> CompiledModule:
    """A module type's geometry as arrays (memoized: registered catalogs are constant)."""
    geometry = get_catalog(family).geometry(module_type, params)
    shapes = geometry.shapes
    return CompiledModule(
        geometry=geometry,
        centers=np.array([s.center_m for s in shapes], dtype=float).reshape(-1, 3),
        rotations=np.array([quat_to_matrix(s.orientation_xyzw) for s in shapes]).reshape(-1, 3, 3),
        halves=np.array([_half_extents(s) for s in shapes]).reshape(-1, 3),
        masses=np.array([s.mass_kg for s in shapes], dtype=float),
        inertias=np.array([solid_moments(s.kind, s.size_m, s.mass_kg) for s in shapes])
        .reshape(-1, 3),
        parts=np.array([s.part for s in shapes], dtype=np.int64),
        slot_frames={
            slot: (
                frame_from_normal_tangent(frame.normal, frame.tangent),
                np.asarray(frame.position_m, dtype=float),
                frame.part,
            )
            for slot, frame in geometry.slots.items()
        },
    )


def child_pose(
    family: Family, parent: PlacedFrame, slot: int, module_type: str, rotation: int
) -> tuple[np.ndarray, np.ndarray]:
    """World (rotation matrix, position in m) of a ``module_type`` child at ``parent``'s ``slot``,
    turned by the family's ``rotation``-th angle about the slot normal."""
    slot_rotation, slot_position, _ = parent.compiled.slot_frames[slot]
    angle = family.kind(module_type).rotation_angles_rad[rotation]
    return (
        parent.rotation @ slot_rotation @ rotation_about_x(angle),
        parent.rotation @ slot_position + parent.position,
    )


def _half_extents(part: PartShape) -> np.ndarray:
    probe = Shape(kind=part.kind, size_m=part.size_m, position_m=(0.0, 0.0, 0.0), mass_kg=0.0,
                  module_index=0)
    return shape_half_extents(probe)



__all__ = [
    "DEFAULT_DEVELOP_LIMITS",
    "CompiledModule",
    "DevelopLimits",
    "PlacedFrame",
    "PlacedSolids",
    "PlanBuilder",
    "PosedSolids",
    "child_pose",
    "compile_module",
]
