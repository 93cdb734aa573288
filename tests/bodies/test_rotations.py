"""Rotations: quaternions and matrices agree both ways, products and turned vectors match."""

from __future__ import annotations

import numpy as np
import pytest

from bodies.rotations import (
    axis_angle_matrix,
    link_frame_orientations,
    matrices_to_quats,
    matrix_to_quat,
    quat_multiply,
    quat_rotate,
    quat_to_matrix,
    tilt_angles,
    up_in_inertial_frame,
    up_z,
    yaw_quat,
)


def _random_quats(n: int, seed: int = 0) -> np.ndarray:
    quats = np.random.default_rng(seed).normal(size=(n, 4))
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    return quats * np.where(quats[:, 3:] < 0.0, -1.0, 1.0)  # w >= 0


def test_quaternions_and_matrices_round_trip() -> None:
    quats = _random_quats(50)
    matrices = np.array([quat_to_matrix(tuple(q)) for q in quats])
    np.testing.assert_allclose(matrices_to_quats(matrices), quats, atol=1e-11)
    np.testing.assert_allclose([matrix_to_quat(m) for m in matrices], quats, atol=1e-12)


def test_products_and_turned_vectors_match_the_matrices() -> None:
    a, b = _random_quats(20, 1), _random_quats(20, 2)
    v = np.random.default_rng(3).normal(size=(20, 3))
    for qa, qb, x, ab, turned in zip(a, b, v, quat_multiply(a, b), quat_rotate(a, v), strict=True):
        ma, mb = quat_to_matrix(tuple(qa)), quat_to_matrix(tuple(qb))
        np.testing.assert_allclose(quat_to_matrix(tuple(ab)), ma @ mb, atol=1e-12)
        np.testing.assert_allclose(turned, ma @ x, atol=1e-12)


def test_axis_angle_and_yaw_are_right_handed() -> None:
    z = np.array([0.0, 0.0, 1.0])
    quarter = axis_angle_matrix(z, np.pi / 2)
    np.testing.assert_allclose(quarter @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(quat_to_matrix(yaw_quat(np.pi / 2)), quarter, atol=1e-15)


def test_a_link_frame_is_its_inertial_frame_with_the_inertia_turn_taken_off() -> None:
    frame, inertia = _random_quats(5, 4), tuple(_random_quats(1, 5)[0])
    inertial = quat_multiply(frame, np.array(inertia))
    np.testing.assert_allclose(np.abs(np.sum(link_frame_orientations(inertial, inertia) * frame,
                                             axis=1)), 1.0, atol=1e-12)
    assert link_frame_orientations(np.zeros((0, 4)), inertia).shape == (0, 4)


@pytest.mark.parametrize(("frame", "below"), [((0.0, 0.0, 0.0, 1.0), False),
                                              ((1.0, 0.0, 0.0, 0.0), True)])
def test_up_z_says_whether_the_up_axis_points_below_the_horizon(
    frame: tuple[float, float, float, float], below: bool
) -> None:
    inertia = (0.0, 0.0, np.sin(0.3), np.cos(0.3))  # a yawed inertial frame keeps z up
    inertial = tuple(quat_multiply(np.array(frame), np.array(inertia)))
    assert (up_z(inertial, up_in_inertial_frame(inertia)) < 0.0) == below  # type: ignore[arg-type]


def test_tilt_angles_ignore_the_heading() -> None:
    pitched = quat_multiply(np.array(yaw_quat(1.2)), np.array([0.0, np.sin(0.1), 0.0, np.cos(0.1)]))
    np.testing.assert_allclose(tilt_angles(pitched[None]), [[0.2, 0.0, 0.2]], atol=1e-12)
