"""Sweep plans: seeds and grid parsing, groups and run directories, continuing a sweep."""

from __future__ import annotations

from pathlib import Path

import pytest

from ecosystem.runs.sweep_plan import (
    GridAxis,
    SweepError,
    SweepPlan,
    check_grid,
    config_kind,
    continued,
    parse_grid_axis,
    parse_seeds,
)


def test_seeds_ranges_and_lists_in_order_each_once() -> None:
    assert parse_seeds("1-3") == (1, 2, 3)
    assert parse_seeds("5,1-2,2,7-8") == (5, 1, 2, 7, 8)
    for bad in ("", "a", "3-1", "-2", "1-x"):
        with pytest.raises(SweepError, match="--seeds"):
            parse_seeds(bad)


def test_grid_values_are_toml_values_split_outside_brackets() -> None:
    axis = parse_grid_axis("experiment.inheritance=lamarckian,baldwinian")
    assert axis == GridAxis(key="experiment.inheritance", values=("lamarckian", "baldwinian"))
    assert parse_grid_axis("population.mu=4, 8").values == (4, 8)
    assert parse_grid_axis("brain.options=[1, 2],[3]").values == ([1, 2], [3])
    assert parse_grid_axis('experiment.name="a,b",c').values == ("a,b", "c")
    for bad in ("mu=4,8", "population.mu", "population.mu=", "population.mu=4,,8",
                "population.mu=4,4"):
        with pytest.raises(SweepError, match="--grid"):
            parse_grid_axis(bad)


def test_grid_may_not_repeat_a_key_or_set_the_seed() -> None:
    with pytest.raises(SweepError, match="given twice"):
        check_grid([GridAxis(key="population.mu", values=(1,)),
                    GridAxis(key="population.mu", values=(2,))])
    with pytest.raises(SweepError, match="--seeds"):
        check_grid([GridAxis(key="experiment.seed", values=(1, 2))])


def _plan(seeds: tuple[int, ...] = (1, 2), config: str = "[experiment]\n") -> SweepPlan:
    return SweepPlan(kind="evolve", config_toml=config, seeds=seeds, grid=(
        GridAxis(key="experiment.inheritance", values=("lamarckian", "baldwinian")),
        GridAxis(key="body.crossover_probability", values=(0.5,)),
        GridAxis(key="brain.crossover_probability", values=(0.0, 1.0)),
    ))


def test_groups_are_the_grid_product_named_by_short_keys_unless_ambiguous() -> None:
    names = [name for name, _ in _plan().groups()]
    assert len(names) == 4
    assert names[0] == ("inheritance=lamarckian,body.crossover_probability=0.5,"
                        "brain.crossover_probability=0.0")
    assert names[3].startswith("inheritance=baldwinian,")


def test_runs_go_seed_by_seed_into_one_directory_each() -> None:
    runs = _plan().runs()
    assert [r.seed for r in runs] == [1, 1, 1, 1, 2, 2, 2, 2]
    assert len({r.directory for r in runs}) == 8
    assert runs[0].overrides == {"experiment.inheritance": "lamarckian",
                                 "body.crossover_probability": 0.5,
                                 "brain.crossover_probability": 0.0, "experiment.seed": 1}
    assert runs[4].directory.name == "seed-2"
    assert runs[4].directory.parent == runs[0].directory.parent
    plain = SweepPlan(kind="evolve", config_toml="", seeds=(3,)).runs()
    assert [(r.group, r.directory) for r in plain] == [("", Path("seed-3"))]


def test_manifest_round_trip() -> None:
    plan = _plan()
    assert SweepPlan.from_manifest(plan.manifest(), "m") == plan
    with pytest.raises(SweepError, match="not a sweep manifest"):
        SweepPlan.from_manifest({"kind": "evolve"}, "m")


def test_a_continued_sweep_keeps_its_config_and_grid_and_may_add_seeds() -> None:
    stored = _plan(seeds=(1, 2))
    assert continued(stored, _plan(seeds=(2, 3)), "dir").seeds == (1, 2, 3)
    rerun = continued(stored, _plan(config="[experiment]\n[execution]\nworkers = 8\n"), "dir")
    assert rerun.config_toml == stored.config_toml  # the executor never changes results
    with pytest.raises(SweepError, match="different config"):
        continued(stored, _plan(config="[population]\nmu = 3\n"), "dir")
    regridded = SweepPlan(kind="evolve", config_toml=stored.config_toml, seeds=(1,))
    with pytest.raises(SweepError, match="different grid"):
        continued(stored, regridded, "dir")


def test_arena_configs_are_recognized_by_their_own_tables() -> None:
    assert config_kind("[experiment]\nname = 'x'\n", "f") == "evolve"
    assert config_kind("[central]\nbirths = 3\n", "f") == "arena"
    with pytest.raises(SweepError, match="malformed"):
        config_kind("[", "f")
