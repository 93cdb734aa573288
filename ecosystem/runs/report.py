"""Run reports: a JSON-able summary, a Rich table, and fitness-over-generations plots (PNG).

Everything is read from the run's database (:mod:`ecosystem.experiment.store`); a report of a
run that is still going (or was killed) shows what is committed so far.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from ecosystem.experiment.config import experiment_identity, parse_config
from ecosystem.experiment.run_rows import GenerationRow, IndividualRow
from ecosystem.experiment.store import RunStore


def run_summary(store: RunStore) -> dict[str, Any]:
    """One JSON-able object: ``run``, ``config``, ``individuals`` and ``generations``.

    Each individual has ``id``, ``parents``, ``generation``, ``slot``, ``fitness``,
    ``initial_fitness`` (its born brain's), ``evaluations``, ``curve``, ``reason``, ``wall_s``,
    ``born_at`` (Unix s) and ``descriptors``; each generation ``generation``, ``births``,
    ``evaluations`` (cumulative), ``best``, ``mean``, ``median``, ``diversity``, ``best_id`` and
    ``population`` (ids alive after it). Rows of a damaged database that cannot be read are
    left out and listed in ``damaged`` (one line each; the key is there only when some are).
    """
    config = parse_config(store.config_toml, source=f"{store.directory}/config")
    individuals, damaged = store.readable_individuals()
    generations, damaged_generations = store.readable_generations()
    summary: dict[str, Any] = {
        "run": str(store.directory),
        "config": experiment_identity(config),
        "individuals": [individual_summary(row) for row in individuals],
        "generations": [generation_summary(row) for row in generations],
    }
    if damaged or damaged_generations:
        summary["damaged"] = [*damaged, *damaged_generations]
    return summary


def individual_summary(row: IndividualRow) -> dict[str, Any]:
    """An individual's report entry (genomes left out: they are in the database)."""
    return {
        "id": row.id,
        "parents": list(row.parents),
        "generation": row.generation,
        "slot": row.slot,
        "fitness": row.fitness,
        "initial_fitness": row.initial_fitness,
        "evaluations": row.evaluations,
        "curve": list(row.curve),
        "reason": row.reason,
        "wall_s": row.wall_s,
        "born_at": row.born_at,
        "descriptors": row.descriptors,
    }


def generation_summary(row: GenerationRow) -> dict[str, Any]:
    """A generation's report entry (all of its statistics but the time it was stored)."""
    entry = {k: v for k, v in dataclasses.asdict(row).items() if k != "finished_at"}
    entry["population"] = list(row.population)
    return entry


def print_table(summary: dict[str, Any], console: Any) -> None:
    """The per-generation table and a one-line verdict, on a Rich console."""
    from rich.table import Table

    experiment = summary["config"]["experiment"]
    fitness_name = summary["config"]["episode"]["fitness"]
    table = Table(
        title=f"{summary['run']}: {experiment['name']}, seed {experiment['seed']}, "
        f"{experiment['inheritance']}, fitness {fitness_name}"
    )
    for column in ("gen", "births", "evals", "best", "mean", "median", "diversity", "best id"):
        table.add_column(column, justify="right")
    for g in summary["generations"]:
        table.add_row(
            str(g["generation"]), str(g["births"]), str(g["evaluations"]), f"{g['best']:.3f}",
            f"{g['mean']:.3f}", f"{g['median']:.3f}", f"{g['diversity']:.3f}", str(g["best_id"]),
        )
    console.print(table)
    console.print(verdict(summary))


def verdict(summary: dict[str, Any]) -> str:
    """One line: how many individuals, the best one, and the change of the population's mean."""
    individuals, generations = summary["individuals"], summary["generations"]
    if not individuals:
        return "no individual stored yet"
    best = max(individuals, key=lambda i: (i["fitness"], -i["id"]))
    line = (
        f"{len(individuals)} individuals; best: id {best['id']} (generation "
        f"{best['generation']}), fitness {best['fitness']:.3f}"
    )
    if len(generations) >= 2:
        first, last = generations[0], generations[-1]
        line += (
            f"; population mean {first['mean']:.3f} -> {last['mean']:.3f}, best "
            f"{first['best']:.3f} -> {last['best']:.3f} over {last['generation']} generations"
        )
    return line


def plot_fitness(summary: dict[str, Any], path: str | Path) -> Path:
    """Write fitness-over-generations plots (best/mean/median, every individual, diversity)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    generations = summary["generations"]
    individuals = summary["individuals"]
    x = [g["generation"] for g in generations]
    fitness_name = summary["config"]["episode"]["fitness"]
    unit = " [cm/s]" if fitness_name == "speed" else ""
    figure, (top, bottom) = plt.subplots(
        2, 1, figsize=(8, 7), sharex=True, gridspec_kw={"height_ratios": [3, 1]}
    )
    top.scatter(
        [i["generation"] for i in individuals], [i["fitness"] for i in individuals],
        s=10, color="0.6", label="individuals (at birth generation)",
    )
    top.plot(x, [g["best"] for g in generations], "o-", label="population best")
    top.plot(x, [g["mean"] for g in generations], "s-", label="population mean")
    top.plot(x, [g["median"] for g in generations], "^-", label="population median")
    top.set_ylabel(f"fitness ({fitness_name}){unit}")
    experiment = summary["config"]["experiment"]
    top.set_title(f"{experiment['name']} (seed {experiment['seed']}, {experiment['inheritance']})")
    top.legend(loc="best", fontsize="small")
    top.grid(alpha=0.3)
    bottom.plot(x, [g["diversity"] for g in generations], "o-", color="tab:purple")
    bottom.set_ylabel("body diversity")
    bottom.set_xlabel("generation")
    bottom.set_ylim(0, 1)
    bottom.grid(alpha=0.3)
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=100)
    plt.close(figure)
    return path


__all__ = [
    "generation_summary",
    "individual_summary",
    "plot_fitness",
    "print_table",
    "run_summary",
    "verdict",
]
