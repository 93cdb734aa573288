"""Benchmark: one gecko episode with the CPG brain against raw PyBullet stepping.

    python benchmarks/bench_episode.py [--body gecko] [--brain cpg] [--seconds 30] [--repeats 5]
                                       [--solver-iterations 50] [--blas-threads 1]
                                       [--keep-freed-memory] [--json]

What is timed (median over ``--repeats``, one process, one core; wall-clock and process CPU time,
which stays meaningful when other processes load the machine):

* ``episode``: ``run_episode`` as a lone call runs it (new World, build, settle, controller at
  60 Hz, state reads, validity checks, sampling at 10 Hz).
* ``episode, reused world``: the same in one World that every episode resets, as an infancy's
  episodes in one process run (``ecosystem.life.batch_evaluator``): no physics client to open.
* ``loop``: only ``Simulation.run`` (the per-step loop), after build and settle.
* ``replay loop``: the loop with a controller that returns those precomputed targets: our loop's
  own cost without the brain's.
* ``raw``: the physical limit. The same body, built and settled the same way, is stepped with the
  very joint targets the controller produced (precomputed lists), set once per control step with
  ``setJointMotorControlArray`` and nothing else in Python: the physics does identical work.
* ``controller``: the brain's ``control`` calls alone (same number, synthetic sensors).

``--blas-threads`` limits numpy's and scipy's BLAS (threadpoolctl) for the whole measurement:
1 (default) is how the project runs every episode (its worker processes, and commands that run
episodes themselves, use one BLAS thread: ``ecosystem/runs/worker_start.py``); 0 leaves BLAS as
it loads (one thread per core), as a bare ``run_episode`` call in a fresh interpreter has it.

``--keep-freed-memory`` sets the allocator as ``tol``'s processes and workers have it
(``ecosystem/sim/allocator.py``): a closed world's memory is kept for the next, so a fresh world
no longer faults its pages in again, and most of what a reused world saves is gone.

``sim loop overhead`` = replay loop / raw loop - 1 is what our Python adds (target <= 10 %);
with the real brain the brain's own cost comes on top (numpy calls run cache-cold between physics
steps, so a brain costs several times more inside the loop than when timed alone). Revolve2
1.2.4 (MuJoCo) needs about 1.05 s per 30 s gecko episode on one core of this machine type
(``../shared/STACK.md``); the target is at most half of that.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from collections.abc import Callable
from contextlib import nullcontext
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from anywhere, no install

from bodies.library import reference_plan
from brains import make_brain
from brains.base import Sensors
from ecosystem.sim.build import build_body
from ecosystem.sim.episode import EpisodeSettings, Simulation, run_episode
from ecosystem.sim.world import World, WorldSettings

REVOLVE2_GECKO_30S_WALL_S = 1.05


class Clock:
    """Wall and process-CPU time of a block (CPU time is robust to other processes' load)."""

    def __enter__(self) -> Clock:
        self.wall, self.cpu = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc: object) -> None:
        self.wall, self.cpu = time.perf_counter() - self.wall, time.process_time() - self.cpu


def controller_targets(
    plan: Any, make_controller: Callable[[], Any], settings: EpisodeSettings
) -> np.ndarray:
    """Every control step's targets (n_control, J), from an episode sampled at the control rate."""
    every_step = replace(settings, sample_hz=settings.control_hz)
    return run_episode(plan, make_controller(), every_step).joint_targets_rad[:-1].copy()


class Replay:
    """A controller that costs (almost) nothing: it returns precomputed targets."""

    def __init__(self, targets: np.ndarray):
        self.targets, self.step = targets, 0

    def control(self, dt_s: float, sensors: Sensors) -> np.ndarray:
        row = self.targets[self.step]
        self.step += 1
        return row


