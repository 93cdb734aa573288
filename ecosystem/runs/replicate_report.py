"""Reports over replicate runs: per group of runs, the median and interquartile range of a
fitness curve, and a table of values at chosen points with Mann-Whitney U tests between groups.

**Runs.** The arguments are run directories, sweep directories (``sweep.json``; their runs in the
sweep's order) or directories holding runs (searched recursively). Evolution and arena runs are
not mixed.

**Groups.** Runs whose experiments differ only in the seed form one group; a group is named by
the config keys that vary between the groups (``inheritance=lamarckian``), so a sweep's groups
are its grid's, and two ``tol evolve`` runs with different ``--inheritance`` are two groups.

**Curves** (x axis ``axis``; every run's curve goes as far as that run went):

* ``evaluation`` (evolution): the best fitness found so far after each of the run's evaluations,
  in birth order (a run killed midway counts the individuals born before its first missing one);
* ``generation`` (evolution): the population's ``best``, ``median`` or ``mean`` after each
  generation;
* ``birth`` (arena): the median fitness of the population over each window of ``window`` births
  (:func:`ecosystem.runs.arena_report.birth_windows`), at the window's last birth.

**Points.** ``end`` (each run's last value) and each x of ``at``: a run's value at x is its value
at the last point at or before x, counted only if the run reached x. At each point the table has
per group n, median and quartiles, and per pair of groups the two-sided U test and A
(:mod:`ecosystem.runs.replicate_statistics`, A of the first group against the second).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ecosystem.runs.replicate_statistics import aggregate_curves, compare, spread
from ecosystem.runs.sweep_plan import MANIFEST_NAME, short_key_names, toml_text
from genome.errors import TolError

AXES = ("evaluation", "generation", "birth")
STATISTICS = ("best", "median", "mean")
FITNESS_UNITS = {"speed": "cm/s"}
"""The unit of each fitness function's values, for axis labels."""


class ReportError(TolError):
    """Runs that cannot be reported together, or a report option that does not fit them."""


@dataclass(frozen=True, kw_only=True)
class RunSeries:
    """One run's curve and what identifies its experiment (``identity``: dotted config keys,
    the seed left out)."""

    directory: Path
    kind: str
    seed: int
    identity: dict[str, Any]
    fitness: str
    x: tuple[float, ...]
    y: tuple[float, ...]


# ----------------------------------------------------------------------------- finding runs


def find_run_directories(paths: Sequence[Path]) -> list[Path]:
    """The run directories ``paths`` name (module doc), each once, in order; ReportError if a
    path holds no run."""
    found: list[Path] = []
    for path in paths:
        runs = _runs_in(Path(path))
        if not Path(path).exists():
            raise ReportError(f"{path}: no such run directory")
        if not runs:
            raise ReportError(f"{path}: not a run directory, and none in it (no run.sqlite or "
                              "arena.sqlite)")
        found.extend(run for run in runs if run not in found)
    return found


def _runs_in(path: Path) -> list[Path]:
    from ecosystem.experiment.arena_store import is_arena_run
    from ecosystem.experiment.run_directory import DB_NAME

    if (path / DB_NAME).is_file() or is_arena_run(path):
        return [path]
    if (path / MANIFEST_NAME).is_file():
        from ecosystem.runs.sweep import read_plan

        planned = [path / run.directory for run in read_plan(path).runs()]
        return [run for run in planned if (run / DB_NAME).is_file() or is_arena_run(run)]
    if path.is_dir():
        databases = sorted([*path.rglob(DB_NAME), *path.rglob("arena.sqlite")])
        return [database.parent for database in databases]
    return []


# ----------------------------------------------------------------------------- one run


def run_series(directory: Path, *, axis: str, statistic: str, window: int) -> RunSeries:
    """The curve of the run in ``directory`` on ``axis`` (module doc)."""
    from ecosystem.experiment.arena_store import is_arena_run

    if is_arena_run(directory):
        if axis != "birth" or statistic != "median":
            raise ReportError(f"{directory}: an arena run is reported per birth, as the "
                              "population median (--x birth)")
        return _arena_series(directory, window)
    if axis == "birth":
        raise ReportError(f"{directory}: an evolution run is reported per evaluation or per "
                          "generation, not per birth")
    if axis == "evaluation" and statistic != "best":
        raise ReportError("per evaluation the curve is the best fitness so far; "
                          f"--statistic {statistic} needs --x generation")
    return _evolve_series(directory, axis, statistic)


