"""Variation of body genomes: mutation and subtree crossover.

Every operator takes an explicit ``np.random.Generator``, returns a new genome within the given
:class:`~genome.body.BodyLimits` (if its input was) and never changes its inputs (genomes are
frozen values).

Mutation operators (:func:`mutate_body` picks one uniformly among those applicable):

* ``add_subtree``: a random subtree of 1..3 genes at a random free slot;
* ``remove_subtree``: a random non-root gene and everything below it;
* ``change_rotation``: another rotation for a random non-root gene;
* ``change_type``: another module type for a random gene, where the new type offers every slot
  the gene's children use (and may stand where the gene stands);
* ``change_param``: Gaussian noise on one parameter gene (families with parameters, e.g. LocoKit).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np

from genome.body import (
    DEFAULT_BODY_LIMITS,
    BodyGenome,
    BodyLimits,
    GeneSite,
    ModuleGene,
    add_child,
    count_modules,
    iter_sites,
    open_slots,
    random_params,
    random_subtree,
    replace_at,
    subtree_depth,
)
from genome.errors import GenomeError
from genome.families import Family, get_family

ADD_SUBTREE_MAX_GENES = 3
"""Largest subtree ``add_subtree`` inserts."""

Operator = Callable[[Family, BodyGenome, np.random.Generator, BodyLimits], BodyGenome | None]


def mutate_body(
    genome: BodyGenome, rng: np.random.Generator, limits: BodyLimits = DEFAULT_BODY_LIMITS
) -> BodyGenome:
    """One mutation, chosen uniformly among the operators that apply to ``genome``.

    Returns ``genome`` itself only if no operator applies (e.g. a lone root at its limits).
    """
    family = get_family(genome.family)
    order = rng.permutation(len(MUTATIONS))
    for i in order:
        _, operator = MUTATIONS[int(i)]
        child = operator(family, genome, rng, limits)
        if child is not None:
            return child
    return genome


def add_subtree(
    family: Family, genome: BodyGenome, rng: np.random.Generator, limits: BodyLimits
) -> BodyGenome | None:
    space_left = limits.max_modules - count_modules(genome.root)
    if space_left < 1:
        return None
    openings = open_slots(family, genome.root, max_depth=limits.max_depth)
    if not openings:
        return None
    index_path, slot = openings[int(rng.integers(len(openings)))]
    size = int(rng.integers(1, min(ADD_SUBTREE_MAX_GENES, space_left) + 1))
    below = limits.max_depth - len(index_path) - 1
    subtree = random_subtree(family, slot, rng, size=size, max_depth=below)
    return replace(genome, root=add_child(genome.root, index_path, subtree))


def remove_subtree(
    family: Family, genome: BodyGenome, rng: np.random.Generator, limits: BodyLimits
) -> BodyGenome | None:
    sites = _non_root_sites(genome)
    if not sites:
        return None
    site = sites[int(rng.integers(len(sites)))]
    return replace(genome, root=replace_at(genome.root, site.index_path, None))


def change_rotation(
    family: Family, genome: BodyGenome, rng: np.random.Generator, limits: BodyLimits
) -> BodyGenome | None:
    sites = [s for s in _non_root_sites(genome) if family.kind(s.gene.module_type).rotations > 1]
    if not sites:
        return None
    site = sites[int(rng.integers(len(sites)))]
    rotations = family.kind(site.gene.module_type).rotations
    shift = int(rng.integers(1, rotations))
    gene = replace(site.gene, rotation=(site.gene.rotation + shift) % rotations)
    return replace(genome, root=replace_at(genome.root, site.index_path, gene))


def change_type(
    family: Family, genome: BodyGenome, rng: np.random.Generator, limits: BodyLimits
) -> BodyGenome | None:
    options: list[tuple[GeneSite, str]] = []
    for site in iter_sites(genome.root):
        is_root = not site.path
        used = {c.slot for c in site.gene.children}
        for kind in family.module_kinds:
            if kind.name == site.gene.module_type:
                continue
            if (is_root and not kind.can_be_root) or (not is_root and not kind.can_be_child):
                continue
            if used <= set(kind.slots_for(is_root=is_root)):
                options.append((site, kind.name))
    if not options:
        return None
    site, new_type = options[int(rng.integers(len(options)))]
    kind = family.kind(new_type)
    rotation = 0 if not site.path else int(rng.integers(kind.rotations))
    gene = replace(
        site.gene, module_type=new_type, rotation=rotation, params=random_params(kind, rng)
    )
    return replace(genome, root=replace_at(genome.root, site.index_path, gene))


def change_param(
    family: Family, genome: BodyGenome, rng: np.random.Generator, limits: BodyLimits
) -> BodyGenome | None:
    sites = [s for s in iter_sites(genome.root) if s.gene.params]
    if not sites:
        return None
    site = sites[int(rng.integers(len(sites)))]
    specs = family.kind(site.gene.module_type).params
    which = int(rng.integers(len(specs)))
    spec = specs[which]
    sigma = spec.mutation_sigma * (spec.upper - spec.lower)
    value = site.gene.params[which] + rng.normal(0.0, sigma)
    params = list(site.gene.params)
    params[which] = float(np.clip(value, spec.lower, spec.upper))
    gene = replace(site.gene, params=tuple(params))
    return replace(genome, root=replace_at(genome.root, site.index_path, gene))


MUTATIONS: tuple[tuple[str, Operator], ...] = (
    ("add_subtree", add_subtree),
    ("remove_subtree", remove_subtree),
    ("change_rotation", change_rotation),
    ("change_type", change_type),
    ("change_param", change_param),
)
"""The mutation operators by name, in the order :func:`mutate_body` indexes them."""

CROSSOVER_ATTEMPTS = 16
"""Random (cut point, donor subtree) pairs tried before crossover gives up."""


def crossover_body(
    a: BodyGenome, b: BodyGenome, rng: np.random.Generator, limits: BodyLimits = DEFAULT_BODY_LIMITS
) -> BodyGenome:
    """Subtree crossover: a copy of ``a`` with one of its subtrees replaced by one of ``b``'s.

    A random non-root gene of ``a`` (or, if ``a`` is a lone root, a free slot of its root) receives
    a random non-root subtree of ``b``, attached at the same slot. Pairs that would break
    ``limits`` or put a type where the family does not allow it are redrawn, up to
    :data:`CROSSOVER_ATTEMPTS` times; then ``a`` is returned unchanged.
    """
    if a.family != b.family:
        raise GenomeError(f"crossover of different families: {a.family!r} and {b.family!r}")
    family = get_family(a.family)
    donors = _non_root_sites(b)
    if not donors:
        return a
    receivers = _non_root_sites(a)
    size_a = count_modules(a.root)
    for _ in range(CROSSOVER_ATTEMPTS):
        donor = donors[int(rng.integers(len(donors)))].gene
        child = (
            _graft_replace(a, receivers[int(rng.integers(len(receivers)))], donor, size_a, limits)
            if receivers
            else _graft_free_slot(family, a, donor, rng, limits)
        )
        if child is not None:
            return child
    return a


def _graft_replace(
    a: BodyGenome, site: GeneSite, donor: ModuleGene, size_a: int, limits: BodyLimits
) -> BodyGenome | None:
    size = size_a - count_modules(site.gene) + count_modules(donor)
    depth = len(site.index_path) + subtree_depth(donor)
    if size > limits.max_modules or depth > limits.max_depth:
        return None
    graft = replace(donor, slot=site.gene.slot)
    return replace(a, root=replace_at(a.root, site.index_path, graft))


def _graft_free_slot(
    family: Family, a: BodyGenome, donor: ModuleGene, rng: np.random.Generator, limits: BodyLimits
) -> BodyGenome | None:
    if 1 + count_modules(donor) > limits.max_modules or 1 + subtree_depth(donor) > limits.max_depth:
        return None
    openings = open_slots(family, a.root, max_depth=limits.max_depth)
    if not openings:
        return None
    index_path, slot = openings[int(rng.integers(len(openings)))]
    return replace(a, root=add_child(a.root, index_path, replace(donor, slot=slot)))


def _non_root_sites(genome: BodyGenome) -> list[GeneSite]:
    return [site for site in iter_sites(genome.root) if site.path]


__all__ = [
    "ADD_SUBTREE_MAX_GENES",
    "CROSSOVER_ATTEMPTS",
    "MUTATIONS",
    "add_subtree",
    "change_param",
    "change_rotation",
    "change_type",
    "crossover_body",
    "mutate_body",
    "remove_subtree",
]
