"""Development: body genome -> :class:`~bodies.plan.BodyPlan` (pure, deterministic).

The genome tree is walked depth-first, children in slot order (the genome's depth-first order).
Each module is placed at its parent's slot: its frame's ``+x`` is the slot's outward normal, its
``+z`` the slot's tangent turned by the gene's rotation angle about that normal (see
:mod:`bodies.catalog.base`). A module, with its whole subtree, is dropped (counted in
``BodyPlan.pruned_genes``) when

* it would interpenetrate a module already placed (oriented-box separating-axis test on the
  modules' solids, touching faces allowed, see :data:`bodies.geometry.OVERLAP_TOLERANCE_M`), or
* it would break a :class:`DevelopLimits` limit (modules, depth, active joints),

as RoboGen and Revolve2 do. Rigidly attached modules fuse into one link; a module's joint
splits it: its part 0 stays in the parent's link, its part 1 starts a new link, connected by a
:class:`~bodies.plan.Joint` named after the module's slot path (``"0.2.1"``; ``"root"`` for a
joint in the root module). Links and joints are numbered in placement order, so the active
joints come in the stable depth-first, slot order. Each link's mass is the sum of its solids',
its centre of mass their mass-weighted mean, its inertia the sum of the solids' inertia tensors
moved to that centre (parallel-axis theorem), diagonalized into principal moments and axes
(:mod:`bodies.inertia`).

``PlacedModule.position_m`` / ``orientation_xyzw`` are the module frame's pose: for a child the
point where it attaches to its parent, for the root the world origin.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from bodies.catalog import get_catalog
from bodies.catalog.base import ModuleGeometry, PartShape
from bodies.geometry import (
    OVERLAP_TOLERANCE_M,
    boxes_overlap,
    frame_from_normal_tangent,
    matrices_to_quats,
    matrix_to_quat,
    rotation_about_x,
    vec3,
)
from bodies.inertia import Solids, link_masses, solid_moments
from bodies.plan import (
    BodyPlan,
    Joint,
    Link,
    PlacedModule,
    Shape,
    quat_to_matrix,
    shape_half_extents,
)
from genome.body import BodyGenome, ModuleGene, count_modules, path_name, validate_body
from genome.families import Family, get_family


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
class _Compiled:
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
class _Placed:
    index: int
    rotation: np.ndarray
    position: np.ndarray
    compiled: _Compiled
    part_links: tuple[int, int]
    path: tuple[int, ...]


@dataclass
class _World:
    """A candidate module's solids in the world frame."""

    centers: np.ndarray
    rotations: np.ndarray
    halves: np.ndarray
    aabb: np.ndarray


