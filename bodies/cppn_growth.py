"""CPPN growth: a :class:`~genome.cppn_body.CppnBodyGenome` -> the module tree it expresses.

Breadth-first from the core, one layer of the tree at a time: every free slot of the layer's
modules is a site; the body CPPN is queried at all of them in one batch with the site's position
relative to the core in grid units (the attachment point in m over :func:`grid_unit_m`) and the
chain length of the module that would go there. Its outputs (:class:`genome.cppn_body.
BodyCppnLayout`) pick the module type (or none), the rotation and the parameters; its size output
at the core sets the body's module budget. Sites are then filled in order (parent by parent, slots
in order); a site stays empty when the module would overlap one already placed (the same
separating-axis test tree development uses) or break a limit, and growth stops at the module limit.
Pure and deterministic: the same genome always grows the same tree, which
:func:`bodies.develop.develop` then develops (without pruning: no two of its modules overlap, and
it is within the limits).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from bodies.catalog import get_catalog
from bodies.placement import (
    DEFAULT_DEVELOP_LIMITS,
    DevelopLimits,
    PlacedFrame,
    PlanBuilder,
    child_pose,
    compile_module,
)
from genome.body import DEFAULT_BODY_LIMITS, BodyGenome, BodyLimits, ModuleGene, iter_sites
from genome.cppn_body import (
    BODY_CPPN_INPUTS,
    BodyCppnLayout,
    CppnBodyGenome,
    body_cppn_config,
    body_cppn_layout,
    random_cppn_body,
    unit_fraction,
)
from genome.cppn_network import cppn_network
from genome.families import Family, ModuleKind, get_family

MOBILE_BODY_ATTEMPTS = 100
"""Random CPPN bodies drawn at most for one with an active joint."""


@dataclass
class _Node:
    """A module grown so far: its gene fields, placement and children (filled in growth)."""

    module_type: str
    slot: int
    rotation: int
    params: tuple[float, ...]
    placed: PlacedFrame
    depth: int
    children: list[_Node] = field(default_factory=list)

    def freeze(self) -> ModuleGene:
        return ModuleGene(
            module_type=self.module_type,
            slot=self.slot,
            rotation=self.rotation,
            params=self.params,
            children=tuple(child.freeze() for child in self.children),
        )


@functools.cache
def grid_unit_m(family: str) -> float:
    """The grid unit of CPPN queries (m): the longest reach from a child module's attachment
    point to one of its slots, over the family's child types (parameters at mid-range)."""
    fam = get_family(family)
    reach = 0.0
    for kind in fam.child_kinds():
        geometry = get_catalog(family).geometry(kind.name, _mid_params(kind))
        for frame in geometry.slots.values():
            reach = max(reach, float(np.linalg.norm(frame.position_m)))
    return reach


def _mid_params(kind: ModuleKind) -> tuple[float, ...]:
    return tuple((p.lower + p.upper) / 2.0 for p in kind.params)


def _params(kind: ModuleKind, fractions: np.ndarray) -> tuple[float, ...]:
    """Parameter genes from output fractions in [0, 1) (the first ``len(kind.params)``)."""
    return tuple(
        float(p.lower + f * (p.upper - p.lower))
        for p, f in zip(kind.params, fractions, strict=False)
    )


def grow_tree(
    genome: CppnBodyGenome, limits: DevelopLimits = DEFAULT_DEVELOP_LIMITS
) -> BodyGenome:
    """The module tree ``genome`` grows (see the module docstring); GenomeError if malformed.

    The growth limits are the genome's (``max_modules``, ``max_depth``) within ``limits``.
    """
    genome.check()
    family = get_family(genome.family)
    layout = body_cppn_layout(family.name)
    network = cppn_network(genome.cppn, body_cppn_config(family.name))
    origin = _finite(network.activate(np.zeros((1, len(BODY_CPPN_INPUTS)))))[0]
    budget = _module_budget(genome, float(unit_fraction(origin[layout.size_output])))
    builder = PlanBuilder(family=family, limits=_growth_limits(genome, limits, budget))
    root = _place_root(builder, family, origin, layout)
    layer, unit = [root], grid_unit_m(family.name)
    while layer:
        sites = [(node, slot) for node in layer for slot in _free_slots(family, node, root)]
        if not sites:
            break
        queries = np.array(
            [(*(node.placed.rotation @ node.placed.compiled.slot_frames[slot][1]
                + node.placed.position) / unit, node.depth + 1) for node, slot in sites]
        )
        outputs = _finite(network.activate(queries))
        layer = [
            child
            for (node, slot), row in zip(sites, outputs, strict=True)
            if (child := _grow_site(builder, family, layout, node, slot, row)) is not None
        ]
    return BodyGenome(family=family.name, root=root.freeze())


