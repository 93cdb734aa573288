"""Benchmark: many robots in one arena against lone episodes of the same robots.

    python benchmarks/bench_arena.py [--robots 10 30 50] [--seconds 20] [--curve 1 5 10 20 30 40 50]
                                     [--png benchmarks/results/arena_scaling.png] [--json]

One process, one core (BLAS threads limited to one), process CPU time (robust to other load).
Geckos are placed at random at least 1 m apart (base to base), each with its own random CPG
brain; the modes below use the very same places. For every robot count:

* ``arena``: the whole arena engine (:class:`ecosystem.life.arena.engine.Arena`, central scheme
  with no insertion during the measurement): PyBullet, every robot's brain, its RL PoWER
  infancy on 4-s windows, the validity checks, the census and the event bookkeeping (no store,
  no recording), for ``--seconds`` of simulated time after the newborns settle;
* ``bare``: the same robots in a bare :class:`~ecosystem.sim.arena.ArenaWorld` with fixed
  controllers (the world's own loop, no learning or bookkeeping);
* ``raw``: PyBullet alone: the same bodies stepped with sinusoid targets sent by one
  ``setJointMotorControlArray`` per robot per control step (the physical limit of a shared world);
* ``lone``: one lone episode per robot (``run_episode`` of the same body and brain, same
  duration), summed: what the same robots cost each in its own world.

Reported: CPU per robot per simulated second, each mode's ratio to ``lone``, and the arena's real
time factor. ``--curve`` times one control step of the bare world against the robot count (the
broad phase keeps it near linear) and writes a PNG.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from anywhere, no install

from bodies.library import reference_plan
from brains import make_brain
from ecosystem.experiment.arena_config import ArenaConfig, with_arena_overrides
from ecosystem.life.arena.engine import Arena, arena_settings
from ecosystem.sim.arena import ArenaSettings, ArenaWorld
from ecosystem.sim.episode import EpisodeSettings, run_episode

SPACING_M = 1.0


def placement_radius_m(n: int) -> float:
    """A disc with room for ``n`` robots ``SPACING_M`` apart (a third of it free)."""
    return math.sqrt(1.5 * n / math.pi) * SPACING_M + 0.5


def arena_size_m(n: int) -> float:
    return 2.0 * placement_radius_m(n) + 2.0


def cpu(block: Any) -> float:
    started = time.process_time()
    block()
    return time.process_time() - started


def arena_config(n: int, seconds: float) -> ArenaConfig:
    return with_arena_overrides(ArenaConfig(), {
        "arena.founder_body": "gecko", "arena.initial_population": n,
        "arena.max_population": n, "arena.size_m": arena_size_m(n),
        "arena.spawn_clearance_m": SPACING_M,
        "arena.checkpoint_interval_s": 10 * seconds + 60.0,
        "central.insertion_interval_s": 10 * seconds + 60.0,
        "central.placement_radius_m": placement_radius_m(n),
        "recording.rrd": False,
    })


def time_arena(n: int, seconds: float) -> tuple[float, Arena]:
    arena = Arena.new(arena_config(n, seconds))
    settle = arena.config.arena.settle_s
    return cpu(lambda: arena.run(until_s=settle + seconds)), arena


def positions(arena: Arena) -> list[tuple[float, float]]:
    """Where the arena placed its robots (the other modes use the same places)."""
    xy = arena.world.positions_xy(sorted(arena.residents))
    return [(float(x), float(y)) for x, y in xy]


def controllers(arena: Arena) -> list[Any]:
    return [arena.residents[k].brain.controller_for(arena.residents[k].born_candidate)
            for k in sorted(arena.residents)]


def time_bare(arena: Arena, seconds: float) -> float:
    settings = arena_settings(arena.config)
    plan = reference_plan("gecko")
    with ArenaWorld(settings) as world:
        for key, ((x, y), controller) in enumerate(zip(positions(arena), controllers(arena),
                                                       strict=True)):
            world.add(key, plan, x_m=x, y_m=y)
            world.set_controller(key, controller)
        steps = round((settings.episode.settle_s + seconds) / settings.episode.control_period_s)
        return cpu(lambda: [world.step() for _ in range(steps)])


def time_raw(places: list[tuple[float, float]], seconds: float, settings: ArenaSettings) -> float:
    plan = reference_plan("gecko")
    with ArenaWorld(settings) as world:
        for key, (x, y) in enumerate(places):
            world.add(key, plan, x_m=x, y_m=y)
        pb, client, episode = world.world.pybullet, world.world.client, settings.episode
        bodies = [(r.body.body_id, list(r.body.joint_indices), list(r.body.max_torques_nm))
                  for r in world.robots.values()]
        steps = round((episode.settle_s + seconds) / episode.control_period_s)
        period = episode.control_period_s

        def loop() -> None:
            for i in range(steps):
                for body, joints, forces in bodies:
                    targets = [0.5 * math.sin(2.0 * math.pi * i * period + j)
                               for j in range(len(joints))]
                    pb.setJointMotorControlArray(body, joints, pb.POSITION_CONTROL,
                                                 targetPositions=targets, forces=forces,
                                                 physicsClientId=client)
                for _ in range(episode.steps_per_control):
                    pb.stepSimulation(physicsClientId=client)

        return cpu(loop)


def time_lone(arena: Arena, seconds: float) -> float:
    plan = reference_plan("gecko")
    episode = replace(arena_settings(arena.config).episode, seconds=seconds, sample_hz=10.0)
    return sum(cpu(lambda c=c: run_episode(plan, c, episode)) for c in controllers(arena))


def measure(n: int, seconds: float) -> dict[str, float]:
    arena_cpu, arena = time_arena(n, seconds)
    settings = arena_settings(arena.config)
    bare_cpu = time_bare(arena, seconds)
    raw_cpu = time_raw(positions(arena), seconds, settings)
    lone_cpu = time_lone(arena, seconds)
    alive = len(arena.residents)
    arena.close()
    simulated = settings.episode.settle_s + seconds
    per = alive * simulated
    return {
        "robots": n,
        "alive_at_end": alive,
        "simulated_s": simulated,
        "lone_cpu_ms_per_robot_s": 1000 * lone_cpu / per,
        "arena_cpu_ms_per_robot_s": 1000 * arena_cpu / per,
        "bare_cpu_ms_per_robot_s": 1000 * bare_cpu / per,
        "raw_cpu_ms_per_robot_s": 1000 * raw_cpu / per,
        "arena_vs_lone": arena_cpu / lone_cpu,
        "bare_vs_lone": bare_cpu / lone_cpu,
        "raw_vs_lone": raw_cpu / lone_cpu,
        "arena_real_time_factor": simulated / arena_cpu,
    }


def step_curve(counts: list[int], steps: int = 300) -> list[dict[str, float]]:
    """CPU (ms) of one control step of a bare world with CPG geckos, against the count."""
    plan = reference_plan("gecko")
    spec = make_brain("cpg", plan)
    curve = []
    for n in counts:
        settings = ArenaSettings(size_m=arena_size_m(n), episode=EpisodeSettings(settle_s=0.0))
        side = math.ceil(math.sqrt(n))
        grid = [((i % side - 0.5 * (side - 1)) * SPACING_M, (i // side - 0.5 * (side - 1))
                 * SPACING_M) for i in range(n)]
        with ArenaWorld(settings) as world:
            for key, (x, y) in enumerate(grid):
                world.add(key, plan, x_m=x, y_m=y)
                world.set_controller(key, spec.controller(
                    spec.initial_parameters(np.random.default_rng(key))))
            for _ in range(60):
                world.step()
            used = cpu(lambda: [world.step() for _ in range(steps)])
        curve.append({"robots": n, "cpu_ms_per_step": 1000 * used / steps})
    return curve


def plot_curve(curve: list[dict[str, float]], png: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = np.array([c["robots"] for c in curve], dtype=float)
    ms = np.array([c["cpu_ms_per_step"] for c in curve])
    slope = float(np.sum(n * ms) / np.sum(n * n))
    figure, axes = plt.subplots(figsize=(5.5, 3.8))
    axes.plot(n, ms, "o-", label="arena world (CPG geckos)")
    axes.plot(n, slope * n, "--", color="grey", label=f"linear, {slope:.3f} ms per robot")
    axes.set_xlabel("robots in the arena")
    axes.set_ylabel("CPU per control step (ms)")
    axes.set_title("Cost of one 1/60-s control step")
    axes.legend()
    figure.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(png, dpi=120)
    plt.close(figure)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--robots", type=int, nargs="+", default=[10, 30, 50])
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--curve", type=int, nargs="*", default=[1, 5, 10, 20, 30, 40, 50])
    parser.add_argument("--png", type=Path, default=Path("benchmarks/results/arena_scaling.png"))
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    with threadpool_limits(limits=1):
        rows = [measure(n, args.seconds) for n in args.robots]
        curve = step_curve(args.curve) if args.curve else []
    if curve:
        plot_curve(curve, args.png)
    if args.json:
        print(json.dumps({"rows": rows, "curve": curve}, indent=1))
        return
    print("robots  lone ms/robot-s  arena (x lone)  bare (x lone)  raw (x lone)  arena x real time")
    for r in rows:
        print(f"{r['robots']:>6}  {r['lone_cpu_ms_per_robot_s']:>15.2f}  "
              f"{r['arena_cpu_ms_per_robot_s']:>6.2f} ({r['arena_vs_lone']:.2f}x)  "
              f"{r['bare_cpu_ms_per_robot_s']:>6.2f} ({r['bare_vs_lone']:.2f}x)  "
              f"{r['raw_cpu_ms_per_robot_s']:>5.2f} ({r['raw_vs_lone']:.2f}x)  "
              f"{r['arena_real_time_factor']:>8.2f}")
    for c in curve:
        print(f"step cost at {c['robots']:>3} robots: {c['cpu_ms_per_step']:.2f} ms")


if __name__ == "__main__":
    main()
