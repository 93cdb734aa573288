"""``tol evolve / replay / report`` end to end on a tiny run: kill -9 and resume, Dask, bad
input."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from ecosystem.cli.main import main
from ecosystem.experiment.store import RunStore
from tests.ecosystem.killed_commands import ROOT, kill_when, stored_rows
from tests.ecosystem.tiny_evolve import Scalar, tiny_evolve_toml, write_tiny_evolve

TINY_SETTINGS: dict[str, Scalar] = {
    "experiment.seed": 5, "experiment.inheritance": "lamarckian", "execution.workers": 2,
}


def essence(directory: Path) -> tuple[list[tuple[Any, ...]], list[tuple[Any, ...]]]:
    """What must be equal between two runs of the same seed (times and wall clocks aside)."""
    with RunStore.open(directory) as store:
        individuals = [
            (r.id, r.generation, r.slot, r.parents, r.body_genome, r.brain_genome,
             r.learned_brain, r.fitness, r.curve, r.reason)
            for r in store.individuals()
        ]
        generations = [(g.generation, g.births, g.best, g.mean, g.median, g.diversity,
                        g.population) for g in store.generations()]
    return individuals, generations


@pytest.fixture(scope="module")
def tiny_config(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_tiny_evolve(tmp_path_factory.mktemp("config"), TINY_SETTINGS)


@pytest.fixture(scope="module")
def reference_run(tiny_config: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An uninterrupted run on the local pool, in the default run directory of its cwd."""
    cwd = tmp_path_factory.mktemp("cwd")
    before = Path.cwd()
    os.chdir(cwd)
    try:
        assert main(["evolve", str(tiny_config)]) == 0
    finally:
        os.chdir(before)
    return cwd / "runs" / "tiny-5"


def test_run_directory_holds_config_database_and_recording(reference_run: Path) -> None:
    names = sorted(p.name for p in reference_run.iterdir() if not p.name.endswith(("wal", "shm")))
    assert names == ["config.toml", "run.lock", "run.rrd", "run.sqlite"]
    individuals, generations = essence(reference_run)
    assert [i[0] for i in individuals] == list(range(1, 7))
    assert [g[0] for g in generations] == [0, 1, 2]
    assert all(len(i[8]) == 2 for i in individuals if i[9] == "ok")  # a curve of 2 evaluations


def test_the_python_api_stores_the_run_tol_evolve_stores(reference_run: Path, tiny_config: Path,
                                                          tmp_path: Path) -> None:
    from ecosystem import run_evolution

    finished = run_evolution(tiny_config, tmp_path / "api")
    assert essence(finished.directory) == essence(reference_run)
    with RunStore.open(finished.directory) as api, RunStore.open(reference_run) as command:
        assert api.config_toml == command.config_toml
    assert finished.recording == tmp_path / "api" / "run.rrd" and finished.recording.is_file()


def test_sigkill_mid_generation_then_resume_equals_uninterrupted(
    reference_run: Path, tiny_config: Path, tmp_path: Path
) -> None:
    run_dir = tmp_path / "killed"
    database = run_dir / "run.sqlite"
    kill_when(["evolve", str(tiny_config), "--run", str(run_dir)],
              lambda: stored_rows(database, "individuals") >= 3)
    killed = stored_rows(database, "individuals")
    assert 3 <= killed < 6, killed  # killed inside generation 1 (ids 3, 4) or 2 (ids 5, 6)
    assert main(["evolve", "--run", str(run_dir), "--resume"]) == 0
    assert essence(run_dir) == essence(reference_run)


MID_INFANCY = """
[experiment]
name = "infancies"
seed = 8
[population]
mu = 2
offspring = 2
generations = 1
[body]
max_modules = 5
[infancy]
evaluations = 12
[episode]
seconds = 1.0
settle_s = 0.1
[recording]
rrd = false
[execution]
workers = 2
infancy_checkpoint_every = 3
"""


