"""The hexapod experiments of paper 002 over several seeds (the numbers of docs/results.md).

    python benchmarks/hexapod_experiments.py --part automaton|ga|coop-q|tripod
           [--seeds 1 2 3 4 5] [--generations N] [--episodes 300]

Writes ``benchmarks/results/hexapod_<part>.json`` (every run, and the median and interquartile
range over the seeds) and the plots: ``hexapod_automaton_random.png``,
``hexapod_automaton_random-eq1-only.png`` and ``hexapod_automaton_phase-locking.png`` (eq. 1 of
the GA's best per generation from random tables with the stepping tie-break, from random
tables on eq. 1 alone, and from the phase-locking table; the automaton part also counts the
random tables that have any tripod cycle),
``hexapod_ga_convergence.png`` (best and mean per generation, paper Fig. 4),
``hexapod_coop_q_odometer.png`` (Fig. 6) and ``hexapod_coop_q_gaits.png`` (Fig. 7: four 100-step
gait diagrams of the first seed). Wall times include the load of other processes on the machine.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from ecosystem.runs.replicate_statistics import spread_json

RESULTS = Path(__file__).resolve().parent / "results"


def automaton(seeds: list[int], generations: int) -> dict[str, Any]:
    """The GA from random tables (the paper's protocol) with and without the stepping
    tie-break, and from the phase-locking table; the census of tripod cycles."""
    from dataclasses import replace

    from brains.ca_tables import phase_locking_table
    from ecosystem.studies.hexapod.automaton import AutomatonSettings, evolve_tripod
    from ecosystem.studies.hexapod.gait_plot import plot_convergence

    settings = AutomatonSettings(generations=generations)
    starts = {"random": settings, "random-eq1-only": replace(settings, shaping="none"),
              "phase-locking": replace(
                  settings, start_table=tuple(int(v) for v in phase_locking_table()))}
    report: dict[str, Any] = {"settings": {k: v for k, v in vars(settings).items()
                                           if k != "start_table"},
                              "phase_locking_table_fitness": _eq1(None, settings),
                              "census": tripod_census(CENSUS_TABLES, seed=0)}
    for name, chosen in starts.items():
        runs = [evolve_tripod(chosen, seed) for seed in seeds]
        plot_convergence(RESULTS / f"hexapod_automaton_{name}.png",
                         [(r.seed, r.best_per_generation, r.mean_per_generation) for r in runs],
                         "eq. 1 (fraction of the 4096 starts)",
                         f"pure automaton GA, {name} start, shaping {chosen.shaping}")
        rows: list[dict[str, Any]] = [{"seed": r.seed, "best_tripod_fitness": r.best_fitness,
                 "generation_reached": r.generation_reached,
                 "first_tripod_generation": r.first_tripod_generation,
                 "evaluations": r.evaluations, "wall_s": r.wall_s,
                 "best_per_generation": r.best_per_generation,
                 "best_table": [int(v) for v in r.best_table]}
                for r in runs]
        report[name] = {
            "shaping": chosen.shaping,
            "runs": rows,
            "tripod_fitness": spread_json([r["best_tripod_fitness"] for r in rows]),
            "generation_reached": spread_json([r["generation_reached"] for r in rows]),
            "first_tripod_generation": spread_json([r["first_tripod_generation"] for r in rows]),
            "wall_s_per_run": spread_json([r["wall_s"] for r in rows]),
        }
    return report


CENSUS_TABLES = 100_000
"""Random 4-zone tables the census draws."""


def tripod_census(n_tables: int, seed: int) -> dict[str, Any]:
    """How many of ``n_tables`` uniform random 4-zone tables have any tripod cycle."""
    from brains.automaton import discretization
    from ecosystem.studies.hexapod.stepping import has_tripod_cycle

    disc, rng, found, batch = discretization("4-zone"), np.random.default_rng(seed), 0, 10_000
    for done in range(0, n_tables, batch):
        tables = rng.integers(0, disc.n_outputs, size=(min(batch, n_tables - done),
                                                       disc.table_size))
        found += int(has_tripod_cycle(tables, disc).sum())
    cycles = tripod_cycles(disc)
    chances = [_chance(cycle) for cycle in cycles]
    return {"random_tables": n_tables, "seed": seed, "with_a_tripod_cycle": found,
            "tripod_cycles": len(cycles), "largest_cycle_probability": max(chances),
            "union_bound_probability": sum(chances)}


def tripod_cycles(disc: Any) -> list[tuple[tuple[int, int], ...]]:
    """Every tripod cycle, as (set 1 zone, set 2 zone) steps, each listed once."""
    from ecosystem.studies.hexapod.tripod import is_tripod_cycle

    following = disc.next_in_cycle()
    found: set[tuple[tuple[int, int], ...]] = set()

    def as_rows(path: list[tuple[int, int]]) -> np.ndarray:
        rows = np.zeros((len(path), 6), dtype=np.int64)
        for i, (a, b) in enumerate(path):
            rows[i, [0, 3, 4]], rows[i, [1, 2, 5]] = a, b
        return rows

    def extend(path: list[tuple[int, int]]) -> None:
        a, b = path[-1]
        for step in {(x, y) for x in (a, following[a]) for y in (b, following[b])} - {(a, b)}:
            nxt = (int(step[0]), int(step[1]))
            if nxt == path[0] and is_tripod_cycle(as_rows(path), disc):
                found.add(tuple(path))
            elif nxt not in path and nxt > path[0]:      # each cycle from its least step
                extend([*path, nxt])

    for a in range(disc.n_states):
        for b in range(disc.n_states):
            extend([(a, b)])
    return sorted(found)


def _chance(cycle: tuple[tuple[int, int], ...]) -> float:
    """Probability that a uniform random 4-zone table makes ``cycle``: at step (a, b) set 1's
    three tables must agree on its next zone at inputs (a, b), set 2's at (b, a)."""
    wanted: dict[tuple[int, int], int] = {}
    for i, (a, b) in enumerate(cycle):
        after = cycle[(i + 1) % len(cycle)]
        for key, zone in (((a, b), after[0]), ((b, a), after[1])):
            if wanted.setdefault(key, zone) != zone:
                return 0.0
    return float(4.0 ** (-3 * len(wanted)))


def _eq1(table: np.ndarray | None, settings: Any) -> float:
    from brains.automaton import discretization
    from brains.ca_tables import phase_locking_table
    from ecosystem.studies.hexapod.automaton import tripod_fitness

    disc = discretization(settings.discretization)
    chosen = phase_locking_table(disc.name) if table is None else table
    return float(tripod_fitness(chosen, disc, settings.steps)[0])


def tripod() -> dict[str, Any]:
    from bodies.library import reference_plan
    from brains.ca_tables import always_advance_table
    from ecosystem.studies.hexapod.walking import HexapodTrialSettings, trial_distance

    settings = HexapodTrialSettings()
    distance = trial_distance(reference_plan("hexapod"), always_advance_table(), settings)
    return {"distance_m": distance, "per_step_m": distance / settings.steps,
            "steps": settings.steps, "automaton_period_s": settings.automaton_period_s}


def walking_ga(seeds: list[int], generations: int) -> dict[str, Any]:
    from bodies.library import reference_plan
    from ecosystem.studies.hexapod.gait_plot import plot_convergence
    from ecosystem.studies.hexapod.walking import (
        HexapodTrialSettings,
        evolve_walking,
        is_tripod_table,
        tripod_likeness,
    )

    plan, settings = reference_plan("hexapod"), HexapodTrialSettings()
    runs = []
    for seed in seeds:  # each seed's run is written as soon as it ends
        runs.append(evolve_walking(plan, settings, seed, generations=generations))
        partial = [{"seed": r.seed, "best_distance_m": r.best_distance_m,
                    "best_per_generation": r.best_per_generation,
                    "mean_per_generation": r.mean_per_generation,
                    "best_table": [int(v) for v in r.best_table]} for r in runs]
        (RESULTS / "hexapod_ga_partial.json").write_text(json.dumps(partial), encoding="utf-8")
    plot_convergence(RESULTS / "hexapod_ga_convergence.png",
                     [(r.seed, r.best_per_generation, r.mean_per_generation) for r in runs],
                     "forward distance in 30 steps (m)", "GA on the simulated hexapod")
    rows = [{"seed": r.seed, "best_distance_m": r.best_distance_m,
             "best_is_tripod": is_tripod_table(r.best_table, settings),
             "best_tripod_likeness": tripod_likeness(r.best_table, settings),
             "evaluations": r.evaluations, "simulated_s": r.simulated_s, "wall_s": r.wall_s,
             "best_per_generation": r.best_per_generation,
             "mean_per_generation": r.mean_per_generation,
             "best_table": [int(v) for v in r.best_table]} for r in runs]
    return {"generations": generations, "population": 50, "keep": 15, "mutation_rate": 0.05,
            "runs": rows, "best_distance_m": spread_json([r["best_distance_m"] for r in rows]),
            "evaluations": spread_json([r["evaluations"] for r in rows]),
            "simulated_s": spread_json([r["simulated_s"] for r in rows])}


def coop_q(seeds: list[int], episodes: int) -> dict[str, Any]:
    from bodies.library import reference_plan
    from brains.automaton import discretization
    from ecosystem.studies.hexapod.experiments import cubic_slope
    from ecosystem.studies.hexapod.gait_plot import plot_gait_diagrams, plot_odometer
    from ecosystem.studies.hexapod.walking import (
        COOP_Q_START,
        HexapodTrialSettings,
        is_tripod_table,
        learn_coop_q,
        trial_distance,
        tripod_likeness,
    )

    plan, settings = reference_plan("hexapod"), HexapodTrialSettings()
    runs = [learn_coop_q(plan, settings, seed, episodes=episodes) for seed in seeds]
    hand = tripod()
    curves = []
    rows = []
    for r in runs:
        odometer = r.odometer_m
        slope = cubic_slope(np.arange(1, len(odometer) + 1), odometer)
        curves.append((r.seed, odometer, slope, r.explore))
        last = min(300, len(odometer) - 1)
        rows.append({
            "seed": r.seed, "odometer_m": float(odometer[-1]),
            "final_slope_m_per_step": float(slope[-1]),
            "last_300_steps_m_per_step": float((odometer[-1] - odometer[-1 - last]) / last),
            "learned_distance_m": trial_distance(plan, r.learned_table, settings),
            "learned_is_tripod": is_tripod_table(r.learned_table, settings),
            "learned_is_tripod_from_episode_start": is_tripod_table(
                r.learned_table, settings, COOP_Q_START),
            "learned_tripod_likeness": tripod_likeness(r.learned_table, settings),
            "learned_table": [int(v) for v in r.learned_table],
            "learning_steps": len(odometer), "windows": r.windows,
            "simulated_s": r.simulated_s, "wall_s": r.wall_s,
            "odometer_every_10_m": [float(v) for v in odometer[::10]],
        })
    plot_odometer(RESULTS / "hexapod_coop_q_odometer.png", curves, hand["per_step_m"])
    steps = len(runs[0].configurations)
    starts = [0, steps // 3, 2 * steps // 3, max(0, steps - 100)]
    plot_gait_diagrams(RESULTS / "hexapod_coop_q_gaits.png", runs[0].configurations, starts,
                       100, discretization("binary").zone_names)
    return {"episodes": episodes, "hand_tripod": hand, "runs": rows,
            **{key: spread_json([row[key] for row in rows]) for key in (
                "final_slope_m_per_step", "last_300_steps_m_per_step", "learned_distance_m",
                "odometer_m", "simulated_s", "windows")}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--part", choices=("automaton", "ga", "coop-q", "tripod"), required=True)
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    parser.add_argument("--generations", type=int, default=None)
    parser.add_argument("--episodes", type=int, default=300)
    args = parser.parse_args()
    started = time.perf_counter()
    if args.part == "automaton":
        result = automaton(args.seeds, args.generations or 150)
    elif args.part == "ga":
        result = walking_ga(args.seeds, args.generations or 23)
    elif args.part == "coop-q":
        result = coop_q(args.seeds, args.episodes)
    else:
        result = tripod()
    result["total_wall_s"] = time.perf_counter() - started
    result["command"] = (f"python benchmarks/hexapod_experiments.py --part {args.part} --seeds "
                         + " ".join(map(str, args.seeds))
                         + (f" --generations {args.generations}" if args.generations else ""))
    RESULTS.mkdir(exist_ok=True)
    out = RESULTS / f"hexapod_{args.part.replace('-', '_')}.json"
    out.write_text(json.dumps(result, indent=1), encoding="utf-8")
    print(json.dumps(_without_runs(result), indent=1))


def _without_runs(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _without_runs(v) for k, v in value.items() if k != "runs"}
    return value


if __name__ == "__main__":
    main()
