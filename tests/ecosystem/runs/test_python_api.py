"""The Python API of runs: the example of docs/python_api.md runs as a script without a main guard
and as notebook-style code; resume, bad input and a worker that re-imports the script are clear."""

from __future__ import annotations

import dataclasses
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import ecosystem
from ecosystem.experiment.config import EvolveConfig, with_overrides
from ecosystem.experiment.store import RunStore
from ecosystem.experiment.store_error import StoreError
from ecosystem.experiment.typed_toml import ConfigError
from ecosystem.runs.evolution import RunReporter, run_evolution
from ecosystem.runs.viewer import ViewerError, ViewerRequest

ROOT = Path(__file__).resolve().parents[3]
DOC = ROOT / "docs" / "python_api.md"
SMALL = with_overrides(EvolveConfig(), {
    "experiment.name": "api", "population.mu": 2, "population.offspring": 2,
    "population.generations": 1, "infancy.evaluations": 2, "episode.seconds": 0.3,
    "episode.settle_s": 0.1, "recording.rrd": False, "execution.workers": 1,
})


def doc_example() -> str:
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text(encoding="utf-8"), flags=re.S)
    assert len(blocks) == 1, "docs/python_api.md shows one complete example"
    return str(blocks[0])


def _environment() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def _check_output(stdout: str, directory: Path) -> None:
    assert f"triangle-of-life {ecosystem.__version__}: 2 survivors in runs/api-example" in stdout
    assert "2 generations, best per generation:" in stdout
    with RunStore.open(directory) as store:
        assert len(store.individuals()) == 4


def test_the_documented_example_runs_as_a_script_without_a_main_guard(tmp_path: Path) -> None:
    script = tmp_path / "example.py"
    script.write_text(doc_example(), encoding="utf-8")
    assert "__main__" not in script.read_text(encoding="utf-8")
    done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=_environment(),
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.count("survivors") == 1  # the workers never ran the script again
    _check_output(done.stdout, tmp_path / "runs" / "api-example")


def test_the_documented_example_runs_as_notebook_code(tmp_path: Path) -> None:
    """A notebook's ``__main__`` has no file, as code read from stdin."""
    done = subprocess.run([sys.executable, "-"], input=doc_example(), cwd=tmp_path,
                          env=_environment(), capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    _check_output(done.stdout, tmp_path / "runs" / "api-example")


SPAWN_POOL_SCRIPT = """
import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from ecosystem import run_evolution
from ecosystem.experiment.config import EvolveConfig, with_overrides

config = with_overrides(EvolveConfig(), {"population.mu": 2, "population.generations": 1,
                                         "population.offspring": 2, "recording.rrd": False})
pool = ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn"))
run_evolution(config, "runs/spawned", executor=pool)
"""


def test_a_spawn_pool_that_reimports_the_script_stops_with_a_clear_error(tmp_path: Path) -> None:
    script = tmp_path / "spawned.py"
    script.write_text(SPAWN_POOL_SCRIPT, encoding="utf-8")
    done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=_environment(),
                          capture_output=True, text=True, timeout=300)
    assert done.returncode != 0
    assert "run_evolution was called by a worker process importing the main script" in (
        done.stderr
    )
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("ecosystem.runs.evolution.EvolutionError: the worker processes of")


def test_resume_of_a_finished_run_changes_nothing_and_a_changed_experiment_is_refused(
    tmp_path: Path,
) -> None:
    directory = tmp_path / "run"
    first = run_evolution(SMALL, directory)
    assert [row.id for row in first.final_population] == sorted(
        row.id for row in first.final_population)
    assert first.best.fitness == max(row.fitness for row in first.final_population)
    again = run_evolution(None, directory, resume=True)
    assert again.final_population == first.final_population
    other = with_overrides(SMALL, {"experiment.seed": 9})
    with pytest.raises(ConfigError, match=r"changed experiment: experiment\.seed"):
        run_evolution(other, directory, resume=True)
    with pytest.raises(StoreError, match="already holds a run"):
        run_evolution(SMALL, directory)


def test_bad_input_is_refused_before_anything_is_written(tmp_path: Path) -> None:
    bad = dataclasses.replace(SMALL, infancy=dataclasses.replace(SMALL.infancy, learner="nope"))
    with pytest.raises(ConfigError, match=r"infancy\.learner"):
        run_evolution(bad, tmp_path / "never")
    assert not (tmp_path / "never").exists()
    with pytest.raises(ConfigError, match="a new run needs a config"):
        run_evolution(None, tmp_path / "never")
    with pytest.raises(ViewerError, match=r"turns off \(recording\.rrd = false\)"):
        run_evolution(SMALL, tmp_path / "never", viewer=ViewerRequest(web_port=None))
    assert not (tmp_path / "never").exists()


def test_overrides_set_keys_of_the_config_and_the_reporter_hears_the_start(
        tmp_path: Path) -> None:
    heard: list[str] = []

    class Listener(RunReporter):
        def checked(self, config: EvolveConfig) -> None:
            heard.append(f"checked seed {config.experiment.seed}")

        def opened(self, directory: Path) -> None:
            heard.append(f"opened {directory.name}")

    run = run_evolution(SMALL, tmp_path / "seeded", overrides={"experiment.seed": 4},
                        reporter=Listener(), progress=lambda _: heard.append("birth"))
    assert run.config.experiment.seed == 4
    assert heard[:3] == ["checked seed 4", "opened seeded", "birth"]
    assert heard.count("birth") == 1 + 4  # at the start, then after each of the four births


def test_version_comes_from_the_package_metadata() -> None:
    from importlib.metadata import version

    assert ecosystem.__version__ == version(ecosystem.DISTRIBUTION)
    done = subprocess.run([sys.executable, "-m", "ecosystem.cli.main", "--version"],
                          cwd=ROOT, env=_environment(), capture_output=True, text=True, check=True)
    assert done.stdout.strip() == f"tol {ecosystem.__version__}"
