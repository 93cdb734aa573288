"""Every experiment file in experiments/: documented in its first line, loading and valid, and one
per infancy learner of the papers (RL PoWER, its (10+1)-ES variant, SPSA, HyperNEAT)."""

from __future__ import annotations

from pathlib import Path

import pytest

from ecosystem.experiment.arena_config import load_arena_config
from ecosystem.experiment.config import EvolveConfig, check_components, load_config

EXPERIMENTS = Path(__file__).resolve().parents[1] / "experiments"
FILES = sorted(EXPERIMENTS.glob("*.toml"))


def load(path: Path) -> EvolveConfig:
    """An experiment file, checked as its command checks it (arena files by their own loader)."""
    if path.name.startswith("arena_"):
        return load_arena_config(path).breeding_config()  # validated with its components
    config = load_config(path)
    check_components(config, str(path))
    return config


@pytest.mark.parametrize("path", FILES, ids=[p.name for p in FILES])
def test_an_experiment_file_starts_with_a_comment_and_loads(path: Path) -> None:
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert first.startswith("# ") and len(first) > 20
    load(path)


def test_there_is_an_experiment_per_infancy_learner_of_the_papers() -> None:
    configs = [load(path) for path in FILES]
    pairs = {(c.infancy.learner, c.brain.name) for c in configs}
    for learner in ("power", "power-es", "spsa"):
        assert any(pair[0] == learner for pair in pairs), learner
    assert ("neat", "cppn-cpg") in pairs  # HyperNEAT: NEAT evolves the CPPN of a CPPN-CPG brain


def test_the_default_experiment_learns_as_the_papers_do() -> None:
    assert load(EXPERIMENTS / "default.toml").infancy.learner in ("power", "spsa")