def _finite(outputs: np.ndarray) -> np.ndarray:
    """CPPN outputs with NaN as 0 and infinities as +-1e6 (an identity chain may overflow)."""
    return np.nan_to_num(outputs, nan=0.0, posinf=1e6, neginf=-1e6)


def _module_budget(genome: CppnBodyGenome, size_fraction: float) -> int:
    """Modules the body may grow: ``1 + floor(size_fraction * max_modules)``, at most the limit."""
    limit = genome.limits.max_modules
    return min(limit, 1 + int(size_fraction * limit))


def _growth_limits(genome: CppnBodyGenome, limits: DevelopLimits, budget: int) -> DevelopLimits:
    return DevelopLimits(
        max_modules=min(budget, limits.max_modules),
        max_depth=min(genome.limits.max_depth, limits.max_depth),
        max_active_joints=limits.max_active_joints,
    )


def _free_slots(family: Family, node: _Node, root: _Node) -> tuple[int, ...]:
    return family.kind(node.module_type).slots_for(is_root=node is root)


def _place_root(
    builder: PlanBuilder, family: Family, row: np.ndarray, layout: BodyCppnLayout
) -> _Node:
    """The core, its parameters from the query at the origin (chain length 0)."""
    kind = family.kind(family.root_type)
    params = _params(kind, unit_fraction(row[layout.params_output :]))
    compiled = compile_module(family.name, kind.name, params)
    rotation, position = np.eye(3), np.zeros(3)
    gene = ModuleGene(module_type=kind.name, slot=0, rotation=0, params=params)
    world = builder.posed(compiled, rotation, position)
    placed = builder.place(gene, 0, compiled, world, rotation, position, None, 0)
    return _Node(module_type=kind.name, slot=0, rotation=0, params=params, placed=placed, depth=0)


def _grow_site(
    builder: PlanBuilder,
    family: Family,
    layout: BodyCppnLayout,
    node: _Node,
    slot: int,
    row: np.ndarray,
) -> _Node | None:
    """The module the outputs ``row`` put at ``node``'s ``slot``, or None (none chosen, overlap,
    limit)."""
    choice = int(np.argmax(row[: layout.rotation_output]))
    if choice == 0:
        return None
    kind = family.kind(layout.module_types[choice - 1])
    rotation = int(unit_fraction(row[layout.rotation_output]) * kind.rotations)
    params = _params(kind, unit_fraction(row[layout.params_output :]))
    compiled = compile_module(family.name, kind.name, params)
    pose, position = child_pose(family, node.placed, slot, kind.name, rotation)
    world = builder.posed(compiled, pose, position)
    if builder.breaks_limits(compiled, node.depth + 1) or not builder.fits(world):
        return None
    gene = ModuleGene(module_type=kind.name, slot=slot, rotation=rotation, params=params)
    link = node.placed.part_links[node.placed.compiled.slot_frames[slot][2]]
    placed = builder.place(gene, 0, compiled, world, pose, position, node.placed, link)
    child = _Node(module_type=kind.name, slot=slot, rotation=rotation, params=params,
                  placed=placed, depth=node.depth + 1)
    node.children.append(child)
    return child




def random_mobile_cppn_body(
    family: str,
    rng: np.random.Generator,
    limits: BodyLimits = DEFAULT_BODY_LIMITS,
    *,
    attempts: int = MOBILE_BODY_ATTEMPTS,
) -> tuple[CppnBodyGenome, int]:
    """A random CPPN body whose grown body has an active joint, and the number of draws it took
    (the last draw, mobile or not, after ``attempts``)."""
    draw = 0
    for draw in range(1, attempts + 1):  # noqa: B007 (the count is returned)
        genome = random_cppn_body(family, rng, limits)
        if _has_active_joint(genome):
            break
    return genome, draw


def _has_active_joint(genome: CppnBodyGenome) -> bool:
    family = get_family(genome.family)
    tree = grow_tree(genome)
    return any(
        _module_is_active(family.name, site.gene) for site in iter_sites(tree.root)
    )


def _module_is_active(family: str, gene: ModuleGene) -> bool:
    joint = compile_module(family, gene.module_type, gene.params).geometry.joint
    return joint is not None and joint.active


__all__ = ["MOBILE_BODY_ATTEMPTS", "grid_unit_m", "grow_tree", "random_mobile_cppn_body"]
