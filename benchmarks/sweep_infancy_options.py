"""Learner options for the default experiment's infancy, swept on its own newborns.

The newborns of generation 0 of the default experiment (``mu`` random RoboGen bodies with random
CPG brains per seed, exactly as ``tol evolve --seed S`` conceives them) each live one infancy per
setting, with that setting's learner and options (given options override the tuned ones of
``ecosystem.life.learner_setup.TUNED_OPTIONS``; ``{}`` is the tuned set itself). Printed per
setting, over all newborns and seeds: the mean born speed, the mean best speed at the end of
infancy with its range over the seeds' means, and the mean gain over the born gait.

Usage (from the repository root)::

    python benchmarks/sweep_infancy_options.py --seeds 1 2 3 4 5 --workers 2 \\
        --settings 'spsa' 'spsa:c=0.1' 'spsa:c=0.1,a=0.005' 'power:sigma=0.1'

A setting is ``LEARNER`` or ``LEARNER:KEY=VALUE,KEY=VALUE`` (values parsed as TOML).
"""

from __future__ import annotations

import argparse
import sys
import time
import tomllib
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ecosystem.experiment.config import EvolveConfig, load_config, with_overrides  # noqa: E402
from ecosystem.experiment.run_rows import IndividualRow  # noqa: E402
from ecosystem.life.individual import Conception, live  # noqa: E402
from ecosystem.life.population import life_settings  # noqa: E402
from ecosystem.life.reproduction import Breeder  # noqa: E402


def parse_setting(text: str) -> tuple[str, dict[str, Any]]:
    """``"spsa:c=0.1,a=0.005"`` -> ``("spsa", {"c": 0.1, "a": 0.005})``."""
    learner, _, rest = text.partition(":")
    options: dict[str, Any] = {}
    for pair in filter(None, rest.split(",")):
        key, _, value = pair.partition("=")
        options[key.strip()] = tomllib.loads(f"v = {value.strip()}")["v"]
    return learner, options


def newborns(config: EvolveConfig) -> list[Conception]:
    """Generation 0 of the run ``config`` describes."""
    breeder = Breeder(config=config)
    return [breeder.conceive_random(individual_id=slot + 1, generation=0, slot=slot)
            for slot in range(config.population.mu)]


def infancy(config: EvolveConfig, conception: Conception) -> IndividualRow:
    return live(conception, life_settings(config), None)


def sweep(base: EvolveConfig, setting: str, seeds: list[int], pool: Any) -> str:
    """One table row: the setting's newborns over all seeds."""
    learner, options = parse_setting(setting)
    configs = [with_overrides(base, {"experiment.seed": seed, "infancy.learner": learner,
                                     "infancy.options": options}) for seed in seeds]
    jobs = [(c, n) for c in configs for n in newborns(c)]
    rows = list(pool.map(infancy, [c for c, _ in jobs], [n for _, n in jobs]))
    born = np.array([r.initial_fitness for r in rows])
    best = np.array([r.fitness for r in rows])
    per_seed = best.reshape(len(seeds), -1).mean(axis=1)
    return (f"| {setting} | {born.mean():.2f} | {best.mean():.2f} "
            f"({per_seed.min():.2f}-{per_seed.max():.2f}) | {(best - born).mean():.2f} |")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--settings", nargs="+", required=True)
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--config", type=Path, default=None,
                        help="experiment file (default: the built-in default experiment)")
    args = parser.parse_args()
    base = load_config(args.config) if args.config is not None else EvolveConfig()
    started = time.perf_counter()
    print("| setting | born (cm/s) | best after infancy: mean (range of seed means) | gain |")
    print("| --- | ---: | ---: | ---: |")
    with ProcessPoolExecutor(args.workers) as pool:
        for setting in args.settings:
            print(sweep(base, setting, args.seeds, pool), flush=True)
    print(f"\n{len(args.settings)} settings x {len(args.seeds)} seeds x "
          f"{base.population.mu} newborns, {time.perf_counter() - started:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
