"""Reports of arena runs: fitness over births (paper 001 Fig. 4), the population over time,
individuals, events and counts, read from the run's store (read-only, so a running or killed run
can be reported: it shows what is committed).

Fitness over births: at every birth (origin ``birth`` or ``reseed``; the initial robots are not
births) the store holds ``population_fitness``, the fitness of the measured residents then (cm/s).
Births are grouped in consecutive windows of ``window`` births; a window's median, first and third
quartile are those of all the population fitness values of its births pooled. ``per_birth`` holds
each birth's population median.
"""

from __future__ import annotations

import dataclasses
import json
import math
import sqlite3
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ecosystem.experiment.arena_rows import ArenaEvent, ArenaIndividual, CensusRow
from ecosystem.experiment.arena_store import ArenaStore
from ecosystem.experiment.store_error import StoreError

DEFAULT_WINDOW = 10
"""Births per window of the fitness-over-births curve (paper 001 Fig. 4)."""


def arena_report(run_dir: str | Path, *, window: int = DEFAULT_WINDOW) -> dict[str, Any]:
    """One JSON-able dict of the arena run in ``run_dir``: ``run``, ``scheme``, ``counts``,
    ``windows`` (fitness over births), ``per_birth``, ``census``, ``individuals``, ``events``.
    NaN values are given as None. StoreError names the run if its store is missing or damaged."""
    if window < 1:
        raise ValueError(f"window must be at least 1 birth, got {window}")
    individuals, events, census, meta = _read(Path(run_dir))
    births = [e for e in events if e.kind == "birth" and e.detail.get("origin") != "initial"]
    return {
        "run": str(run_dir),
        "scheme": _scheme(meta.get("config_toml", "")),
        "window": window,
        "counts": counts(events),
        "windows": birth_windows(births, window),
        "per_birth": [_birth_point(i + 1, e) for i, e in enumerate(births)],
        "census": [_clean(dataclasses.asdict(row)) for row in census],
        "individuals": [individual_entry(row) for row in individuals],
        "events": [_clean(dataclasses.asdict(e)) for e in events],
    }


def _read(path: Path) -> tuple[list[ArenaIndividual], list[ArenaEvent], list[CensusRow],
                               dict[str, str]]:
    """Everything of the store, as a StoreError naming the run if it cannot be read."""
    try:
        with ArenaStore.open(path) as store:
            return store.individuals(), store.events(), store.census(), store.meta()
    except StoreError:
        raise
    except (sqlite3.Error, ValueError, TypeError, KeyError) as error:
        raise StoreError(f"{path}: the arena store cannot be read ({error})") from None


def _scheme(config_toml: str) -> str | None:
    import tomllib

    try:
        scheme = tomllib.loads(config_toml).get("arena", {}).get("scheme", "central")
    except tomllib.TOMLDecodeError:
        return None
    return str(scheme)


def counts(events: Sequence[ArenaEvent]) -> dict[str, Any]:
    """Births (not counting the initial robots), initial robots, deaths by cause, matings
    (``conceived``: those that made a child), miscarriages and reseeds."""
    kinds = Counter(e.kind for e in events)
    births = [e for e in events if e.kind == "birth"]
    return {
        "births": sum(e.detail.get("origin") != "initial" for e in births),
        "initial": sum(e.detail.get("origin") == "initial" for e in births),
        "deaths": dict(sorted(Counter(str(e.detail.get("cause", "?"))
                                      for e in events if e.kind == "death").items())),
        "matings": kinds["mating"],
        "conceived": sum(e.detail.get("outcome") == "conceived"
                         for e in events if e.kind == "mating"),
        "miscarriages": kinds["miscarriage"],
        "reseeds": kinds["reseed"],
    }


def birth_windows(births: Sequence[ArenaEvent], window: int) -> list[dict[str, Any]]:
    """Per window of ``window`` consecutive births: ``first``/``last`` birth (1-based), ``births``,
    ``time_s`` of its last birth, ``samples`` (fitness values pooled), ``median``, ``q1``, ``q3``
    (cm/s; None without samples). A last, shorter window is kept."""
    result = []
    for start in range(0, len(births), window):
        chunk = births[start:start + window]
        values = np.array([v for e in chunk for v in e.detail.get("population_fitness", ())],
                          dtype=float)
        values = values[np.isfinite(values)]
        q1, median, q3 = (np.percentile(values, [25, 50, 75]) if len(values)
                          else (math.nan, math.nan, math.nan))
        result.append(_clean({
            "first": start + 1, "last": start + len(chunk), "births": len(chunk),
            "time_s": chunk[-1].time_s, "samples": len(values),
            "median": float(median), "q1": float(q1), "q3": float(q3),
        }))
    return result


