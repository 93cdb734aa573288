"""Link mass properties from primitive solids (bodies.inertia), against textbook values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bodies.inertia import principal_inertias, shapes_inertia, solid_moments
from bodies.locokit import quadruped_plan
from bodies.plan import Link, Quat, Shape, Vec3
from bodies.rotations import quat_to_matrix

HALF = math.sqrt(0.5)


def _shape(kind: str, size: tuple[float, float, float], mass: float,
           at: tuple[float, float, float] = (0.0, 0.0, 0.0),
           quat: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)) -> Shape:
    return Shape(kind=kind, size_m=size, position_m=at, orientation_xyzw=quat,  # type: ignore[arg-type]
                 mass_kg=mass, module_index=0)


def _tensor(moments: Vec3, quat: Quat) -> np.ndarray:
    rot = quat_to_matrix(quat)
    return rot @ np.diag(moments) @ rot.T


def test_a_box_has_the_textbook_moments_on_its_own_axes() -> None:
    link = shapes_inertia([_shape("box", (0.2, 0.1, 0.05), 1.2, at=(0.3, -0.1, 0.2))])
    assert link.mass_kg == 1.2 and link.com_m == (0.3, -0.1, 0.2)
    assert link.moments_kg_m2 == pytest.approx((0.1 * 0.0125, 0.1 * 0.0425, 0.1 * 0.05))
    assert link.axes_xyzw == (0.0, 0.0, 0.0, 1.0)


def test_a_cylinder_and_a_sphere_have_the_textbook_moments() -> None:
    r, h, m = 0.02, 0.1, 0.3
    side = m * (3 * r * r + h * h) / 12
    assert solid_moments("cylinder", (r, h, 0.0), m) == pytest.approx([side, side, m * r * r / 2])
    assert solid_moments("sphere", (r, 0.0, 0.0), m) == pytest.approx([0.4 * m * r * r] * 3)


def test_a_cylinder_turned_onto_x_keeps_its_axial_moment_on_x() -> None:
    r, h, m = 0.02, 0.1, 0.3
    link = shapes_inertia([_shape("cylinder", (r, h, 0.0), m, quat=(0.0, HALF, 0.0, HALF))])
    side = m * (3 * r * r + h * h) / 12
    assert link.moments_kg_m2 == pytest.approx((m * r * r / 2, side, side))
    assert link.axes_xyzw == (0.0, 0.0, 0.0, 1.0)


def test_two_boxes_follow_the_parallel_axis_theorem() -> None:
    cube = (0.1, 0.1, 0.1)
    link = shapes_inertia([_shape("box", cube, 1.0, at=(-0.1, 0.0, 0.0)),
                           _shape("box", cube, 1.0, at=(0.1, 0.0, 0.0))])
    own = 1.0 * (0.01 + 0.01) / 12
    assert link.mass_kg == 2.0 and link.com_m == (0.0, 0.0, 0.0)
    assert link.moments_kg_m2 == pytest.approx((2 * own, 2 * own + 2 * 0.01, 2 * own + 2 * 0.01))


def test_a_tilted_box_gets_principal_axes_that_rebuild_its_tensor() -> None:
    quat = (0.0, math.sin(0.3), 0.0, math.cos(0.3))  # 34 degrees about y
    link = shapes_inertia([_shape("box", (0.3, 0.1, 0.05), 2.0, quat=quat)])
    expected = _tensor(tuple(solid_moments("box", (0.3, 0.1, 0.05), 2.0)), quat)  # type: ignore[arg-type]
    assert _tensor(link.moments_kg_m2, link.axes_xyzw) == pytest.approx(expected, rel=1e-9)
    moments, _ = principal_inertias(expected[None])
    assert sorted(link.moments_kg_m2) == pytest.approx(sorted(moments[0]))


@pytest.mark.parametrize("link", quadruped_plan().links, ids=lambda link: link.name)
def test_locokit_links_carry_the_same_mass_and_tensor_as_the_shared_helper(link: Link) -> None:
    shared = shapes_inertia(link.shapes)
    assert link.mass_kg == pytest.approx(shared.mass_kg, rel=1e-12)
    assert link.com_m == pytest.approx(shared.com_m, abs=1e-12)
    ours = _tensor(link.inertia_diag_kg_m2, link.inertia_orientation_xyzw)
    theirs = _tensor(shared.moments_kg_m2, shared.axes_xyzw)
    assert ours == pytest.approx(theirs, rel=1e-9, abs=1e-15)