def test_sigkill_mid_infancy_resumes_mid_infancy_and_equals_uninterrupted(
    tmp_path: Path,
) -> None:
    config = tmp_path / "infancies.toml"
    config.write_text(MID_INFANCY)
    reference = tmp_path / "reference"  # without checkpoints: the interval changes nothing
    assert main(["evolve", str(config), "--run", str(reference),
                 "--set", "execution.infancy_checkpoint_every=0"]) == 0
    run_dir = tmp_path / "killed"
    kill_when(["evolve", str(config), "--run", str(run_dir)],
              lambda: stored_rows(run_dir / "run.sqlite", "infancy_checkpoints") >= 1,
              poll_s=0.005)
    with RunStore.open(run_dir) as store:
        checkpoints = store.checkpoints()
        unfinished = [c for c in checkpoints if c not in store.stored_ids()]
    assert unfinished, "killed between infancies, not in the middle of one"
    assert all(0 < row.evaluations < 12 for row in checkpoints.values())
    assert main(["evolve", "--run", str(run_dir), "--resume"]) == 0
    with RunStore.open(run_dir) as store:
        assert store.checkpoints() == {}
    assert essence(run_dir) == essence(reference)
    assert _terms(run_dir) == _terms(reference)


def _terms(directory: Path) -> list[dict[str, float]]:
    with RunStore.open(directory) as store:
        return [row.terms for row in store.individuals()]


def test_dask_local_cluster_with_two_workers_gives_the_same_run(
    reference_run: Path, tiny_config: Path, tmp_path: Path
) -> None:
    run_dir = tmp_path / "dask"
    code = main(["evolve", str(tiny_config), "--run", str(run_dir), "--executor", "dask",
                 "--workers", "2", "--set", "recording.rrd=false"])
    assert code == 0
    assert essence(run_dir) == essence(reference_run)