def _evolve_series(directory: Path, axis: str, statistic: str) -> RunSeries:
    import numpy as np

    from ecosystem.experiment.config import experiment_identity, parse_config
    from ecosystem.experiment.store import open_run

    with open_run(directory) as store:
        config = parse_config(store.config_toml, source=f"{directory}/config")
        if axis == "generation":
            rows = store.generations()
            x = [float(row.generation) for row in rows]
            y = [float(getattr(row, statistic)) for row in rows]
        else:
            y = list(np.maximum.accumulate(evaluations_in_birth_order(store.individuals())))
            x = [float(k) for k in range(1, len(y) + 1)]
    return RunSeries(directory=directory, kind="evolve", seed=config.experiment.seed,
                     identity=_flat(experiment_identity(config)),
                     fitness=config.episode.fitness, x=tuple(x), y=tuple(float(v) for v in y))


def evaluations_in_birth_order(individuals: Sequence[Any]) -> list[float]:
    """Every evaluation's fitness in birth order, up to the first individual not stored."""
    values: list[float] = []
    for expected, row in enumerate(sorted(individuals, key=lambda r: r.id), start=1):
        if row.id != expected:
            break
        values.extend(float(v) for v in row.curve)
    return values


def _arena_series(directory: Path, window: int) -> RunSeries:
    from ecosystem.experiment.arena_config import arena_identity, parse_arena_config
    from ecosystem.runs.arena_report import arena_report

    report = arena_report(directory, window=window)
    from ecosystem.experiment.arena_store import ArenaStore

    with ArenaStore.open(directory) as store:
        config = parse_arena_config(store.meta()["config_toml"], source=f"{directory}/config")
    points = [(float(w["last"]), float(w["median"])) for w in report["windows"]
              if w["median"] is not None]
    return RunSeries(directory=directory, kind="arena", seed=config.experiment.seed,
                     identity=_flat(arena_identity(config)), fitness="speed",
                     x=tuple(p[0] for p in points), y=tuple(p[1] for p in points))


def _flat(identity: dict[str, dict[str, Any]]) -> dict[str, Any]:
    flat = {f"{section}.{key}": value for section, table in identity.items()
            for key, value in table.items()}
    flat.pop("experiment.seed", None)
    return flat


def value_at(series: RunSeries, x: float) -> float | None:
    """The run's value at the last point at or before ``x``; None if it did not reach ``x``."""
    if not series.x or series.x[-1] < x:
        return None
    before = [y for xi, y in zip(series.x, series.y, strict=True) if xi <= x]
    return before[-1] if before else None


# ----------------------------------------------------------------------------- groups


def grouped(series: Sequence[RunSeries]) -> list[tuple[str, list[RunSeries]]]:
    """Runs of the same experiment (seed aside) together, named by the keys that vary between
    groups (module doc), in the order the groups first appear."""
    keys = sorted({k for s in series for k in s.identity})
    varying = [k for k in keys if len({repr(s.identity.get(k)) for s in series}) > 1]
    names = short_key_names(varying)
    groups: dict[str, list[RunSeries]] = {}
    for s in series:
        name = ",".join(f"{names[k]}={toml_text(s.identity.get(k))}" for k in varying)
        groups.setdefault(name or str(s.identity.get("experiment.name", "runs")), []).append(s)
    return list(groups.items())


# ----------------------------------------------------------------------------- the report


def replicate_report(
    paths: Sequence[Path],
    *,
    axis: str | None = None,
    statistic: str | None = None,
    at: Sequence[float] = (),
    window: int = 10,
) -> dict[str, Any]:
    """The JSON-able report of the runs in ``paths`` (module doc): ``axis``, labels, ``groups``
    (each with its runs and its band: x, median, q1, q3, n) and ``points`` (each with the
    groups' spreads and the pairwise ``comparisons``). ``axis`` defaults to ``evaluation``
    (evolution) or ``birth`` (arena); ``statistic`` to ``best`` (arena: ``median``)."""
    from ecosystem.experiment.arena_store import is_arena_run

    directories = find_run_directories(paths)
    kinds = {"arena" if is_arena_run(d) else "evolve" for d in directories}
    if len(kinds) > 1:
        raise ReportError("evolution runs and arena runs cannot be reported together")
    arena = kinds == {"arena"}
    axis = axis or ("birth" if arena else "evaluation")
    statistic = statistic or ("median" if arena else "best")
    if axis not in AXES or statistic not in STATISTICS:
        raise ReportError(f"unknown axis {axis!r} or statistic {statistic!r}")
    series = [run_series(d, axis=axis, statistic=statistic, window=window) for d in directories]
    groups = grouped(series)
    fitness = series[0].fitness
    points: list[str | float] = ["end", *at]
    return {
        "axis": axis,
        "statistic": statistic,
        "fitness": fitness,
        "x_label": x_label(axis),
        "y_label": y_label(axis, statistic, fitness, window),
        "groups": [_group_entry(name, members) for name, members in groups],
        "points": [point_entry(point, groups) for point in points],
    }


