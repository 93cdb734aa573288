"""The boom of paper 000 (``ecosystem.sim.boom``): it lifts 665 g, holds the robot's yaw and
sideways position while the free robot drifts, measures the distance along its circle, is
deterministic, and rejects bad values."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from bodies.locokit import quadruped_plan
from ecosystem.sim.boom import Boom
from ecosystem.sim.episode import EpisodeSettings, Simulation
from ecosystem.studies.locokit.robot import DIAGONAL_TROT, GaitSettings, OnlineRobot, on_boom
from genome.errors import TolError

PLAN = quadruped_plan()

TURNING_GAIT = (0.31, -2.97, 1.59, 0.24, -1.07, 1.81, -1.24, -0.29)
"""Phase shifts (rad) with which the free quadruped turns by about 35 degrees in 5 s."""


def ground_normal_force_n(simulation: Simulation, steps: int = 240) -> float:
    """Mean total normal force (N) of the robot's ground contacts over ``steps`` physics steps."""
    world, total = simulation.world, 0.0
    for _ in range(steps):
        world.step()
        contacts = world.call("getContactPoints", simulation.body.body_id, world.ground_id)
        total += sum(contact[9] for contact in contacts)
    return total / steps


def test_the_lift_takes_665_g_off_the_feet() -> None:
    free = Simulation(PLAN, EpisodeSettings())
    boomed = Simulation(PLAN, EpisodeSettings(boom=Boom()))
    with free, boomed:
        weight = ground_normal_force_n(free)
        lifted = ground_normal_force_n(boomed)
    assert weight == pytest.approx(1.62 * 9.81, rel=0.01)
    assert weight - lifted == pytest.approx(0.665 * 9.81, abs=0.1)  # 6.52 N


def heading_track(settings: GaitSettings, chunks: int = 10, chunk_s: float = 0.5
                  ) -> list[tuple[float, float, float]]:
    """(robot yaw, arm yaw, radial offset of the mount point) after each chunk of the turning
    gait (rad, rad, m); arm and offset are 0 for the free robot."""
    track = []
    with OnlineRobot(PLAN, settings, initial_phases=TURNING_GAIT) as robot:
        boom = robot.simulation.boom
        for _ in range(chunks):
            outcome = robot.simulation.run(robot.controller, chunk_s)
            heading = Rotation.from_quat(outcome.base_orientations_xyzw[-1]).apply([1, 0, 0])
            arm = boom.arm_yaw_rad() if boom is not None else 0.0
            radial = (float(np.linalg.norm((boom.mount_point_m() - boom.pivot_m)[:2]))
                      - boom.boom.radius_m if boom is not None else 0.0)
            track.append((math.atan2(heading[1], heading[0]), arm, radial))
    return track


def test_the_boom_holds_yaw_and_sideways_position_while_the_free_robot_turns() -> None:
    free = np.unwrap([yaw for yaw, _, _ in heading_track(GaitSettings())])
    assert abs(math.degrees(free[-1] - free[0])) > 20.0
    boomed = heading_track(on_boom())
    yaw = np.unwrap([yaw for yaw, _, _ in boomed])
    arm = np.array([arm for _, arm, _ in boomed])
    assert abs(math.degrees(arm[-1])) > 5.0  # it did go around the circle
    assert np.degrees(np.abs(yaw - arm)).max() < 1.0  # heading stays tangent to the circle
    assert max(abs(radial) for _, _, radial in boomed) < 0.001  # no sideways motion (m)


def test_on_the_boom_the_reward_is_the_distance_along_the_circle() -> None:
    with OnlineRobot(PLAN, on_boom(), initial_phases=DIAGONAL_TROT) as robot:
        start = robot.simulation.boom.arc_m() if robot.simulation.boom else math.nan
        velocity = robot.window(np.asarray(DIAGONAL_TROT))
        travel = robot.simulation.boom.arc_m() - start if robot.simulation.boom else math.nan
    # T = 7.14 s, simulated as whole control periods: 429 / 60 Hz = 7.15 s
    assert velocity == pytest.approx(100.0 * abs(travel) / 7.15)
    assert velocity > 8.0  # the trot walks on the boom


def test_the_boom_is_deterministic() -> None:
    runs = []
    for _ in range(2):
        with OnlineRobot(PLAN, on_boom(), initial_phases=TURNING_GAIT) as robot:
            outcome = robot.simulation.run(robot.controller, 3.0)
            runs.append((outcome.terms, outcome.base_positions_m.tolist()))
    assert runs[0] == runs[1]


@pytest.mark.parametrize(
    ("field", "value"),
    [("lift_kg", -0.1), ("radius_m", 0.0), ("tilt_limit_deg", 90.0), ("link_mass_kg", 0.0),
     ("radius_m", math.nan), ("weld_max_force_n", -1.0)],
)
def test_bad_boom_values_name_the_field(field: str, value: float) -> None:
    with pytest.raises(TolError, match=f"Boom.{field}"):
        replace(Boom(), **{field: value})


FLIPPING_GAIT = (-2.3, -0.61, -1.86, -1.49, 1.57, -1.38, -0.09, 3.02)
"""Phase shifts (rad) with which the quadruped, held by a boom without limits, flips over the
universal joint's pitch axis within 10 s."""


def test_the_universal_joint_stops_at_its_tilt_limit() -> None:
    boom = Boom(tilt_limit_deg=45.0)
    with OnlineRobot(PLAN, on_boom(boom=boom), initial_phases=FLIPPING_GAIT) as robot:
        mount = robot.simulation.boom
        assert mount is not None
        tilts = []
        for _ in range(50):
            robot.simulation.run(robot.controller, 0.2)
            tilts.append([mount.world.call("getJointState", mount.carriage_id, joint)[0]
                          for joint in (2, 3)])
    largest_deg = math.degrees(np.abs(tilts).max())
    assert 30.0 < largest_deg < 47.0  # the gait drives the robot into the stop, which holds
