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

import numpy as np

from bodies.catalog import get_catalog
from bodies.cppn_growth import grow_tree
from bodies.geometry import vec3
from bodies.inertia import Solids, link_masses
from bodies.placement import (
    DEFAULT_DEVELOP_LIMITS,
    DevelopLimits,
    PlacedFrame,
    PlacedSolids,
    PlanBuilder,
    child_pose,
    compile_module,
)
from bodies.plan import BodyPlan, Link, Shape
from bodies.rotations import matrices_to_quats
from genome.body import BodyGenome, ModuleGene, count_modules, validate_body
from genome.cppn_body import CppnBodyGenome
from genome.families import get_family


def develop(
    genome: BodyGenome | CppnBodyGenome, limits: DevelopLimits = DEFAULT_DEVELOP_LIMITS
) -> BodyPlan:
    """The body plan of ``genome`` (see the module docstring). Pure and deterministic.

    A CPPN body genome first grows the module tree it expresses (:func:`bodies.cppn_growth.
    grow_tree`, within ``limits`` and the genome's own limits), which then develops like any tree.
    Raises GenomeError for a malformed genome, BodyError if the family has no catalog.
    """
    if isinstance(genome, CppnBodyGenome):
        genome = grow_tree(genome, limits)
    validate_body(genome)
    get_catalog(genome.family)  # BodyError before any work if the family has no catalog
    builder = PlanBuilder(family=get_family(genome.family), limits=limits)
    compiled = compile_module(genome.family, genome.root.module_type, genome.root.params)
    rotation, position = np.eye(3), np.zeros(3)
    world = builder.posed(compiled, rotation, position)
    root = builder.place(genome.root, 0, compiled, world, rotation, position, None, 0)
    _develop_children(builder, genome.root, root, gene_id=1)
    return _finish(builder, genome.family)


def _develop_children(
    builder: PlanBuilder, gene: ModuleGene, placed: PlacedFrame, gene_id: int
) -> int:
    """Place the children of ``gene`` depth-first; returns the next free gene id."""
    for child in gene.children:
        compiled = compile_module(builder.family.name, child.module_type, child.params)
        rotation, position = child_pose(
            builder.family, placed, child.slot, child.module_type, child.rotation
        )
        world = builder.posed(compiled, rotation, position)
        if builder.breaks_limits(compiled, len(placed.path) + 1) or not builder.fits(world):
            size = count_modules(child)
            builder.pruned += size
            gene_id += size
            continue
        link = placed.part_links[placed.compiled.slot_frames[child.slot][2]]
        child_placed = builder.place(
            child, gene_id, compiled, world, rotation, position, placed, link
        )
        gene_id = _develop_children(builder, child, child_placed, gene_id + 1)
    return gene_id


def _finish(builder: PlanBuilder, family: str) -> BodyPlan:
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
    boxes: PlacedSolids, n_links: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(centres of mass (L, 3), masses (L,), principal moments (L, 3), principal axes (L, 4))."""
    n = boxes.count
    solids = Solids(links=boxes.links[:n], masses_kg=boxes.masses[:n],
                    centers_m=boxes.centers[:n], rotations=boxes.rotations[:n],
                    moments_kg_m2=boxes.inertias[:n])
    result = link_masses(solids, n_links)
    return result.coms_m, result.masses_kg, result.moments_kg_m2, result.axes_xyzw


def _link_shapes(boxes: PlacedSolids, n_links: int) -> list[list[Shape]]:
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



__all__ = ["DEFAULT_DEVELOP_LIMITS", "DevelopLimits", "develop"]
