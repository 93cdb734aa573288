"""The arena world: many robots in one PyBullet world, placement, failure flags, checkpoints."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from bodies.library import reference_plan
from brains import make_brain
from ecosystem.sim.arena import ArenaSettings, ArenaWorld
from ecosystem.sim.errors import SimError
from ecosystem.sim.validity import TIPPED


def _gecko_world(n: int, seed: int = 0) -> ArenaWorld:
    plan = reference_plan("gecko")
    spec = make_brain("cpg", plan)
    world = ArenaWorld(ArenaSettings())
    for key in range(n):
        world.add(key, plan, x_m=-2.0 + key * 1.0, y_m=0.5 * (key % 2), yaw_rad=0.7 * key)
        params = spec.initial_parameters(np.random.default_rng(seed + key))
        world.set_controller(key, spec.controller(params))
    return world


def _run(world: ArenaWorld, steps: int) -> list[tuple[int, str]]:
    failed = []
    for _ in range(steps):
        failed.extend(world.step())
    return failed


def test_robots_are_placed_where_asked_and_walk_independently() -> None:
    with _gecko_world(3) as world:
        start = world.positions_xy([0, 1, 2])
        np.testing.assert_allclose(start[:, 0], [-2.0, -1.0, 0.0], atol=0.15)
        assert not _run(world, 600)  # 10 s
        moved = np.hypot(*(world.positions_xy([0, 1, 2]) - start).T)
        assert np.all(moved > 0.01)
        assert len(set(np.round(moved, 6))) == 3  # each its own brain and gait


def test_a_robot_that_settles_holds_still_until_its_controller_runs() -> None:
    plan = reference_plan("gecko")
    with ArenaWorld(ArenaSettings()) as world:
        world.add(0, plan, x_m=0.0, y_m=0.0)
        _run(world, 60)
        start = world.positions_xy([0])
        _run(world, 300)
        assert float(np.hypot(*(world.positions_xy([0]) - start).T)[0]) < 1e-3


def test_the_walls_keep_robots_inside() -> None:
    plan = reference_plan("gecko")
    settings = ArenaSettings(size_m=2.0)
    with ArenaWorld(settings) as world:
        world.add(0, plan, x_m=0.6, y_m=0.0)
        body = world.robots[0].body.body_id
        world.world.call("resetBaseVelocity", body, [3.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        _run(world, 120)
        x = world.positions_xy([0])[0, 0]
        assert x < 1.0


def test_placement_outside_the_walls_and_duplicate_keys_are_errors() -> None:
    plan = reference_plan("gecko")
    with ArenaWorld(ArenaSettings(size_m=4.0)) as world:
        with pytest.raises(SimError, match="outside the arena"):
            world.add(0, plan, x_m=2.5, y_m=0.0)
        world.add(0, plan, x_m=0.0, y_m=0.0)
        with pytest.raises(SimError, match="already has a robot 0"):
            world.add(0, plan, x_m=1.0, y_m=0.0)


def test_an_upside_down_robot_is_flagged_as_tipped() -> None:
    plan = reference_plan("gecko")
    with ArenaWorld(ArenaSettings(tipped_s=0.5)) as world:
        world.add(0, plan, x_m=0.0, y_m=0.0)
        world.add(1, plan, x_m=1.5, y_m=0.0)
        body = world.robots[0].body.body_id
        position, _ = world.world.call("getBasePositionAndOrientation", body)
        world.world.call("resetBasePositionAndOrientation", body,
                         [position[0], position[1], 0.3], [1.0, 0.0, 0.0, 0.0])
        failed = _run(world, 120)
        assert (0, TIPPED) in failed
        assert all(key == 0 for key, _ in failed)


def test_a_flung_robot_is_flagged_and_removing_it_leaves_the_others() -> None:
    with _gecko_world(2) as world:
        body = world.robots[1].body.body_id
        world.world.call("resetBaseVelocity", body, [0.0, 0.0, 40.0], [0.0, 0.0, 0.0])
        failed = _run(world, 12)
        assert failed and failed[0] == (1, "flung")
        world.remove(1)
        assert list(world.robots) == [0]
        assert not _run(world, 60)


def test_a_restored_snapshot_continues_identically_in_any_world() -> None:
    with _gecko_world(4) as world:
        _run(world, 300)
        blob = pickle.dumps(world.snapshot())
        world.restore(pickle.loads(blob))
        _run(world, 300)
        here = world.positions_xy(sorted(world.robots))
        clocks = [world.robots[k].clock_s for k in sorted(world.robots)]
    with ArenaWorld(ArenaSettings()) as other:
        other.restore(pickle.loads(blob))
        assert math.isclose(other.time_s, 5.0)
        _run(other, 300)
        np.testing.assert_array_equal(other.positions_xy(sorted(other.robots)), here)
        assert [other.robots[k].clock_s for k in sorted(other.robots)] == clocks


def test_link_poses_start_at_the_development_pose_moved_to_the_placement() -> None:
    plan = reference_plan("gecko")
    with ArenaWorld(ArenaSettings()) as world:
        world.add(0, plan, x_m=1.0, y_m=-1.0, yaw_rad=0.0)
        poses = world.link_poses(0)
        assert poses.shape == (len(plan.links), 7)
        np.testing.assert_allclose(np.linalg.norm(poses[:, 3:], axis=1), 1.0, atol=1e-9)
        np.testing.assert_allclose(poses[:, 3:], [[0, 0, 0, 1]] * len(plan.links), atol=1e-6)


def test_bad_settings_name_the_field() -> None:
    with pytest.raises(SimError, match="size_m"):
        ArenaSettings(size_m=0.0)
    with pytest.raises(SimError, match="tipped_s"):
        ArenaSettings(tipped_s=-1.0)
