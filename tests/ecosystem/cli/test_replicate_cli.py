"""``tol replicate`` and ``tol report`` across runs, end to end on tiny runs: every run is the
run ``tol evolve`` makes, a sweep killed by kill -9 continues to the same runs, reports with
statistics across runs (of different lengths too), arena sweeps, refusals."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from ecosystem.cli.main import main
from ecosystem.experiment.store import RunStore
from tests.ecosystem.killed_commands import kill_when, stored_rows
from tests.ecosystem.tiny_evolve import Scalar, tiny_evolve_toml, write_tiny_evolve

TINY_SETTINGS: dict[str, Scalar] = {"recording.rrd": False}
GRID = ["--seeds", "1-2", "--grid", "experiment.inheritance=lamarckian,baldwinian"]
RUNS = [f"inheritance={mode}/seed-{seed}" for seed in (1, 2)
        for mode in ("lamarckian", "baldwinian")]


def essence(directory: Path) -> tuple[list[tuple[Any, ...]], list[tuple[Any, ...]]]:
    """What must be equal between two runs of the same config (times aside)."""
    with RunStore.open(directory) as store:
        individuals = [(r.id, r.parents, r.body_genome, r.brain_genome, r.learned_brain,
                        r.fitness, r.curve, r.reason) for r in store.individuals()]
        generations = [(g.generation, g.best, g.median, g.population)
                       for g in store.generations()]
    return individuals, generations


@pytest.fixture(scope="module")
def tiny_config(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_tiny_evolve(tmp_path_factory.mktemp("config"), TINY_SETTINGS)


@pytest.fixture(scope="module")
def sweep(tiny_config: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An uninterrupted sweep: 2 inheritance modes x 2 seeds on a pool of 2 workers."""
    out = tmp_path_factory.mktemp("sweep") / "lvb"
    assert main(["replicate", str(tiny_config), *GRID, "--out", str(out), "--workers", "2"]) == 0
    return out


def test_every_run_is_the_run_tol_evolve_makes(sweep: Path, tiny_config: Path,
                                               tmp_path: Path) -> None:
    assert sorted(str(p.parent.relative_to(sweep)) for p in sweep.rglob("run.sqlite")) == \
        sorted(RUNS)
    alone = tmp_path / "alone"
    assert main(["evolve", str(tiny_config), "--seed", "2", "--inheritance", "baldwinian",
                 "--run", str(alone), "--workers", "1"]) == 0
    assert essence(alone) == essence(sweep / "inheritance=baldwinian" / "seed-2")
    # a sweep's run is a normal run: tol evolve resumes it (finished: nothing changes)
    before = essence(sweep / RUNS[0])
    assert main(["evolve", "--run", str(sweep / RUNS[0]), "--resume", "--workers", "1"]) == 0
    assert essence(sweep / RUNS[0]) == before


