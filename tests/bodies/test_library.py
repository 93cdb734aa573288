"""Reference bodies: counts of modules and active joints, shapes, sized YaMoR bodies, errors."""

from __future__ import annotations

import pytest

from bodies.errors import BodyError
from bodies.library import (
    REFERENCE_BODIES,
    reference_body,
    reference_genome,
    reference_plan,
)
from bodies.plan import BodyPlan
from genome.body import validate_body


def _extremities(plan: BodyPlan) -> int:
    """Modules with one neighbour in the tree (the ends of limbs)."""
    degree = [0] * len(plan.modules)
    for module in plan.modules:
        if module.parent is not None:
            degree[module.index] += 1
            degree[module.parent] += 1
    return sum(1 for d in degree if d == 1)


@pytest.mark.parametrize(
    ("name", "family", "modules", "active"),
    [
        ("gecko", "robogen", 13, 6),
        ("spider", "robogen", 17, 8),
        ("snake", "robogen", 17, 8),
        ("yamor-i", "yamor", 7, 7),
        ("yamor-t", "yamor", 7, 7),
        ("yamor-h", "yamor", 10, 10),
    ],
)
def test_reference_bodies(name: str, family: str, modules: int, active: int) -> None:
    plan = reference_plan(name)
    assert plan.name == name and plan.family == family
    assert len(plan.modules) == modules
    assert len(plan.active_joints) == active
    assert plan.pruned_genes == 0
    validate_body(reference_genome(name))
    assert REFERENCE_BODIES[name].family == family


def test_the_papers_reference_bodies_are_in_the_library() -> None:
    assert {"gecko", "spider", "snake", "yamor-i", "yamor-t", "yamor-h"} <= set(REFERENCE_BODIES)


@pytest.mark.parametrize(("shape", "extremities"), [("i", 2), ("t", 3), ("h", 4)])
@pytest.mark.parametrize("size", [7, 10, 13])
def test_yamor_shapes_have_their_extremities_at_any_size(
    shape: str, extremities: int, size: int
) -> None:
    plan = reference_plan(f"yamor-{shape}-{size}")
    assert len(plan.modules) == size
    assert len(plan.active_joints) == size
    assert _extremities(plan) == extremities
    assert plan.pruned_genes == 0


def test_yamor_shapes_lie_flat() -> None:
    for name in ("yamor-i", "yamor-t", "yamor-h"):
        low, high = reference_plan(name).bbox_m()
        assert high[2] - low[2] == pytest.approx(0.05)


def test_gecko_has_a_sideways_spine_and_vertical_legs() -> None:
    plan = reference_plan("gecko")
    axes = {joint.name: joint.axis for joint in plan.active_joints}
    assert abs(axes["2"][2]) == pytest.approx(1.0)  # spine bends in the ground plane
    assert abs(axes["1"][2]) == pytest.approx(0.0)  # legs lift up and down


def test_unknown_or_too_small_bodies_are_body_errors() -> None:
    with pytest.raises(BodyError, match=r"unknown reference body 'dragon'.*gecko"):
        reference_body("dragon")
    with pytest.raises(BodyError, match="H shape needs at least 6 modules"):
        reference_plan("yamor-h-3")
    with pytest.raises(BodyError, match="T shape may have at most 200 modules, got 1000000"):
        reference_genome("yamor-t-1000000")
