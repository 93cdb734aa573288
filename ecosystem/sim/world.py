"""A PyBullet world: one private DIRECT client with a flat ground plane.

Every :class:`World` owns its own physics client (``pybullet.connect(pybullet.DIRECT)``): there is
no GUI and no shared global client, so several worlds can live in one process and each call names
its client with ``physicsClientId``. :meth:`World.reset` empties the world (``resetSimulation``)
and sets it up again exactly as a fresh one, so a process can reuse one World for many episodes
and get bit-identical results to fresh worlds. A World that is dropped without
:meth:`World.close` (a worker thread's kept world when the thread ends) disconnects its client
when it is garbage collected, or at the interpreter's exit.

Contact model (Bullet's): the friction of a contact is the product of the two bodies' lateral
friction coefficients. The ground has ``ground_friction`` and :mod:`ecosystem.sim.build` gives
every link of a robot :data:`BODY_FRICTION` = 1.0, so robot-ground contacts have exactly
``ground_friction``. Restitution is zero (no bouncing); rolling and spinning friction are zero.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from types import ModuleType, TracebackType
from typing import Any

from ecosystem.sim.errors import SimError
from ecosystem.sim.pybullet_quiet import import_pybullet

BODY_FRICTION = 1.0
"""Lateral friction coefficient of every robot link (so contact friction = ground friction)."""


@dataclass(frozen=True, kw_only=True)
class WorldSettings:
    """Physical constants of the world.

    * ``gravity_m_s2``: magnitude of gravity along -z (m/s^2).
    * ``ground_friction``: Coulomb (lateral) friction coefficient of the ground plane; rubber-like
      servo feet on a floor, as RoboGen's and Revolve2's default of 1.0.
    * ``solver_iterations``: Bullet's constraint solver iterations per step (its default, 50).
    * ``linear_damping`` / ``angular_damping``: Bullet's per-link velocity damping (its defaults,
      0.04 1/s; a little drag that keeps resting bodies quiet).
    """

    gravity_m_s2: float = 9.81
    ground_friction: float = 1.0
    solver_iterations: int = 50
    linear_damping: float = 0.04
    angular_damping: float = 0.04

    def __post_init__(self) -> None:
        if not self.gravity_m_s2 >= 0.0:
            raise SimError(f"WorldSettings.gravity_m_s2 must be >= 0, got {self.gravity_m_s2}")
        if not self.ground_friction >= 0.0:
            raise SimError(
                f"WorldSettings.ground_friction must be >= 0, got {self.ground_friction}"
            )
        if self.solver_iterations < 1:
            raise SimError(
                f"WorldSettings.solver_iterations must be >= 1, got {self.solver_iterations}"
            )
        if not (self.linear_damping >= 0.0 and self.angular_damping >= 0.0):
            raise SimError("WorldSettings damping must be >= 0")


class World:
    """One PyBullet DIRECT client with gravity, a timestep and a ground plane at z = 0.

    Use as a context manager (or call :meth:`close`). ``timestep_s`` is the physics step.
    """

    def __init__(self, settings: WorldSettings | None = None, *, timestep_s: float = 1.0 / 240.0):
        if not timestep_s > 0.0:
            raise SimError(f"World timestep_s must be > 0, got {timestep_s}")
        self.settings = settings if settings is not None else WorldSettings()
        self.timestep_s = float(timestep_s)
        self.pybullet: ModuleType = import_pybullet()
        self.client: int = self.pybullet.connect(self.pybullet.DIRECT)
        if self.client < 0:
            raise RuntimeError("pybullet could not open a DIRECT client")
        self.ground_id: int = -1
        self._finalizer = weakref.finalize(self, _disconnect, self.pybullet, self.client)
        self._set_up()

    def reset(
        self, *, settings: WorldSettings | None = None, timestep_s: float | None = None
    ) -> None:
        """Remove every body and constraint and set the world up as new (``resetSimulation``).

        ``settings`` and ``timestep_s`` replace the current ones when given.
        """
        self._check_open()
        if settings is not None:
            self.settings = settings
        if timestep_s is not None:
            if not timestep_s > 0.0:
                raise SimError(f"World timestep_s must be > 0, got {timestep_s}")
            self.timestep_s = float(timestep_s)
        self.pybullet.resetSimulation(physicsClientId=self.client)
        self._set_up()

    def call(self, function_name: str, *args: Any, **kwargs: Any) -> Any:
        """Call ``pybullet.<function_name>`` on this world's client."""
        self._check_open()
        return getattr(self.pybullet, function_name)(*args, physicsClientId=self.client, **kwargs)

    def step(self, steps: int = 1) -> None:
        """Advance the physics by ``steps`` timesteps."""
        step_simulation = self.pybullet.stepSimulation
        client = self.client
        for _ in range(steps):
            step_simulation(physicsClientId=client)

    @property
    def is_open(self) -> bool:
        return self._finalizer.alive

    def close(self) -> None:
        """Disconnect the client; safe to call twice."""
        self._finalizer()

    def __enter__(self) -> World:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()

    def _check_open(self) -> None:
        if not self.is_open:
            raise RuntimeError("this World is closed")

    def _set_up(self) -> None:
        pb, client, settings = self.pybullet, self.client, self.settings
        pb.setPhysicsEngineParameter(
            fixedTimeStep=self.timestep_s,
            numSubSteps=0,
            numSolverIterations=settings.solver_iterations,
            deterministicOverlappingPairs=1,
            physicsClientId=client,
        )
        pb.setGravity(0.0, 0.0, -settings.gravity_m_s2, physicsClientId=client)
        plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=client)
        self.ground_id = pb.createMultiBody(
            baseMass=0.0, baseCollisionShapeIndex=plane, physicsClientId=client
        )
        pb.changeDynamics(
            self.ground_id,
            -1,
            lateralFriction=settings.ground_friction,
            restitution=0.0,
            rollingFriction=0.0,
            spinningFriction=0.0,
            physicsClientId=client,
        )


def _disconnect(pybullet: ModuleType, client: int) -> None:
    """Disconnect ``client`` if it is still connected."""
    if pybullet.isConnected(physicsClientId=client):
        pybullet.disconnect(physicsClientId=client)


__all__ = ["BODY_FRICTION", "World", "WorldSettings"]