def time_raw(
    plan: Any, targets: list[list[float]], settings: EpisodeSettings
) -> tuple[Clock, Clock]:
    """(whole raw episode, loop only): build, settle, then replay precomputed targets."""
    with Clock() as whole, World(settings.world, timestep_s=settings.timestep_s) as world:
        body = build_body(world, plan)
        world.step(settings.settle_steps)
        pb, client, body_id = world.pybullet, world.client, body.body_id
        joints, forces = list(body.joint_indices), list(body.max_torques_nm)
        gains = [settings.position_gain] * len(joints)
        send, step, mode = pb.setJointMotorControlArray, pb.stepSimulation, pb.POSITION_CONTROL
        with Clock() as loop:
            for row in targets:
                send(body_id, joints, mode, targetPositions=row, forces=forces,
                     positionGains=gains, physicsClientId=client)
                for _ in range(settings.steps_per_control):
                    step(physicsClientId=client)
    return whole, loop


def time_loop(plan: Any, make_controller: Callable[[], Any], settings: EpisodeSettings) -> Clock:
    with Simulation(plan, settings) as simulation:
        controller = make_controller()
        with Clock() as loop:
            simulation.run(controller)
    return loop


def time_episode(
    plan: Any, make_controller: Callable[[], Any], settings: EpisodeSettings,
    world: World | None = None,
) -> Clock:
    with Clock() as episode:
        run_episode(plan, make_controller(), settings, world=world)
    return episode


def time_controller(make_controller: Callable[[], Any], n_joints: int, steps: int) -> Clock:
    controller = make_controller()
    sensors = Sensors(time_s=0.0, joint_angles_rad=np.zeros(n_joints),
                      joint_velocities_rad_s=np.zeros(n_joints))
    with Clock() as clock:
        for _ in range(steps):
            controller.control(1 / 60, sensors)
    return clock