def _birth_point(number: int, event: ArenaEvent) -> dict[str, Any]:
    values = [float(v) for v in event.detail.get("population_fitness", ())]
    median = float(np.median(values)) if values else math.nan
    return _clean({"birth": number, "id": event.subject, "time_s": event.time_s,
                   "origin": event.detail.get("origin"), "population": len(values),
                   "median": median})


def individual_entry(row: ArenaIndividual) -> dict[str, Any]:
    """An individual's report entry (genomes left out: they are in the store)."""
    return _clean({
        "id": row.id, "parents": list(row.parents), "origin": row.origin,
        "born_s": row.born_s, "died_s": row.died_s, "cause": row.cause,
        "fitness": row.fitness, "infancy_fitness": row.infancy_fitness, "windows": row.windows,
    })


def _clean(entry: dict[str, Any]) -> dict[str, Any]:
    """``entry`` with NaN and infinite floats as None and tuples as lists, at any depth (strict
    JSON)."""
    return {str(k): _clean_value(v) for k, v in entry.items()}


def _clean_value(value: Any) -> Any:
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return _clean(value)
    if isinstance(value, (list, tuple)):
        return [_clean_value(v) for v in value]
    return value


def plot_arena(report: dict[str, Any], png_path: str | Path) -> Path:
    """Write the report's figure: fitness over births (window medians with their interquartile
    range, each birth's population median as dots) above the population over simulated time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(png_path)
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(8, 7),
                                         gridspec_kw={"height_ratios": [3, 2]})
    _plot_fitness(top, report)
    _plot_population(bottom, report["census"])
    figure.suptitle(f"arena run {Path(report['run']).name} ({report.get('scheme') or '?'})")
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=100)
    plt.close(figure)
    return path


def _nan(values: Sequence[Any]) -> np.ndarray:
    return np.array([math.nan if v is None else v for v in values], dtype=float)


def _plot_fitness(axes: Any, report: dict[str, Any]) -> None:
    points, windows = report["per_birth"], report["windows"]
    axes.scatter([p["birth"] for p in points], _nan([p["median"] for p in points]), s=8,
                 color="0.65", label="population median at a birth")
    x = [w["last"] for w in windows]
    axes.fill_between(x, _nan([w["q1"] for w in windows]), _nan([w["q3"] for w in windows]),
                      color="tab:blue", alpha=0.25, label="interquartile range")
    axes.plot(x, _nan([w["median"] for w in windows]), "o-", color="tab:blue",
              label=f"median per window of {report['window']} births")
    axes.set_xlabel("births")
    axes.set_ylabel("speed (cm/s)")
    axes.set_ylim(bottom=0.0)
    axes.grid(alpha=0.3)
    axes.legend(loc="best", fontsize="small")


def _plot_population(axes: Any, census: Sequence[dict[str, Any]]) -> None:
    from matplotlib.ticker import MaxNLocator

    t = [row["time_s"] for row in census]
    axes.step(t, [row["population"] for row in census], where="post", color="tab:green",
              label="robots")
    axes.step(t, [row["adults"] for row in census], where="post", color="tab:orange",
              label="adults")
    axes.yaxis.set_major_locator(MaxNLocator(integer=True))
    axes.set_xlabel("simulated time (s)")
    axes.set_ylabel("population (robots)")
    axes.set_ylim(bottom=0)
    axes.grid(alpha=0.3)
    axes.legend(loc="best", fontsize="small")


def report_json(report: dict[str, Any]) -> str:
    """The report as strict JSON text."""
    return json.dumps(report, indent=2, allow_nan=False)


__all__ = [
    "DEFAULT_WINDOW",
    "arena_report",
    "birth_windows",
    "counts",
    "individual_entry",
    "plot_arena",
    "report_json",
]
