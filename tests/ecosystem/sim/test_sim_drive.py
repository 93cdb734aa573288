"""The one per-robot drive: a lone episode is a world holding one robot, and the arena steps and
checks its robots with the same reader, the same validity rules and the same robot state."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from bodies.library import reference_plan
from bodies.plan import BodyPlan
from brains import make_brain
from brains.base import Controller
from ecosystem.sim.arena import ArenaSettings, ArenaWorld
from ecosystem.sim.build import build_body
from ecosystem.sim.episode import EpisodeSettings, Simulation, run_episode
from ecosystem.sim.robot_state import read_robot_state, write_robot_state
from ecosystem.sim.validity import FLUNG, NAN
from ecosystem.sim.world import World

SETTINGS = EpisodeSettings(seconds=0.5, settle_s=0.0, sample_hz=60.0)
"""No settling (the arena settles with servos commanded to zero, an episode without commands),
a sample at every control step."""


@pytest.fixture(scope="module")
def gecko() -> BodyPlan:
    return reference_plan("gecko")


def _controller(plan: BodyPlan) -> Controller:
    spec = make_brain("cpg", plan)
    return spec.controller(spec.initial_parameters(np.random.default_rng(3)))


def test_an_arena_holding_one_robot_steps_it_as_a_lone_episode(gecko: BodyPlan) -> None:
    outcome = run_episode(gecko, _controller(gecko), SETTINGS)
    n = len(outcome.times_s) - 1
    with ArenaWorld(ArenaSettings(episode=SETTINGS, tipped_s=0.0)) as arena:
        robot = arena.add(0, gecko, x_m=0.0, y_m=0.0)
        arena.set_controller(0, _controller(gecko))
        angles, positions = [], []
        for _ in range(n):
            angles.append(robot.drive.read_joints()[1])
            positions.append(robot.drive.base_pose()[0])
            assert arena.step() == []
    assert np.abs(outcome.joint_angles_rad[:n]).max() > 0.05  # the robot moved, bit for bit alike
    np.testing.assert_array_equal(angles, outcome.joint_angles_rad[:n])
    np.testing.assert_array_equal(positions, outcome.base_positions_m[:n])


def _spoil(world: World, body_id: int, reason: str) -> None:
    """Give a body a NaN joint, or fling its base upwards."""
    if reason == NAN:
        world.call("resetJointState", body_id, 0, math.nan, 0.0)
    else:
        world.call("resetBaseVelocity", body_id, [0.0, 0.0, 60.0], [0.0, 0.0, 0.0])


@pytest.mark.parametrize("reason", [NAN, FLUNG])
def test_the_validity_rules_flag_a_spoilt_body_in_a_lone_episode(
    gecko: BodyPlan, reason: str
) -> None:
    with Simulation(gecko, SETTINGS) as simulation:
        _spoil(simulation.world, simulation.body.body_id, reason)
        outcome = simulation.run(_controller(gecko))
    assert (outcome.reason, outcome.fitness) == (reason, 0.0)


@pytest.mark.parametrize("reason", [NAN, FLUNG])
def test_the_validity_rules_flag_a_spoilt_body_in_the_arena(gecko: BodyPlan, reason: str) -> None:
    with ArenaWorld(ArenaSettings(episode=SETTINGS)) as arena:
        arena.add(0, gecko, x_m=-1.0, y_m=0.0)
        arena.add(1, gecko, x_m=1.0, y_m=0.0)
        _spoil(arena.world, arena.robots[1].body.body_id, reason)
        failed = []
        for _ in range(SETTINGS.controls_per_check):
            failed = failed or arena.step()  # the first step that flags a robot
    assert failed == [(1, reason)]


def test_a_robot_state_written_into_another_world_reads_back_the_same(gecko: BodyPlan) -> None:
    with Simulation(gecko, SETTINGS) as simulation:
        simulation.run(_controller(gecko), 0.3)
        state = read_robot_state(simulation.world, simulation.body)
    with World(SETTINGS.world, timestep_s=SETTINGS.timestep_s) as world:
        body = build_body(world, gecko, position_gain=SETTINGS.position_gain)
        assert read_robot_state(world, body) != state
        write_robot_state(world, body, state)
        back = read_robot_state(world, body)
    assert replace(back, base_orientation_xyzw=state.base_orientation_xyzw) == state
    # PyBullet renormalizes the quaternion it is given: equal to the last bits or so
    np.testing.assert_allclose(back.base_orientation_xyzw, state.base_orientation_xyzw,
                               rtol=0.0, atol=1e-15)
