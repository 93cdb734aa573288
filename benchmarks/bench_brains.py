"""Brain benchmarks: the cost of ``Controller.control`` and what untrained brains do in physics.

    python benchmarks/bench_brains.py                 # control() cost, gecko spider snake
    python benchmarks/bench_brains.py --episodes 30   # + speed of initial brains, 30 s episodes

Control cost: per body and brain, the parameter count and the median and best of 7 repeats of
2,000 ``control(1/60, sensors)`` calls, in microseconds (no physics; the brain's own cost).

Episodes: for gecko and spider, every direct brain (and the CPPN brains with a random CPPN) run
with the deterministic ``initial_parameters()`` and with ``initial_parameters(rng)`` for seeds
0-4; speed in cm/s (paper 001's R) of one ``run_episode`` each with default settings.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import timeit
from functools import partial
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bodies.library import reference_plan
from bodies.plan import BodyPlan
from brains import BRAIN_NAMES, make_brain
from brains.base import Controller, Sensors
from brains.cppn_mapping import CppnBrain

CALLS = 2000
REPEATS = 7
SEEDS = (0, 1, 2, 3, 4)


def control_cost(bodies: list[str]) -> None:
    header = ("body", "brain", "joints", "params", "median_us", "best_us")
    print("{:8s} {:12s} {:>6s} {:>6s} {:>9s} {:>8s}".format(*header))
    for body in bodies:
        plan = reference_plan(body)
        n = len(plan.active_joints)
        sensors = Sensors(
            time_s=0.0, joint_angles_rad=np.full(n, 0.1), joint_velocities_rad_s=np.zeros(n)
        )
        for name in BRAIN_NAMES:
            spec = make_brain(name, plan)
            controller = spec.controller(spec.initial_parameters(np.random.default_rng(0)))
            controller.control(1 / 60, sensors)
            step = partial(controller.control, 1 / 60, sensors)
            times = timeit.repeat(step, number=CALLS, repeat=REPEATS)
            per_call = [t / CALLS * 1e6 for t in times]
            print(
                f"{body:8s} {name:12s} {n:6d} {spec.n_parameters:6d} "
                f"{statistics.median(per_call):9.1f} {min(per_call):8.1f}"
            )


def _controllers(name: str, plan: BodyPlan) -> list[tuple[str, Controller]]:
    spec = make_brain(name, plan)
    if isinstance(spec, CppnBrain):
        return [
            (f"cppn{s}", spec.controller_for(spec.random_genome(np.random.default_rng(s))))
            for s in SEEDS
        ]
    runs = [("default", spec.controller(spec.initial_parameters()))]
    runs += [
        (f"rng{s}", spec.controller(spec.initial_parameters(np.random.default_rng(s))))
        for s in SEEDS
    ]
    return runs


def initial_speeds(seconds: float) -> None:
    from ecosystem.sim.episode import EpisodeSettings, run_episode

    settings = EpisodeSettings(seconds=seconds)
    print(f"\nspeed_cm_s of initial brains, {seconds:g} s episodes")
    for body in ("gecko", "spider"):
        plan = reference_plan(body)
        for name in BRAIN_NAMES:
            cells = []
            for label, controller in _controllers(name, plan):
                outcome = run_episode(plan, controller, settings)
                flag = "" if outcome.reason == "ok" else f"({outcome.reason})"
                cells.append(f"{label}={outcome.terms['speed_cm_s']:.2f}{flag}")
            print(f"{body:8s} {name:12s} " + " ".join(cells), flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bodies", nargs="*", default=["gecko", "spider", "snake"])
    parser.add_argument("--episodes", type=float, default=0.0, metavar="SECONDS")
    args = parser.parse_args()
    control_cost(args.bodies)
    if args.episodes > 0:
        initial_speeds(args.episodes)


if __name__ == "__main__":
    main()
