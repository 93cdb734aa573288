"""World: a private DIRECT client, gravity, timestep, ground friction, clean close and reset."""

from __future__ import annotations

import gc
import subprocess
import sys

import pytest

from ecosystem.sim.errors import SimError
from ecosystem.sim.world import World, WorldSettings


def test_world_owns_a_private_client_with_documented_physics() -> None:
    settings = WorldSettings(gravity_m_s2=9.5, ground_friction=0.7)
    with World(settings, timestep_s=1 / 200) as world, World() as other:
        assert world.client != other.client
        params = world.call("getPhysicsEngineParameters")
        assert params["fixedTimeStep"] == pytest.approx(1 / 200)
        assert params["gravityAccelerationZ"] == pytest.approx(-9.5)
        assert world.call("getDynamicsInfo", world.ground_id, -1)[1] == pytest.approx(0.7)
        assert world.call("getNumBodies") == 1  # the ground only
        world.reset(timestep_s=1 / 240)
        assert world.call("getNumBodies") == 1
        assert world.call("getPhysicsEngineParameters")["fixedTimeStep"] == pytest.approx(1 / 240)
    pybullet = world.pybullet
    assert not pybullet.isConnected(physicsClientId=world.client)
    assert not world.is_open
    world.close()  # twice is fine
    with pytest.raises(RuntimeError, match="closed"):
        world.call("getNumBodies")


def test_bad_world_settings_name_the_field() -> None:
    with pytest.raises(SimError, match="ground_friction"):
        WorldSettings(ground_friction=-1.0)
    with pytest.raises(SimError, match="timestep_s"):
        World(timestep_s=0.0)


def test_quiet_import_keeps_stdout_clean() -> None:
    code = (
        "from ecosystem.sim.pybullet_quiet import import_pybullet\n"
        "p = import_pybullet()\n"
        "print('only this', p.DIRECT)\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60
    )
    assert result.stdout == "only this 2\n"
    assert "build time" not in result.stderr


def test_a_world_dropped_without_close_disconnects_its_client() -> None:
    world = World()
    pybullet, client = world.pybullet, world.client
    assert pybullet.isConnected(physicsClientId=client)
    del world
    gc.collect()
    assert not pybullet.isConnected(physicsClientId=client)