def x_label(axis: str) -> str:
    return {"evaluation": "evaluations (episodes since the run began)",
            "generation": "generation", "birth": "births"}[axis]


def y_label(axis: str, statistic: str, fitness: str, window: int) -> str:
    unit = FITNESS_UNITS.get(fitness, "fitness units")
    if axis == "evaluation":
        return f"best {fitness} so far ({unit})"
    if axis == "birth":
        return f"population median {fitness} per {window} births ({unit})"
    return f"population {statistic} {fitness} ({unit})"


def _group_entry(name: str, members: Sequence[RunSeries]) -> dict[str, Any]:
    band = aggregate_curves([(s.x, s.y) for s in members])
    return {
        "name": name,
        "runs": [{"directory": str(s.directory), "seed": s.seed,
                  "end_x": s.x[-1] if s.x else None, "end": s.y[-1] if s.y else None}
                 for s in members],
        "band": {"x": list(band.x), "median": list(band.median), "q1": list(band.q1),
                 "q3": list(band.q3), "n": list(band.n)},
    }


def point_entry(point: str | float,
                groups: Sequence[tuple[str, list[RunSeries]]]) -> dict[str, Any]:
    """The groups' values at ``point`` (an x, or ``"end"``: each run's last value, with the
    range of their x), their spread and the pairwise comparisons of the groups."""
    samples: dict[str, list[float]] = {}
    end_x: list[float] = []
    for name, members in groups:
        if point == "end":
            samples[name] = [s.y[-1] for s in members if s.y]
            end_x.extend(s.x[-1] for s in members if s.x)
        else:
            values = [value_at(s, float(point)) for s in members]
            samples[name] = [v for v in values if v is not None]
    entry: dict[str, Any] = {"x": point}
    if point == "end" and end_x:
        entry["x_range"] = [min(end_x), max(end_x)]
    entry["groups"] = [{"name": name, **vars(spread(values))} for name, values in samples.items()]
    entry["comparisons"] = [_comparison(a, b, samples[a], samples[b])
                            for a, b in itertools.combinations(samples, 2)
                            if samples[a] and samples[b]]
    return entry


def _comparison(a: str, b: str, left: list[float], right: list[float]) -> dict[str, Any]:
    result = compare(left, right)
    return {"a": a, "b": b, "n_a": result.n_a, "n_b": result.n_b, "u": result.u,
            "p": result.p, "vargha_delaney_a": result.a}


def markdown_table(report: dict[str, Any]) -> str:
    """The points of ``report`` as a Markdown table: per group median [q1, q3] (n), per pair
    of groups U, two-sided p and A."""
    names = [g["name"] for g in report["groups"]]
    pairs = list(itertools.combinations(names, 2))
    axis = {"evaluation": "evaluations", "generation": "generation", "birth": "births"}
    header = [axis[report["axis"]], *(f"{n}: median [IQR] (n)" for n in names),
              *(f"{a} vs {b}: U, p, A" for a, b in pairs)]
    lines = ["| " + " | ".join(header) + " |", "|" + " ---: |" * len(header)]
    for point in report["points"]:
        cells = [_point_name(point)]
        spreads = {g["name"]: g for g in point["groups"]}
        cells += [_spread_cell(spreads[n]) for n in names]
        found = {(c["a"], c["b"]): c for c in point["comparisons"]}
        cells += [_comparison_cell(found.get(pair)) for pair in pairs]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _point_name(point: dict[str, Any]) -> str:
    if point["x"] != "end":
        return f"{point['x']:g}"
    low, high = point.get("x_range", [math.nan, math.nan])
    return f"end ({low:g})" if low == high else f"end ({low:g}-{high:g})"


def _spread_cell(entry: dict[str, Any]) -> str:
    if not entry["n"]:
        return "- (0)"
    return f"{entry['median']:.2f} [{entry['q1']:.2f}, {entry['q3']:.2f}] ({entry['n']})"


def _comparison_cell(comparison: dict[str, Any] | None) -> str:
    if comparison is None:
        return "-"
    return (f"U {comparison['u']:g}, p {comparison['p']:.3g}, "
            f"A {comparison['vargha_delaney_a']:.2f}")


__all__ = [
    "AXES",
    "FITNESS_UNITS",
    "STATISTICS",
    "ReportError",
    "RunSeries",
    "evaluations_in_birth_order",
    "find_run_directories",
    "grouped",
    "markdown_table",
    "point_entry",
    "replicate_report",
    "run_series",
    "value_at",
    "x_label",
    "y_label",
]
