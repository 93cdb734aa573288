"""Development: 1,000 random genomes per family develop within the limits, without overlaps, with
consistent links, joints and mass properties; exact numbers on small hand-made bodies."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bodies.develop import DevelopLimits, develop
from bodies.geometry import overlapping_module_pairs
from bodies.plan import BodyPlan, shape_corners, shape_half_extents
from bodies.rotations import quat_to_matrix
from genome.body import BodyGenome, BodyLimits, ModuleGene, count_modules, random_body
from genome.errors import GenomeError

FAMILIES = ("robogen", "yamor")
LIMITS = DevelopLimits(max_modules=16, max_depth=6)


def _gene(module_type: str, slot: int = 0, rotation: int = 0, *children: ModuleGene) -> ModuleGene:
    return ModuleGene(module_type=module_type, slot=slot, rotation=rotation,
                      children=tuple(sorted(children, key=lambda c: c.slot)))


def _random_plans(family: str, count: int, seed: int) -> list[tuple[BodyGenome, BodyPlan]]:
    rng = np.random.default_rng(seed)
    genomes = [random_body(family, rng, BodyLimits(max_modules=24, max_depth=8))
               for _ in range(count)]
    return [(g, develop(g, LIMITS)) for g in genomes]


@pytest.fixture(scope="module", params=FAMILIES)
def random_plans(request: pytest.FixtureRequest) -> list[tuple[BodyGenome, BodyPlan]]:
    return _random_plans(request.param, 1000, seed=2024)


def _depth(plan: BodyPlan, index: int) -> int:
    depth = 0
    while plan.modules[index].parent is not None:
        index = plan.modules[index].parent  # type: ignore[assignment]
        depth += 1
    return depth


def test_random_bodies_respect_the_limits(random_plans: list[tuple[BodyGenome, BodyPlan]]) -> None:
    pruned_some = 0
    for genome, plan in random_plans:
        assert 1 <= len(plan.modules) <= LIMITS.max_modules
        assert max(_depth(plan, m.index) for m in plan.modules) <= LIMITS.max_depth
        assert len(plan.modules) + plan.pruned_genes == count_modules(genome.root)
        pruned_some += plan.pruned_genes > 0
    assert pruned_some > 0


def _module_boxes(plan: BodyPlan) -> tuple[np.ndarray, ...]:
    shapes = plan.shapes()
    centers = np.array([s.position_m for s in shapes])
    rotations = np.array([quat_to_matrix(s.orientation_xyzw) for s in shapes])
    halves = np.array([shape_half_extents(s) for s in shapes])
    owners = np.array([s.module_index for s in shapes])
    return centers, rotations, halves, owners


_GRID = np.array(np.meshgrid(*[np.linspace(-1, 1, 3)] * 3)).reshape(3, -1).T


def _points_inside_other_modules(plan: BodyPlan, margin_m: float = 2e-4) -> int:
    """Independent check by sampling: grid points inside each solid (shrunk by ``margin_m``) that
    lie strictly inside a solid of another module."""
    centers, rotations, halves, owners = _module_boxes(plan)
    inner = np.maximum(halves - margin_m, 0.0)
    points = np.einsum("pj,kj,kij->kpi", _GRID, inner, rotations) + centers[:, None, :]
    flat = points.reshape(-1, 3)
    point_owner = np.repeat(owners, len(_GRID))
    local = np.einsum("sji,spj->spi", rotations, flat[None, :, :] - centers[:, None, :])
    inside = np.all(np.abs(local) < halves[:, None, :] - 1e-9, axis=2)
    return int((inside & (owners[:, None] != point_owner[None, :])).sum())


def test_no_two_modules_overlap(random_plans: list[tuple[BodyGenome, BodyPlan]]) -> None:
    for _, plan in random_plans:
        assert overlapping_module_pairs(plan, tolerance_m=1e-6) == []


def test_no_two_modules_overlap_by_point_sampling(
    random_plans: list[tuple[BodyGenome, BodyPlan]],
) -> None:
    for _, plan in random_plans[:250]:
        assert _points_inside_other_modules(plan) == 0


def test_overlap_check_finds_real_overlaps() -> None:
    # Four bricks curling left around the core: the fourth lands on the core itself.
    curl = _gene("brick", 1, 0, _gene("brick", 1, 0, _gene("brick", 1, 0, _gene("active_hinge"))))
    genome = BodyGenome(family="robogen", root=_gene("core", 0, 0, _gene("brick", 0, 0, curl)))
    plan = develop(genome)
    assert plan.pruned_genes == 2
    assert [m.module_type for m in plan.modules] == ["core", "brick", "brick", "brick"]
    assert _points_inside_other_modules(plan) == 0
    forced = develop(genome, DevelopLimits(max_modules=4))
    assert len(forced.modules) == 4


def test_links_joints_and_masses_are_consistent(
    random_plans: list[tuple[BodyGenome, BodyPlan]],
) -> None:
    for _, plan in random_plans[:300]:
        assert plan.links[0].name == "base"
        assert math.isclose(plan.mass_kg, sum(m.mass_kg for m in plan.modules), rel_tol=1e-12)
        for i, joint in enumerate(plan.joints):
            assert joint.child_link == i + 1 and joint.parent_link < joint.child_link
            assert math.isclose(float(np.linalg.norm(joint.axis)), 1.0, rel_tol=1e-9)
            assert joint.lower_rad < 0.0 < joint.upper_rad
        for link in plan.links:
            corners = np.concatenate([shape_corners(s) for s in link.shapes])
            assert np.all(link.com_m >= corners.min(axis=0) - 1e-12)
            assert np.all(link.com_m <= corners.max(axis=0) + 1e-12)
            a, b, c = link.inertia_diag_kg_m2
            assert min(a, b, c) > 0 and a + b >= c - 1e-15 and b + c >= a - 1e-15
        names = [j.name for j in plan.joints]
        assert len(set(names)) == len(names)


def test_development_is_deterministic() -> None:
    genome = random_body("yamor", np.random.default_rng(99), BodyLimits(max_modules=15))
    assert develop(genome) == develop(genome)


def test_hinge_on_the_core_front_splits_into_two_links() -> None:
    from bodies.catalog import robogen as parts

    genome = BodyGenome(family="robogen", root=_gene("core", 0, 0, _gene("active_hinge", 0, 0)))
    plan = develop(genome)
    assert len(plan.links) == 2 and len(plan.joints) == 1 and len(plan.modules) == 2
    joint = plan.joints[0]
    half = parts.BRICK_WIDTH_M / 2
    assert joint.name == "0"
    assert joint.position_m == pytest.approx((half + parts.HINGE_AXIS_OFFSET_M, 0.0, 0.0))
    assert joint.axis == pytest.approx((0.0, 1.0, 0.0))
    assert (joint.lower_rad, joint.upper_rad) == pytest.approx((-math.pi / 2, math.pi / 2))
    assert joint.max_torque_nm == pytest.approx(0.3924)
    assert joint.max_speed_rad_s == pytest.approx(100 * 2 * math.pi / 60)
    base, moving = plan.links
    assert base.mass_kg == pytest.approx(parts.CORE_MASS_KG + parts.SLOT_MASS_KG
                                         + parts.FRAME_MASS_KG)
    assert moving.mass_kg == pytest.approx(parts.SERVO_MASS_KG + parts.SLOT_MASS_KG)
    servo_x = half + parts.HINGE_AXIS_OFFSET_M + parts.SERVO_LENGTH_M / 2
    plate_x = half + parts.HINGE_LENGTH_M - parts.SLOT_THICKNESS_M / 2
    expected_x = (parts.SERVO_MASS_KG * servo_x + parts.SLOT_MASS_KG * plate_x) / moving.mass_kg
    assert moving.com_m == pytest.approx((expected_x, 0.0, 0.0))


def test_a_lone_core_has_the_inertia_of_a_box() -> None:
    from bodies.catalog import robogen as parts

    plan = develop(BodyGenome(family="robogen", root=_gene("core")))
    w, h, m = parts.BRICK_WIDTH_M, parts.BRICK_HEIGHT_M, parts.CORE_MASS_KG
    expected = sorted([m * (w * w + h * h) / 12, m * (w * w + h * h) / 12, m * (2 * w * w) / 12])
    assert sorted(plan.links[0].inertia_diag_kg_m2) == pytest.approx(expected)
    assert plan.links[0].com_m == pytest.approx((0.0, 0.0, 0.0))


def test_rotation_turns_a_hinge_axis_about_the_attachment_axis() -> None:
    turned = BodyGenome(family="robogen", root=_gene("core", 0, 0, _gene("active_hinge", 1, 1)))
    joint = develop(turned).joints[0]
    assert joint.name == "1"
    assert np.abs(joint.axis) == pytest.approx((0.0, 0.0, 1.0))
    assert joint.position_m[1] > 0.0


def test_yamor_modules_connect_at_45_degrees() -> None:
    genome = BodyGenome(family="yamor", root=_gene("yamor", 0, 0, _gene("yamor", 0, 1)))
    plan = develop(genome)
    axis = np.array(plan.joints[1].axis)
    assert axis == pytest.approx((0.0, math.cos(math.pi / 4), math.sin(math.pi / 4)))
    assert plan.joints[0].name == "root" and plan.joints[1].name == "0"
    assert plan.joints[1].parent_link == 1  # the child hangs on the root's moving joint end


def test_limits_on_active_joints_and_modules() -> None:
    from bodies.library import reference_genome

    spider = reference_genome("spider")
    plan = develop(spider, DevelopLimits(max_active_joints=3))
    assert len(plan.active_joints) == 3
    assert len(develop(spider, DevelopLimits(max_modules=5)).modules) == 5
    assert len(develop(spider, DevelopLimits(max_depth=1)).modules) == 5


def test_a_malformed_genome_is_a_genome_error() -> None:
    with pytest.raises(GenomeError, match="slot 7 does not exist"):
        develop(BodyGenome(family="robogen", root=_gene("core", 0, 0, _gene("brick", 7))))


def test_the_geometric_checks_catch_an_overlap() -> None:
    from dataclasses import replace

    genome = BodyGenome(family="robogen", root=_gene("core", 0, 0, _gene("brick", 0, 0)))
    plan = develop(genome)
    assert overlapping_module_pairs(plan, 1e-6) == [] and _points_inside_other_modules(plan) == 0
    brick = plan.links[0].shapes[1]
    pushed = replace(brick, position_m=(brick.position_m[0] - 0.005, 0.0, 0.0))
    link = replace(plan.links[0], shapes=(plan.links[0].shapes[0], pushed))
    bad = replace(plan, links=(link,))
    assert overlapping_module_pairs(bad, 1e-6) == [(0, 1)]
    assert _points_inside_other_modules(bad) > 0


def _box_tensor_about(shape_mass: float, size: np.ndarray, rotation: np.ndarray,
                      offset: np.ndarray) -> np.ndarray:
    a, b, c = size
    local = shape_mass / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    return rotation @ local @ rotation.T + shape_mass * (offset @ offset * np.eye(3)
                                                         - np.outer(offset, offset))


def test_principal_inertia_rebuilds_the_link_tensor(
    random_plans: list[tuple[BodyGenome, BodyPlan]],
) -> None:
    for _, plan in random_plans[:40]:
        for link in plan.links:
            com = np.asarray(link.com_m)
            expected = sum(
                _box_tensor_about(s.mass_kg, np.asarray(s.size_m),
                                  quat_to_matrix(s.orientation_xyzw),
                                  np.asarray(s.position_m) - com)
                for s in link.shapes
            )
            axes = quat_to_matrix(link.inertia_orientation_xyzw)
            rebuilt = axes @ np.diag(link.inertia_diag_kg_m2) @ axes.T
            assert rebuilt == pytest.approx(expected, abs=1e-12)
            masses = np.array([s.mass_kg for s in link.shapes])
            centers = np.array([s.position_m for s in link.shapes])
            assert link.com_m == pytest.approx(masses @ centers / masses.sum(), abs=1e-12)


def test_joint_names_are_slot_paths_shared_between_bodies() -> None:
    from dataclasses import replace

    from bodies.library import reference_genome

    gecko = reference_genome("gecko")
    head = _gene("active_hinge", 0, 0, _gene("brick"))
    grown = replace(gecko, root=replace(gecko.root, children=(head, *gecko.root.children)))
    before = {j.name: j.position_m for j in develop(gecko).active_joints}
    after = {j.name: j.position_m for j in develop(grown).active_joints}
    assert set(after) == set(before) | {"0"}
    assert all(after[name] == position for name, position in before.items())
    assert develop(grown).active_joints[0].name == "0"  # depth-first, slot order
