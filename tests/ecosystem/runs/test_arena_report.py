"""Arena reports from a small hand-made store: fitness over birth windows, counts, individuals,
events, strict JSON, the PNG, and clear errors for damaged stores."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from ecosystem.experiment.arena_rows import ArenaEvent, ArenaIndividual, CensusRow
from ecosystem.experiment.arena_store import ArenaStore
from ecosystem.experiment.store_error import StoreError
from ecosystem.runs.arena_report import arena_report, plot_arena, report_json


def individual(robot_id: int, parents: tuple[int, ...], origin: str, born_s: float, *,
               died_s: float | None = None, cause: str | None = None,
               fitness: float = 0.0) -> ArenaIndividual:
    return ArenaIndividual(id=robot_id, parents=parents, origin=origin, born_s=born_s,
                           died_s=died_s, cause=cause, body_genome="{}", brain_genome="{}",
                           learned_brain="{}", fitness=fitness, infancy_fitness=fitness,
                           windows=1, curve=(fitness,), descriptors={"size": 3.0})


class Events:
    """Numbers events in order and stores them."""

    def __init__(self, store: ArenaStore):
        self.store, self.seq = store, 0

    def __call__(self, t: float, kind: str, subject: int | None, others: tuple[int, ...] = (),
                 rows: tuple[ArenaIndividual, ...] = (), **detail: object) -> None:
        self.store.record(ArenaEvent(seq=self.seq, time_s=t, kind=kind, subject=subject,
                                     others=others, detail=dict(detail)), rows)
        self.seq += 1


def birth(emit: Events, t: float, child: int, parents: tuple[int, ...], origin: str,
          fitness: list[float]) -> None:
    emit(t, "birth", child, parents, (individual(child, parents, origin, t),), origin=origin,
         x_m=0.0, y_m=0.0, yaw_rad=0.0, population=len(fitness) + 1,
         population_fitness=fitness)


@pytest.fixture()
def run_dir(tmp_path: Path) -> Path:
    """Two initial robots, 12 births (one a reseed), two deaths, matings and a miscarriage."""
    path = tmp_path / "run"
    with ArenaStore.create(path, '[arena]\nscheme = "autonomous"\n') as store:
        emit = Events(store)
        for i in (0, 1):
            birth(emit, 0.0, i, (), "initial", [])
        for k in range(12):  # births 1..12: population fitness rising with births
            child, t = 2 + k, 15.0 * (k + 1)
            origin = "reseed" if k == 11 else "birth"
            parents = () if origin == "reseed" else (0, 1)
            if origin == "birth":
                emit(t, "mating", 0, (1,), outcome="conceived", child=child)
            birth(emit, t, child, parents, origin, [float(k), float(k + 1), float(k + 2)])
            if origin == "reseed":
                emit(t, "reseed", child, population=3)
        emit(100.0, "mating", 0, (1,), outcome="no room")
        emit(101.0, "miscarriage", 99, (0, 1), reason="no core")
        emit(150.0, "death", 0, rows=(individual(0, (), "initial", 0.0, died_s=150.0,
                                                 cause="max_age", fitness=2.5),),
             cause="max_age", age_s=150.0, fitness=2.5)
        emit(160.0, "death", 3, rows=(individual(3, (0, 1), "birth", 30.0, died_s=160.0,
                                                 cause="flung", fitness=0.0),),
             cause="flung", age_s=130.0, fitness=math.nan)
        for second in range(0, 181, 30):
            store.write_census(CensusRow(time_s=float(second), population=2 + second // 15,
                                         adults=1, births=second // 15, deaths=0,
                                         median_fitness=1.0 if second else math.nan,
                                         best_fitness=2.0))
    return path


def test_fitness_over_birth_windows_pools_each_births_population(run_dir: Path) -> None:
    report = arena_report(run_dir, window=10)
    first, second = report["windows"]
    assert (first["first"], first["last"], first["births"], first["samples"]) == (1, 10, 10, 30)
    values = sorted(v for k in range(10) for v in (k, k + 1, k + 2))
    assert first["median"] == pytest.approx(5.5)
    assert first["q1"] <= first["median"] <= first["q3"]
    assert values[0] <= first["q1"] and first["q3"] <= values[-1]
    assert (second["first"], second["last"], second["births"]) == (11, 12, 2)
    assert second["median"] > first["median"]
    assert [p["median"] for p in report["per_birth"]] == [k + 1.0 for k in range(12)]
    assert report["scheme"] == "autonomous"


def test_counts_individuals_and_events(run_dir: Path) -> None:
    report = arena_report(run_dir)
    assert report["counts"] == {
        "births": 12, "initial": 2, "deaths": {"flung": 1, "max_age": 1}, "matings": 12,
        "conceived": 11, "miscarriages": 1, "reseeds": 1,
    }
    by_id = {i["id"]: i for i in report["individuals"]}
    assert len(by_id) == 14
    assert by_id[0] == {
        "id": 0, "parents": [], "origin": "initial", "born_s": 0.0, "died_s": 150.0,
        "cause": "max_age", "fitness": 2.5, "infancy_fitness": 2.5, "windows": 1,
    }
    assert by_id[3]["cause"] == "flung"
    assert by_id[5]["parents"] == [0, 1] and by_id[5]["died_s"] is None
    events = report["events"]
    assert [e["seq"] for e in events] == list(range(len(events)))
    assert set(events[0]) == {"seq", "time_s", "kind", "subject", "others", "detail"}
    assert events[-1]["detail"] == {"cause": "flung", "age_s": 130.0, "fitness": None}  # NaN
    assert report["census"][0]["median_fitness"] is None
    assert json.loads(report_json(report))["counts"]["births"] == 12  # strict JSON


def test_plot_writes_a_png(run_dir: Path, tmp_path: Path) -> None:
    png = plot_arena(arena_report(run_dir), tmp_path / "plots" / "arena.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_an_empty_run_reports_without_windows(tmp_path: Path) -> None:
    ArenaStore.create(tmp_path / "empty", "").close()
    report = arena_report(tmp_path / "empty")
    assert report["windows"] == [] and report["counts"]["births"] == 0
    plot_arena(report, tmp_path / "empty.png")


def test_missing_or_damaged_stores_name_the_run(tmp_path: Path, run_dir: Path) -> None:
    with pytest.raises(StoreError, match="nothing-here"):
        arena_report(tmp_path / "nothing-here")
    damaged = tmp_path / "damaged"
    damaged.mkdir()
    (damaged / "arena.sqlite").write_bytes(b"this is not a database" * 100)
    with pytest.raises(StoreError, match="damaged"):
        arena_report(damaged)
    with pytest.raises(ValueError, match="window"):
        arena_report(run_dir, window=0)