def test_started_again_a_finished_sweep_runs_nothing(
    sweep: Path, tiny_config: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    before = [essence(sweep / run) for run in RUNS]
    assert main(["replicate", str(tiny_config), *GRID, "--out", str(sweep), "--json"]) == 0
    outcomes = json.loads(capsys.readouterr().out)["runs"]
    assert [o["state"] for o in outcomes] == ["done"] * 4
    assert [essence(sweep / run) for run in RUNS] == before


def _stored(out: Path) -> int:
    return sum(stored_rows(database, "individuals") for database in out.rglob("run.sqlite"))


def test_a_killed_sweep_continues_to_the_same_runs(
    sweep: Path, tiny_config: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "killed"
    kill_when(["replicate", str(tiny_config), *GRID, "--out", str(out), "--workers", "2"],
              lambda: _stored(out) >= 5)
    killed = _stored(out)
    assert 5 <= killed < 4 * 6, killed
    # the runs so far have different lengths: the report counts each where it has values
    assert main(["report", str(out), "--json", "--x", "generation"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert sum(len(g["runs"]) for g in report["groups"]) >= 2
    for group in report["groups"]:
        ends = [r["end_x"] for r in group["runs"] if r["end_x"] is not None]
        band = group["band"]
        assert band["n"] == [sum(end >= x for end in ends) for x in band["x"]]
    # started again without CONFIG it continues as it was started, here in one process
    assert main(["replicate", "--out", str(out), "--workers", "1"]) == 0
    assert [essence(out / run) for run in RUNS] == [essence(sweep / run) for run in RUNS]


def test_a_sweep_on_a_dask_cluster_gives_the_same_runs(sweep: Path, tiny_config: Path,
                                                      tmp_path: Path) -> None:
    out = tmp_path / "dask"
    assert main(["replicate", str(tiny_config), "--seeds", "2", "--grid",
                 "experiment.inheritance=lamarckian", "--out", str(out), "--executor", "dask",
                 "--workers", "2"]) == 0
    run = "inheritance=lamarckian/seed-2"
    assert essence(out / run) == essence(sweep / run)


def test_report_across_a_sweep_tests_the_groups(
    sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    png = tmp_path / "figure" / "lvb.png"
    assert main(["report", str(sweep), "--at", "4,8", "--png", str(png), "--pdf",
                 "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert [g["name"] for g in report["groups"]] == ["inheritance=lamarckian",
                                                   "inheritance=baldwinian"]
    assert [len(g["runs"]) for g in report["groups"]] == [2, 2]
    assert report["axis"] == "evaluation" and report["y_label"] == "best speed so far (cm/s)"
    assert [p["x"] for p in report["points"]] == ["end", 4, 8]
    end = report["points"][0]
    ends = sorted(r["end"] for r in report["groups"][0]["runs"])
    assert end["groups"][0]["n"] == 2
    assert end["groups"][0]["median"] == pytest.approx(sum(ends) / 2)
    (comparison,) = end["comparisons"]
    assert (comparison["n_a"], comparison["n_b"]) == (2, 2)
    assert 0.0 <= comparison["vargha_delaney_a"] <= 1.0 and 0.0 < comparison["p"] <= 1.0
    assert comparison["u"] == pytest.approx(comparison["vargha_delaney_a"] * 4)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.with_suffix(".pdf").read_bytes()[:5] == b"%PDF-"
    # the Markdown table by default
    assert main(["report", str(sweep), "--x", "generation", "--statistic", "median"]) == 0
    text = capsys.readouterr().out
    assert "| generation | inheritance=lamarckian: median [IQR] (n) |" in text
    assert "U " in text and ", A " in text


def test_loose_runs_are_grouped_by_what_differs_besides_the_seed(
    sweep: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    runs = [str(sweep / run) for run in RUNS]
    assert main(["report", *runs, "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert [g["name"] for g in report["groups"]] == ["inheritance=lamarckian",
                                                   "inheritance=baldwinian"]
    assert main(["report", runs[0], runs[2], "--json"]) == 0  # one mode, two seeds
    (group,) = json.loads(capsys.readouterr().out)["groups"]
    assert group["name"] == "tiny" and [r["seed"] for r in group["runs"]] == [1, 2]


def test_one_run_keeps_its_own_report(sweep: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["report", str(sweep / RUNS[0]), "--json"]) == 0
    assert [i["id"] for i in json.loads(capsys.readouterr().out)["individuals"]] == \
        list(range(1, 7))
    assert main(["report", str(sweep / RUNS[0]), "--at", "3"]) == 2
    assert "across runs" in capsys.readouterr().err


def test_refusals_leave_nothing_behind(
    sweep: Path, tiny_config: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    fresh = tmp_path / "fresh"
    assert main(["replicate", str(tiny_config), "--seeds", "1", "--grid",
                 "population.nope=1,2", "--out", str(fresh)]) == 2
    assert "population.nope" in capsys.readouterr().err and not fresh.exists()
    assert main(["replicate", str(tiny_config), "--seeds", "1", "--grid", "infancy.learner=neat",
                 "--out", str(fresh)]) == 2
    assert "infancy.learner" in capsys.readouterr().err and not fresh.exists()
    before = (sweep / "sweep.json").read_text()
    assert main(["replicate", str(tiny_config), *GRID, "--set", "population.mu=3",
                 "--out", str(sweep)]) == 2
    assert "different config" in capsys.readouterr().err
    assert (sweep / "sweep.json").read_text() == before
    assert main(["replicate", str(tiny_config), "--out", str(fresh)]) == 2
    assert "--seeds" in capsys.readouterr().err
    assert main(["replicate", str(tiny_config), "--seeds", "1", "--out", str(fresh),
                 "--scheduler", "nonsense"]) == 2
    assert "scheduler address" in capsys.readouterr().err and not fresh.exists()
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    assert main(["replicate", str(tiny_config), "--seeds", "1", "--out", str(blocker)]) == 2
    assert "not a directory" in capsys.readouterr().err
    assert main(["report", str(tmp_path)]) == 2
    assert "not a run directory, and none in it" in capsys.readouterr().err
    assert main(["report", str(tmp_path / "missing"), str(sweep)]) == 2
    assert "no such run directory" in capsys.readouterr().err


def test_an_arena_sweep_and_its_report_per_birth(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    config = tmp_path / "arena.toml"
    config.write_text(
        "[arena]\ninitial_population = 4\nmax_population = 5\nsize_m = 5.0\nwindow_s = 1.0\n"
        "checkpoint_interval_s = 4.0\n[infancy]\nevaluations = 3\n"
        "[central]\nbirths = 3\ninsertion_interval_s = 4.0\n[recording]\nrrd = false\n"
    )
    out = tmp_path / "arena-sweep"
    assert main(["replicate", str(config), "--seeds", "1-2", "--out", str(out),
                 "--workers", "1", "--json"]) == 0
    outcomes = json.loads(capsys.readouterr().out)["runs"]
    assert [(o["seed"], o["state"], o["size"]) for o in outcomes] == [(1, "new", 3),
                                                                      (2, "new", 3)]
    assert main(["report", str(out), "--window", "1", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["axis"] == "birth"
    assert report["groups"][0]["band"]["x"] == [1.0, 2.0, 3.0]
    assert report["groups"][0]["band"]["n"] == [2, 2, 2]
    assert main(["report", str(out), "--x", "evaluation"]) == 2
    assert "per birth" in capsys.readouterr().err


def test_a_sweeps_runs_grow_their_recordings_as_tol_evolve_does(
    tiny_config: Path, tmp_path: Path
) -> None:
    from tests.ecosystem.rrd_reading import rows_per_entity

    recorded = tmp_path / "recorded.toml"
    recorded.write_text(tiny_evolve_toml({"recording.rrd": True}))
    out = tmp_path / "sweep"
    assert main(["replicate", str(recorded), "--seeds", "1", "--out", str(out),
                 "--workers", "1"]) == 0
    (run,) = [p.parent for p in out.rglob("run.sqlite")]
    rrd = run / "run.rrd"
    verify = subprocess.run([sys.executable, "-m", "rerun", "rrd", "verify", str(rrd)],
                            capture_output=True, text=True, check=False)
    assert verify.returncode == 0, verify.stderr
    with RunStore.open(run) as store:
        ids = [r.id for r in store.individuals()]
    entities = rows_per_entity(rrd)
    assert all(any(e.lstrip("/").startswith(f"individuals/{i}/") for e in entities) for i in ids)
