"""The biped reference body (after paper 003's PKU-HR3): size, mass, joints, URDF, standing."""

from __future__ import annotations

import numpy as np

from bodies.biped import DEFAULT_DESIGN, LEG_JOINTS, biped_plan, centre_of_mass_m
from bodies.library import reference_plan
from bodies.urdf import plan_to_urdf
from ecosystem.sim.episode import EpisodeSettings, run_episode


class _Hold:
    def control(self, dt_s, sensors):
        return np.zeros(13)


def test_biped_matches_pkuhr3_size_mass_and_joints() -> None:
    plan = reference_plan("biped")
    low, high = plan.bbox_m()
    assert abs(high[2] - low[2] - 0.56) < 1e-9
    assert abs(plan.mass_kg - 3.51) < 1e-9
    assert abs(DEFAULT_DESIGN.mass_kg - 3.51) < 1e-9
    names = [j.name for j in plan.active_joints]
    assert names == [f"{s}.{j}" for s in "LR" for j in LEG_JOINTS] + ["torso_yaw"]
    assert centre_of_mass_m(plan)[2] > 0.32  # the top of the h_COM range is reachable


def test_urdf_export_lists_every_link_and_joint() -> None:
    text = plan_to_urdf(biped_plan())
    assert text.count("<link ") == 14
    assert text.count("<joint ") == 13


def test_biped_stands_with_its_servos_holding_zero() -> None:
    outcome = run_episode(reference_plan("biped"), _Hold(), EpisodeSettings(seconds=3.0))
    assert outcome.ok
    drift = np.linalg.norm(outcome.base_positions_m[-1, :2] - outcome.base_positions_m[0, :2])
    assert drift < 0.005
    assert abs(outcome.base_positions_m[-1, 2] - outcome.base_positions_m[0, 2]) < 0.005
