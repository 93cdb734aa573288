"""Arena life end to end: placement, infancy on windows, determinism, kill -9 and resume."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ecosystem.experiment.arena_config import (
    ArenaConfig,
    arena_config_to_toml,
    with_arena_overrides,
)
from ecosystem.experiment.arena_store import ArenaStore
from ecosystem.life.arena.engine import Arena
from ecosystem.runs.arena_run import run_arena

SMALL = {
    "arena.initial_population": 4, "arena.max_population": 5, "arena.size_m": 5.0,
    "arena.window_s": 1.0, "arena.checkpoint_interval_s": 4.0, "infancy.evaluations": 3,
    "central.births": 3, "central.insertion_interval_s": 4.0, "recording.rrd": False,
}


def _config(**changes: object) -> ArenaConfig:
    return with_arena_overrides(ArenaConfig(), {**SMALL, **changes})


def _stored(run: Path) -> tuple[list[object], list[object], list[object]]:
    """Events, individuals and census rows (NaN as None, so that equal runs compare equal)."""
    with ArenaStore.open(run) as store:
        census = [tuple(None if isinstance(v, float) and math.isnan(v) else v
                        for v in vars(row).values()) for row in store.census()]
        return store.events(), store.individuals(), census


def test_a_central_run_places_in_the_circle_and_newborns_learn_on_windows(tmp_path: Path) -> None:
    summary = run_arena(_config(), tmp_path / "run")
    assert summary.finished and summary.births == 3
    events, individuals, _ = _stored(tmp_path / "run")
    births = [e for e in events if e.kind == "birth"]
    assert len(births) == 4 + 3
    assert all(math.hypot(e.detail["x_m"], e.detail["y_m"]) <= 2.0 for e in births)
    children = [e for e in births if e.detail["origin"] == "birth"]
    assert all(len(e.others) == 2 for e in children)
    matured = {e.subject: e.time_s for e in events if e.kind == "mature"}
    for row in individuals:
        if row.id in matured:  # settle 1 s, then 3 windows of 1 s
            assert matured[row.id] == pytest.approx(row.born_s + 1.0 + 3.0, abs=0.11)
            assert row.curve[:3] and max(row.curve[:3]) == row.infancy_fitness
            born_is_best = row.curve.index(row.infancy_fitness) == 0  # the born brain runs first
            assert (row.learned_brain == row.brain_genome) == born_is_best


def test_the_same_seed_gives_the_same_arena_and_another_seed_another(tmp_path: Path) -> None:
    run_arena(_config(), tmp_path / "a")
    run_arena(_config(), tmp_path / "b")
    run_arena(_config(**{"experiment.seed": 2}), tmp_path / "c")
    a, b, c = (_stored(tmp_path / name) for name in "abc")
    assert a == b
    assert a[1] != c[1]


def test_a_run_stopped_and_resumed_equals_one_never_stopped(tmp_path: Path) -> None:
    run_arena(_config(), tmp_path / "whole")
    run_arena(_config(), tmp_path / "parts", until_s=6.3)
    assert not ArenaStore.open(tmp_path / "parts").meta().get("finished_s")
    run_arena(None, tmp_path / "parts", resume=True)
    assert _stored(tmp_path / "parts") == _stored(tmp_path / "whole")


def test_a_darwinian_arena_has_no_infancy(tmp_path: Path) -> None:
    run_arena(_config(**{"experiment.inheritance": "darwinian"}), tmp_path / "run")
    events, individuals, _ = _stored(tmp_path / "run")
    assert not [e for e in events if e.kind == "mature"]
    assert all(row.learned_brain == row.brain_genome for row in individuals)


def test_an_autonomous_arena_reseeds_and_its_robots_die_of_age(tmp_path: Path) -> None:
    config = _config(**{"arena.scheme": "autonomous", "autonomous.max_age_s": 8.0,
                        "autonomous.min_population": 3, "autonomous.duration_s": 12.0,
                        "autonomous.mating_distance_m": 1.5, "autonomous.cooldown_s": 2.0})
    run_arena(config, tmp_path / "run")
    events, individuals, census = _stored(tmp_path / "run")
    deaths = [e for e in events if e.kind == "death"]
    assert any(e.detail["cause"] == "age" for e in deaths)
    assert all(e.detail["age_s"] <= 8.0 + 1e-6 for e in deaths if e.detail["cause"] == "age")
    assert [e for e in events if e.kind == "reseed"]
    assert all(row[1] >= 3 for row in census)  # (time_s, population, ...)
    for mating in (e for e in events if e.kind == "mating"):
        parents = [r for r in individuals if r.id in (mating.subject, *mating.others)]
        assert all(mating.time_s >= r.born_s + 1.0 + 3.0 - 1e-6 for r in parents)


def test_the_arena_api_refuses_a_second_run_and_a_finished_resume(tmp_path: Path) -> None:
    from ecosystem.experiment.store_error import StoreError

    run_arena(_config(), tmp_path / "run")
    with pytest.raises(StoreError, match="already holds an arena run"):
        run_arena(_config(), tmp_path / "run")
    with pytest.raises(StoreError, match="has finished"):
        run_arena(None, tmp_path / "run", resume=True)


def test_kill_9_at_any_moment_then_resume_loses_and_duplicates_nothing(tmp_path: Path) -> None:
    config = _config(**{"central.births": 6})
    run_arena(config, tmp_path / "whole")
    toml = tmp_path / "arena.toml"
    toml.write_text(arena_config_to_toml(config), encoding="utf-8")
    command = [sys.executable, "-m", "ecosystem.cli.main", "arena", str(toml), "--run",
               str(tmp_path / "killed")]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               cwd=Path(__file__).resolve().parents[3])
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:  # kill after the second checkpoint, mid-way
        if (tmp_path / "killed" / "arena.sqlite").exists():  # complete once it exists
            with ArenaStore.open(tmp_path / "killed") as store:
                checkpoint = store.latest_checkpoint()
            if checkpoint is not None and checkpoint[0] >= 8.0:
                break
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    before, _, _ = _stored(tmp_path / "killed")
    resumed = subprocess.run([*command[:4], "--run", str(tmp_path / "killed"), "--resume"],
                             capture_output=True, text=True,
                             cwd=Path(__file__).resolve().parents[3])
    assert resumed.returncode == 0, resumed.stderr
    after = _stored(tmp_path / "killed")
    assert after == _stored(tmp_path / "whole")
    assert after[0][: len(before)] == before


def test_a_bad_arena_config_exits_2_naming_the_key(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[central]\nbirths = -4\n", encoding="utf-8")
    result = subprocess.run([sys.executable, "-m", "ecosystem.cli.main", "arena", str(bad),
                             "--run", str(tmp_path / "run")], capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "central.births" in result.stderr
    assert not (tmp_path / "run").exists()


def test_an_arena_can_be_driven_without_store_or_recording() -> None:
    arena = Arena.new(_config())
    arena.run(until_s=3.0)
    assert math.isclose(arena.time_s, 3.0, abs_tol=1e-9) and len(arena.residents) >= 1
    arena.close()


def test_an_arena_of_cppn_grown_bodies_lives_and_breeds(tmp_path: Path) -> None:
    summary = run_arena(_config(**{"body.encoding": "cppn", "central.births": 1}), tmp_path / "r")
    assert summary.finished and summary.births == 1
    _, individuals, _ = _stored(tmp_path / "r")
    assert all('"cppn-body"' in row.body_genome for row in individuals)


def test_a_damaged_checkpoint_is_a_store_error_and_the_run_is_left_as_it_was(
    tmp_path: Path,
) -> None:
    import sqlite3

    from ecosystem.experiment.store_error import StoreError

    run_arena(_config(), tmp_path / "run", until_s=5.0)
    database = tmp_path / "run" / "arena.sqlite"
    with sqlite3.connect(database) as connection:
        connection.execute("UPDATE checkpoints SET state = ?", (b"\x80\x05garbage",))
    events_before = _stored(tmp_path / "run")[0]
    with pytest.raises(StoreError, match=r"checkpoint at .* cannot be read"):
        run_arena(None, tmp_path / "run", resume=True)
    assert _stored(tmp_path / "run")[0] == events_before