def test_replay_gives_the_stored_fitness_and_records(
    reference_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    best = max(essence(reference_run)[0], key=lambda i: i[7])
    out = tmp_path / "best.rrd"
    assert main(["replay", str(reference_run), "--individual", str(best[0]), "--rrd", str(out),
                 "--json"]) == 0
    replay = json.loads(capsys.readouterr().out)
    assert replay["same_fitness"] and replay["replayed_fitness"] == best[7]
    assert out.stat().st_size > 0


def test_report_json_and_png(reference_run: Path, tmp_path: Path,
                             capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["report", str(reference_run), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert [i["id"] for i in report["individuals"]] == list(range(1, 7))
    assert {"id", "parents", "generation", "fitness"} <= set(report["individuals"][4])
    assert report["individuals"][4]["parents"] and report["individuals"][4]["generation"] == 2
    assert {"best", "mean", "median", "diversity"} <= set(report["generations"][0])
    fitness = {i["id"]: i["fitness"] for i in report["individuals"]}
    for generation in report["generations"]:  # the statistics are those of the population
        alive = sorted(fitness[i] for i in generation["population"])
        assert len(alive) == 2  # mu
        assert generation["best"] == alive[-1]
        assert generation["mean"] == pytest.approx(sum(alive) / 2)
        assert generation["median"] == pytest.approx(sum(alive) / 2)
    png = tmp_path / "fitness.png"
    assert main(["report", str(reference_run), "--png", str(png)]) == 0
    text = capsys.readouterr().out
    assert "generation" in text and "best" in text
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _snapshot(directory: Path) -> tuple[object, ...]:
    return (essence(directory), (directory / "config.toml").read_text())


def test_bad_input_leaves_the_run_unchanged(
    reference_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    before = _snapshot(reference_run)
    # resuming with a changed experiment
    assert main(["evolve", "--run", str(reference_run), "--resume", "--seed", "9"]) == 2
    assert "changed experiment: experiment.seed (run has 5, given 9)" in capsys.readouterr().err
    # resuming with a changed experiment file
    changed = tmp_path / "changed.toml"
    changed.write_text(tiny_evolve_toml({**TINY_SETTINGS, "population.mu": 3}))
    assert main(["evolve", str(changed), "--run", str(reference_run), "--resume"]) == 2
    assert "population.mu (run has 2, given 3)" in capsys.readouterr().err
    # a new run where a run already is
    assert main(["evolve", "--run", str(reference_run)]) == 2
    assert "already holds a run" in capsys.readouterr().err
    assert _snapshot(reference_run) == before
    # a malformed config: nothing is created
    bad = tmp_path / "bad.toml"
    bad.write_text("[population]\nmu = 'many'\n")
    assert main(["evolve", str(bad), "--run", str(tmp_path / "new")]) == 2
    assert "key 'population.mu' must be an integer" in capsys.readouterr().err
    assert not (tmp_path / "new").exists()
    # a directory that is not a run
    (tmp_path / "plain").mkdir()
    for argv in (["evolve", "--run", str(tmp_path / "plain"), "--resume"],
                 ["report", str(tmp_path / "plain")],
                 ["replay", str(tmp_path / "plain"), "--individual", "1"]):
        assert main(argv) == 2
        assert "not a run directory" in capsys.readouterr().err
    assert list((tmp_path / "plain").iterdir()) == []
    # outputs that cannot be written: one line, exit 2, before anything is written
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    for argv, fragment in (
        (["report", str(reference_run), "--png", str(blocker / "x.png")], "cannot write"),
        (["replay", str(reference_run), "--individual", "1", "--rrd", str(blocker / "x.rrd")],
         "cannot write"),
        (["evolve", "--run", str(blocker / "run")], "cannot create the run directory"),
    ):
        assert main(argv) == 2
        captured = capsys.readouterr()
        assert fragment in captured.err and "Traceback" not in captured.err
        assert captured.err.count("\n") == 1
    assert _snapshot(reference_run) == before


def test_darwinian_steady_state_run(tiny_config: Path, tmp_path: Path) -> None:
    run_dir = tmp_path / "steady"
    code = main(["evolve", str(tiny_config), "--run", str(run_dir), "--inheritance", "darwinian",
                 "--workers", "1", "--set", "population.scheme=steady-state",
                 "--set", "population.births=3", "--set", "recording.rrd=false"])
    assert code == 0
    with RunStore.open(run_dir) as store:
        rows = store.individuals()
        generations = store.generations()
    assert [r.id for r in rows] == [1, 2, 3, 4, 5]
    assert all(r.learned_brain == r.brain_genome for r in rows)  # no infancy
    assert all(r.evaluations == (1 if r.reason == "ok" else 0) for r in rows)
    assert [g.generation for g in generations] == [0, 1, 2]  # births 3 and 4, then 5
    assert all(len(g.population) == 2 for g in generations)


@pytest.mark.slow
def test_default_evolve_with_no_arguments_raises_the_mean_and_keeps_the_best(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The default experiment: ``tol evolve`` alone (a few minutes on 2 cores). Its mu+lambda
    population's mean rises; its best (7.21 cm/s, born in generation 0) is kept, not beaten
    in 5 generations (the table of docs/evolution.md)."""
    monkeypatch.chdir(tmp_path)
    assert main(["evolve"]) == 0
    run_dir = tmp_path / "runs" / "default-1"
    assert (run_dir / "run.rrd").stat().st_size > 0
    with RunStore.open(run_dir) as store:
        generations = store.generations()
    assert len(generations) == 6
    assert generations[-1].mean > generations[0].mean
    bests = [g.best for g in generations]
    assert bests == sorted(bests)


def _descendants(pid: int) -> list[int]:
    """Every process below ``pid`` (the pool's forkserver and its workers), from /proc."""
    found, queue = [], [pid]
    while queue:
        parent = queue.pop()
        try:
            text = Path(f"/proc/{parent}/task/{parent}/children").read_text()
        except OSError:
            continue
        children = [int(c) for c in text.split()]
        found.extend(children)
        queue.extend(children)
    return found


@pytest.mark.parametrize("seed", [0, 1])
def test_helper_processes_killed_at_random_moments_leave_the_run_identical(
    tiny_config: Path, tmp_path: Path, seed: int
) -> None:
    import numpy as np

    # lives long enough (a few seconds of pool work) for the kills to land while it runs
    longer = [str(tiny_config), "--set", "recording.rrd=false", "--set", "episode.seconds=2",
              "--set", "infancy.evaluations=4"]
    reference_run = tmp_path / "uninterrupted"
    assert main(["evolve", *longer, "--run", str(reference_run)]) == 0
    rng = np.random.default_rng(seed)
    run_dir = tmp_path / "hunted"
    command = [sys.executable, "-m", "ecosystem.cli.main", "evolve", *longer,
               "--run", str(run_dir)]
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True, start_new_session=True)
    kills, deadline = 0, time.monotonic() + 180
    try:
        while process.poll() is None and time.monotonic() < deadline:
            time.sleep(float(rng.uniform(0.2, 1.5)))
            helpers = _descendants(process.pid)
            if helpers and kills < 4:
                victim = int(rng.choice(helpers))  # the forkserver or a worker
                with contextlib.suppress(ProcessLookupError):
                    os.kill(victim, signal.SIGKILL)
                    kills += 1
        assert process.poll() is not None, "the run hung after its helpers were killed"
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    assert process.returncode == 0, process.stderr.read() if process.stderr else ""
    assert kills >= 1
    assert essence(run_dir) == essence(reference_run)
