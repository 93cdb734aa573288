"""Reports across runs, on made-up series: values at points, groups and their names, the
evaluations of a run killed midway, the Markdown table."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace
from typing import Any

from ecosystem.runs.replicate_report import (
    RunSeries,
    evaluations_in_birth_order,
    grouped,
    markdown_table,
    point_entry,
    value_at,
)


def _series(seed: int, x: list[float], y: list[float], **identity: Any) -> RunSeries:
    return RunSeries(directory=Path(f"run-{seed}"), kind="evolve", seed=seed,
                     identity={"experiment.name": "e", **identity}, fitness="speed",
                     x=tuple(x), y=tuple(y))


def test_value_at_is_the_last_value_at_or_before_x_once_the_run_got_there() -> None:
    run = _series(1, [10, 20, 30], [1.0, 2.0, 3.0])
    assert [value_at(run, x) for x in (10, 15, 30)] == [1.0, 1.0, 3.0]
    assert value_at(run, 31) is None  # the run stopped before
    assert value_at(run, 5) is None  # before its first point


def test_groups_are_named_by_the_keys_that_vary_seed_aside() -> None:
    runs = [_series(1, [1], [1.0], **{"experiment.inheritance": "lamarckian", "population.mu": 4}),
            _series(2, [1], [2.0], **{"experiment.inheritance": "baldwinian", "population.mu": 4}),
            _series(3, [1], [3.0], **{"experiment.inheritance": "lamarckian", "population.mu": 4})]
    assert [(name, [s.seed for s in members]) for name, members in grouped(runs)] == [
        ("inheritance=lamarckian", [1, 3]), ("inheritance=baldwinian", [2])]
    same = grouped([_series(1, [1], [1.0]), _series(2, [1], [1.0])])
    assert [name for name, _ in same] == ["e"]


def test_a_killed_run_counts_the_evaluations_born_before_its_first_missing_individual() -> None:
    rows = [SimpleNamespace(id=i, curve=curve) for i, curve in
            [(1, (1.0, 2.0)), (2, (0.5,)), (4, (9.0,))]]  # 3 was not stored when it was killed
    assert evaluations_in_birth_order(rows) == [1.0, 2.0, 0.5]


def test_points_compare_the_runs_that_reached_them() -> None:
    groups = [("a", [_series(1, [1, 2], [1.0, 2.0]), _series(2, [1], [3.0])]),
              ("b", [_series(3, [1, 2], [4.0, 5.0])])]
    end = point_entry("end", groups)
    assert end["x_range"] == [1, 2]
    assert [(g["name"], g["n"], g["median"]) for g in end["groups"]] == [("a", 2, 2.5),
                                                                         ("b", 1, 5.0)]
    (comparison,) = end["comparisons"]
    assert (comparison["u"], comparison["vargha_delaney_a"]) == (0.0, 0.0)
    at_2 = point_entry(2.0, groups)
    assert [g["n"] for g in at_2["groups"]] == [1, 1]  # run 2 stopped at x = 1
    table = markdown_table({"axis": "evaluation", "groups": [{"name": "a"}, {"name": "b"}],
                            "points": [end, at_2]})
    lines = table.splitlines()
    assert lines[0] == ("| evaluations | a: median [IQR] (n) | b: median [IQR] (n) "
                        "| a vs b: U, p, A |")
    assert lines[2] == ("| end (1-2) | 2.50 [2.25, 2.75] (2) | 5.00 [5.00, 5.00] (1) "
                        "| U 0, p 0.667, A 0.00 |")
    assert lines[3].startswith("| 2 | 2.00 [2.00, 2.00] (1) |")