def run(
    body: str, brain_name: str, seconds: float, repeats: int, solver_iterations: int = 50
) -> dict[str, Any]:
    """Median timings; the four measurements alternate so that load changes hit all alike."""
    plan = reference_plan(body)
    brain = make_brain(brain_name, plan)
    parameters = brain.initial_parameters(np.random.default_rng(1))

    def make_controller() -> Any:
        return brain.controller(parameters)

    settings = EpisodeSettings(
        seconds=seconds, world=WorldSettings(solver_iterations=solver_iterations)
    )
    targets = controller_targets(plan, make_controller, settings)
    rows = [row.tolist() for row in targets]
    names = ("episode", "episode_reused_world", "loop", "replay_loop", "raw", "raw_loop", "brain")
    clocks: dict[str, list[Clock]] = {k: [] for k in names}
    shared = World(settings.world, timestep_s=settings.timestep_s)
    for _ in range(repeats):
        clocks["episode"].append(time_episode(plan, make_controller, settings))
        clocks["episode_reused_world"].append(
            time_episode(plan, make_controller, settings, world=shared))
        clocks["loop"].append(time_loop(plan, make_controller, settings))
        clocks["replay_loop"].append(time_loop(plan, lambda: Replay(targets), settings))
        raw, raw_loop = time_raw(plan, rows, settings)
        clocks["raw"].append(raw)
        clocks["raw_loop"].append(raw_loop)
        clocks["brain"].append(time_controller(make_controller, len(plan.active_joints),
                                               len(targets)))
    shared.close()
    wall = {k: statistics.median(c.wall for c in v) for k, v in clocks.items()}
    cpu = {k: statistics.median(c.cpu for c in v) for k, v in clocks.items()}
    best = {k: min(c.cpu for c in v) for k, v in clocks.items()}
    revolve2_s = REVOLVE2_GECKO_30S_WALL_S * seconds / 30.0
    return {
        "body": body,
        "brain": brain_name,
        "seconds": seconds,
        "repeats": repeats,
        "solver_iterations": solver_iterations,
        "wall_s": wall,
        "cpu_s": cpu,
        "simulated_s_per_wall_s": seconds / wall["episode"],
        "episode_over_raw_wall": wall["episode"] / wall["raw"],
        "episode_over_raw_cpu": cpu["episode"] / cpu["raw"],
        "loop_overhead_wall": wall["loop"] / wall["raw_loop"] - 1.0,
        "loop_overhead_cpu": cpu["loop"] / cpu["raw_loop"] - 1.0,
        "cpu_min_s": best,
        "loop_overhead_cpu_min": best["loop"] / best["raw_loop"] - 1.0,
        "sim_overhead_cpu": cpu["replay_loop"] / cpu["raw_loop"] - 1.0,
        "sim_overhead_cpu_min": best["replay_loop"] / best["raw_loop"] - 1.0,
        "brain_share_cpu": cpu["brain"] / cpu["raw_loop"],
        "brain_in_loop_share_cpu_min": (best["loop"] - best["replay_loop"]) / best["raw_loop"],
        "revolve2_wall_s": revolve2_s,
        "episode_over_revolve2_wall": wall["episode"] / revolve2_s,
        "episode_over_revolve2_cpu": cpu["episode"] / revolve2_s,
        "load_average_1min": os.getloadavg()[0],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--body", default="gecko")
    parser.add_argument("--brain", default="cpg")
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--solver-iterations", type=int, default=50,
                        help="Bullet solver iterations (WorldSettings default 50)")
    parser.add_argument("--blas-threads", type=int, default=1,
                        help="BLAS threads for the measurement (0: as loaded; default 1, as "
                        "the project runs episodes)")
    parser.add_argument("--keep-freed-memory", action="store_true",
                        help="keep closed worlds' memory, as tol's processes do")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    if args.keep_freed_memory:
        from ecosystem.sim.allocator import keep_freed_memory

        keep_freed_memory()
    limit = threadpool_limits(limits=args.blas_threads) if args.blas_threads > 0 else nullcontext()
    with limit:
        result = run(args.body, args.brain, args.seconds, args.repeats, args.solver_iterations)
    result["blas_threads"] = args.blas_threads
    result["keep_freed_memory"] = args.keep_freed_memory
    if args.json:
        print(json.dumps(result, indent=2))
        return
    wall, cpu = result["wall_s"], result["cpu_s"]
    threads = args.blas_threads or "as loaded"
    print(f"{args.body} + {args.brain}, {args.seconds:g} s episode, median of {args.repeats}, "
          f"{args.solver_iterations} solver iterations, BLAS threads {threads} "
          f"(load average {result['load_average_1min']:.1f})")
    best = result["cpu_min_s"]
    print("                           wall s    cpu s  cpu min s")
    for key, label in (("episode", "episode (run_episode)"),
                       ("episode_reused_world", "episode, reused world"),
                       ("raw", "raw PyBullet episode"),
                       ("loop", "our loop only"), ("replay_loop", "our loop, replayed brain"),
                       ("raw_loop", "raw loop only"),
                       ("brain", "brain.control calls")):
        print(f"  {label:24s} {wall[key]:7.3f}  {cpu[key]:7.3f}  {best[key]:7.3f}")
    print(f"  simulated s per wall s   {result['simulated_s_per_wall_s']:.1f}")
    print(f"  episode / raw episode    {result['episode_over_raw_wall']:.3f} wall, "
          f"{result['episode_over_raw_cpu']:.3f} cpu")
    print(f"  sim loop over raw loop   {100 * result['sim_overhead_cpu']:+.1f} % cpu, "
          f"{100 * result['sim_overhead_cpu_min']:+.1f} % cpu min (brain replaced by a replay)")
    print(f"  with the {args.brain} brain       {100 * result['loop_overhead_wall']:+.1f} % wall, "
          f"{100 * result['loop_overhead_cpu']:+.1f} % cpu, "
          f"{100 * result['loop_overhead_cpu_min']:+.1f} % cpu min; the brain costs "
          f"{100 * result['brain_in_loop_share_cpu_min']:.1f} % in the loop, "
          f"{100 * result['brain_share_cpu']:.1f} % when timed alone")
    print(f"  vs Revolve2 ({result['revolve2_wall_s']:.2f} s)   "
          f"{result['episode_over_revolve2_wall']:.2f}x wall, "
          f"{result['episode_over_revolve2_cpu']:.2f}x cpu")


if __name__ == "__main__":
    main()
