"""Fitness walk (paper 003 eqs. 3-5) on recorded tilt series, and in an episode."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from bodies.rotations import tilt_angles
from ecosystem.sim.fitness import trajectory_fitness
from ecosystem.sim.walk_fitness import WalkSettings, walk_fitness, walk_terms

SETTINGS = WalkSettings()


def _orientations(fb: np.ndarray, lr: np.ndarray, yaw: float = 0.0) -> np.ndarray:
    """Quaternions whose up axis leans ``fb`` forward and ``lr`` sideways, the forward axis in
    the vertical plane of the heading ``yaw``."""
    quats = []
    for a, b in zip(fb, lr, strict=True):
        up = np.array([np.tan(a), np.tan(b), 1.0])
        up /= np.linalg.norm(up)
        forward = np.array([up[2], 0.0, -up[0]]) / np.hypot(up[2], up[0])
        matrix = np.column_stack([forward, np.cross(up, forward), up])
        quats.append((Rotation.from_euler("z", yaw) * Rotation.from_matrix(matrix)).as_quat())
    return np.array(quats)


def test_tilt_angles_of_a_recorded_series_in_any_heading() -> None:
    t = np.linspace(0.0, 10.0, 601)
    fb, lr = 0.05 * np.sin(2 * np.pi * 0.9 * t), 0.08 * np.sin(2 * np.pi * 0.45 * t)
    for yaw in (0.0, 1.0):
        tilts = tilt_angles(_orientations(fb, lr, yaw))
        np.testing.assert_allclose(tilts[:, 0], fb, atol=1e-9)
        np.testing.assert_allclose(tilts[:, 1], lr, atol=1e-9)


def test_terms_and_fitness_follow_eqs_3_to_5() -> None:
    t = np.linspace(0.0, 10.0, 601)
    fb, lr = 0.05 * np.sin(2 * np.pi * t), 0.08 * np.sin(2 * np.pi * 0.5 * t)
    tilts = tilt_angles(_orientations(fb, lr))
    terms = walk_terms(tilts, np.full(601, 0.3), dx_m=1.5, duration_s=10.0, settings=SETTINGS)
    sigma_fb, sigma_lr = np.var(fb), np.var(lr)
    assert terms["sigma_fb_rad2"] == pytest.approx(sigma_fb, rel=1e-6)
    assert terms["sigma_lr_rad2"] == pytest.approx(sigma_lr, rel=1e-6)
    stability = -(0.5 * sigma_fb / 0.005 + 0.5 * sigma_lr / 0.005)
    assert terms["stability"] == pytest.approx(stability, rel=1e-6)
    assert terms["forward_speed_cm_s"] == pytest.approx(15.0)
    assert walk_fitness(terms) == pytest.approx(0.8 * 15.0 / 30.0 + 0.2 * stability, rel=1e-6)


@pytest.mark.parametrize(("tilt", "height"), [(0.9, 0.3), (0.0, 0.15)])
def test_a_fall_scores_zero(tilt: float, height: float) -> None:
    fb = np.array([0.0, 0.0, tilt, 0.0])
    heights = np.array([0.3, 0.3, height, 0.3])
    terms = walk_terms(tilt_angles(_orientations(fb, np.zeros(4))), heights, 2.0, 10.0, SETTINGS)
    assert terms["fallen"] == 1.0
    assert walk_fitness(terms) == 0.0


def test_trajectory_fitness_reports_walk_terms_beside_the_speed_terms() -> None:
    positions = np.array([[0.0, 0.0, 0.3], [0.5, 0.1, 0.3]])
    tilts = np.zeros((10, 3))
    fitness, terms = trajectory_fitness("walk", positions, 10.0, "ok", tilts_rad=tilts,
                                        heights_m=np.full(10, 0.3))
    assert {"speed_cm_s", "sigma_fb_rad2", "sigma_lr_rad2", "stability", "fallen"} <= set(terms)
    assert fitness == pytest.approx(0.8 * 5.0 / 30.0)
    assert trajectory_fitness("walk", positions, 10.0, "flung", tilts_rad=tilts,
                              heights_m=np.full(10, 0.3))[0] == 0.0
