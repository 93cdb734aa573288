"""The hexapod reference body: layout, joints, URDF."""

from __future__ import annotations

import numpy as np

from bodies.hexapod import HEXAPOD_LEGS
from bodies.library import REFERENCE_BODIES, reference_plan
from bodies.urdf import plan_to_urdf


def test_six_legs_of_a_swing_and_a_lift_joint():
    plan = reference_plan("hexapod")
    assert "hexapod" in REFERENCE_BODIES
    names = [j.name for j in plan.active_joints]
    assert names == [f"{leg}.{j}" for leg in HEXAPOD_LEGS for j in ("swing", "lift")]
    assert abs(plan.mass_kg - 1.9) < 1e-9
    xy = plan.joint_xy_m()
    # left and right legs mirror each other; forward, centre and rear legs line up in x
    assert np.allclose(xy[0::4, 1], -xy[2::4, 1]) and np.allclose(xy[0::4, 0], xy[2::4, 0])
    assert sorted({round(float(x), 3) for x in xy[:, 0]}) == [-0.15, 0.0, 0.15]


def test_the_feet_are_the_lowest_points():
    plan = reference_plan("hexapod")
    low, _ = plan.bbox_m()
    feet = [s for s in plan.shapes() if s.kind == "sphere"]
    assert len(feet) == 6
    assert all(abs(s.position_m[2] - s.size_m[0] - low[2]) < 1e-9 for s in feet)


def test_urdf_export_names_every_joint():
    text = plan_to_urdf(reference_plan("hexapod"))
    assert text.count("<joint ") == 12 and "RR.lift" in text