class _Boxes:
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

    def add(self, world: _World, compiled: _Compiled, links: np.ndarray, module: int) -> None:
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
class _Builder:
    family: Family
    limits: DevelopLimits
    modules: list[PlacedModule] = field(default_factory=list)
    joints: list[Joint] = field(default_factory=list)
    boxes: _Boxes = field(default_factory=_Boxes)
    link_count: int = 1
    pruned: int = 0
    active: int = 0

    def posed(self, compiled: _Compiled, rotation: np.ndarray, position: np.ndarray) -> _World:
        world_rotations = rotation @ compiled.rotations
        return _World(
            centers=compiled.centers @ rotation.T + position,
            rotations=world_rotations,
            halves=compiled.halves,
            aabb=np.einsum("kij,kj->ki", np.abs(world_rotations), compiled.halves),
        )

    def fits(self, world: _World) -> bool:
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
        compiled: _Compiled,
        world: _World,
        rotation: np.ndarray,
        position: np.ndarray,
        parent: _Placed | None,
        link: int,
    ) -> _Placed:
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
        return _Placed(index=index, rotation=rotation, position=position, compiled=compiled,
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

    def breaks_limits(self, compiled: _Compiled, depth: int) -> bool:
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
def _compile(family: str, module_type: str, params: tuple[float, ...]) -> _Compiled:
    """A module type's geometry as arrays (memoized: registered catalogs are constant)."""
    geometry = get_catalog(family).geometry(module_type, params)
    shapes = geometry.shapes
    return _Compiled(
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


def develop(genome: BodyGenome, limits: DevelopLimits = DEFAULT_DEVELOP_LIMITS) -> BodyPlan:
    """The body plan of ``genome`` (see the module docstring). Pure and deterministic.

    Raises GenomeError for a malformed genome, BodyError if the family has no catalog.
    """
    validate_body(genome)
    get_catalog(genome.family)  # BodyError before any work if the family has no catalog
    builder = _Builder(family=get_family(genome.family), limits=limits)
    compiled = _compile(genome.family, genome.root.module_type, genome.root.params)
    rotation, position = np.eye(3), np.zeros(3)
    world = builder.posed(compiled, rotation, position)
    root = builder.place(genome.root, 0, compiled, world, rotation, position, None, 0)
    _develop_children(builder, genome.root, root, gene_id=1)
    return _finish(builder, genome.family)


def _develop_children(builder: _Builder, gene: ModuleGene, placed: _Placed, gene_id: int) -> int:
    """Place the children of ``gene`` depth-first; returns the next free gene id."""
    for child in gene.children:
        compiled = _compile(builder.family.name, child.module_type, child.params)
        slot_rotation, slot_position, slot_part = placed.compiled.slot_frames[child.slot]
        angle = builder.family.kind(child.module_type).rotation_angles_rad[child.rotation]
        rotation = placed.rotation @ slot_rotation @ rotation_about_x(angle)
        position = placed.rotation @ slot_position + placed.position
        world = builder.posed(compiled, rotation, position)
        if builder.breaks_limits(compiled, len(placed.path) + 1) or not builder.fits(world):
            size = count_modules(child)
            builder.pruned += size
            gene_id += size
            continue
        link = placed.part_links[slot_part]
        child_placed = builder.place(
            child, gene_id, compiled, world, rotation, position, placed, link
        )
        gene_id = _develop_children(builder, child, child_placed, gene_id + 1)
    return gene_id


def _finish(builder: _Builder, family: str) -> BodyPlan:
    """Shapes, module orientations and link mass properties, computed in one batch."""
    boxes, n_links = builder.boxes, builder.link_count
    com, masses, moments, axes_quats = _link_mass_properties(boxes, n_links)
    link_shapes = _link_shapes(boxes, n_links)
    links = tuple(
        Link(
            index=i,
            name="base" if i == 0 else f"link_{builder.joints[i - 1].name}",
            shapes=tuple(link_shapes[i]),
            mass_kg=float(masses[i]),
            com_m=vec3(com[i]),
            inertia_diag_kg_m2=vec3(moments[i]),
            inertia_orientation_xyzw=tuple(axes_quats[i]),  # type: ignore[arg-type]
        )
        for i in range(n_links)
    )
    return BodyPlan(
        family=family,
        modules=tuple(builder.modules),
        links=links,
        joints=tuple(builder.joints),
        pruned_genes=builder.pruned,
    )


def _link_mass_properties(
    boxes: _Boxes, n_links: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(centres of mass (L, 3), masses (L,), principal moments (L, 3), principal axes (L, 4))."""
    n = boxes.count
    solids = Solids(links=boxes.links[:n], masses_kg=boxes.masses[:n],
                    centers_m=boxes.centers[:n], rotations=boxes.rotations[:n],
                    moments_kg_m2=boxes.inertias[:n])
    result = link_masses(solids, n_links)
    return result.coms_m, result.masses_kg, result.moments_kg_m2, result.axes_xyzw


def _link_shapes(boxes: _Boxes, n_links: int) -> list[list[Shape]]:
    """The placed solids as plan Shapes (world frame), grouped by link."""
    n = boxes.count
    shape_quats = matrices_to_quats(boxes.rotations[:n]).tolist()
    shape_centers = (np.round(boxes.centers[:n], 12) + 0.0).tolist()
    link_shapes: list[list[Shape]] = [[] for _ in range(n_links)]
    for k, part in enumerate(boxes.parts):
        link_shapes[int(boxes.links[k])].append(
            Shape(
                kind=part.kind,
                size_m=part.size_m,
                position_m=tuple(shape_centers[k]),
                orientation_xyzw=tuple(shape_quats[k]),
                mass_kg=part.mass_kg,
                module_index=int(boxes.modules[k]),
                rgba=part.rgba,
            )
        )
    return link_shapes


def _half_extents(part: PartShape) -> np.ndarray:
    probe = Shape(kind=part.kind, size_m=part.size_m, position_m=(0.0, 0.0, 0.0), mass_kg=0.0,
                  module_index=0)
    return shape_half_extents(probe)


__all__ = ["DEFAULT_DEVELOP_LIMITS", "DevelopLimits", "develop"]
