"""Run configuration: defaults = experiments/default.toml, clear errors naming the key."""

from __future__ import annotations

from pathlib import Path

import pytest

from ecosystem.experiment.config import (
    EvolveConfig,
    config_to_toml,
    identity_differences,
    load_config,
    parse_config,
    with_overrides,
)
from ecosystem.experiment.typed_toml import ConfigError, parse_assignment
from tests.ecosystem.tiny_evolve import tiny_evolve_toml

ROOT = Path(__file__).resolve().parents[3]


def test_builtin_defaults_are_experiments_default_toml() -> None:
    assert load_config(ROOT / "experiments" / "default.toml") == EvolveConfig()


def test_the_tiny_end_to_end_experiment_is_the_default_one_cut_down() -> None:
    tiny = parse_config(tiny_evolve_toml({"experiment.seed": 5, "recording.rrd": False}))
    assert tiny == with_overrides(EvolveConfig(), {
        "experiment.name": "tiny", "experiment.seed": 5, "population.mu": 2,
        "population.offspring": 2, "population.generations": 2, "body.max_modules": 5,
        "infancy.evaluations": 2, "episode.seconds": 0.4, "episode.settle_s": 0.1,
        "recording.rrd": False,
    })
    changed = parse_config(tiny_evolve_toml({"population.mu": 3, "experiment.name": "a \"b\""}))
    assert (changed.population.mu, changed.experiment.name) == (3, 'a "b"')


EVOLVE_EXPERIMENTS = ("default.toml", "steady_state.toml", "lamarck_vs_baldwin.toml")


@pytest.mark.parametrize("name", EVOLVE_EXPERIMENTS)
def test_every_shipped_experiment_loads_and_round_trips(name: str) -> None:
    config = load_config(ROOT / "experiments" / name)
    assert parse_config(config_to_toml(config)) == config


def test_shipped_experiments_follow_paper_001() -> None:
    steady = load_config(ROOT / "experiments" / "steady_state.toml")  # sec. 2.5
    assert steady.population.scheme == "steady-state" and steady.population.tournament == 4
    assert (steady.brain.name, steady.infancy.learner) == ("spline", "power")
    lvb = load_config(ROOT / "experiments" / "lamarck_vs_baldwin.toml")  # sec. 2.6
    assert (lvb.brain.name, lvb.infancy.learner) == ("cppn-cpg", "neat")


def test_toml_round_trip_of_a_modified_config() -> None:
    config = with_overrides(EvolveConfig(), {
        "experiment.inheritance": "baldwinian", "population.scheme": "steady-state",
        "brain.options": {"coupling": 2, "name": "x"}, "episode.seconds": 2,
    })
    assert parse_config(config_to_toml(config)) == config
    assert config.episode.seconds == 2.0 and isinstance(config.episode.seconds, float)


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("[population]\nmuu = 3\n", "unknown key 'population.muu'"),
        ("[populations]\nmu = 3\n", "unknown section 'populations'"),
        ("[population]\nmu = 'eight'\n", "key 'population.mu' must be an integer"),
        ("[population]\nmu = 2.5\n", "key 'population.mu' must be an integer"),
        ("[population]\nmu = true\n", "key 'population.mu' must be an integer"),
        ("[episode]\nseconds = 'long'\n", "key 'episode.seconds' must be a number"),
        ("[experiment]\ninheritance = 'lysenko'\n", "key 'experiment.inheritance' must be one of"),
        ("[population]\nscheme = 'comma'\nmu = 5\noffspring = 3\n", "key 'population.offspring'"),
        ("[population]\nmu = 0\n", "key 'population.mu' must be in [1, 10,000]"),
        ("[brain]\nmutation_rate = 1.5\n", "key 'brain.mutation_rate' must be a probability"),
        ("[recording]\nrrd = 1\n", "key 'recording.rrd' must be true or false"),
        ("[population\nmu = 3\n", "malformed TOML"),
        ("population = 3\n", "'population' must be a table"),
    ],
)
def test_bad_config_names_the_key(text: str, fragment: str, tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ConfigError) as error:
        load_config(path)
    assert fragment in str(error.value)
    assert str(path) in str(error.value)


def test_missing_file_is_a_config_error(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read"):
        load_config(tmp_path / "absent.toml")


def test_overrides_and_assignments() -> None:
    assert parse_assignment("population.mu=8") == ("population.mu", 8)
    assert parse_assignment("brain.name=sine") == ("brain.name", "sine")
    assert parse_assignment("episode.seconds = 2.5") == ("episode.seconds", 2.5)
    config = with_overrides(EvolveConfig(), dict([parse_assignment("population.mu=8")]))
    assert config.population.mu == 8
    with pytest.raises(ConfigError, match=r"unknown key 'population\.size'"):
        with_overrides(EvolveConfig(), {"population.size": 3})
    with pytest.raises(ConfigError, match="unknown key 'nothing'"):
        with_overrides(EvolveConfig(), {"nothing": 3})
    with pytest.raises(ConfigError, match="KEY=VALUE"):
        parse_assignment("population.mu")


def test_identity_ignores_execution_and_recording() -> None:
    base = EvolveConfig()
    runtime = with_overrides(base, {"execution.workers": 7, "recording.rrd": False})
    assert identity_differences(base, runtime) == []
    changed = with_overrides(base, {"experiment.seed": 9})
    assert identity_differences(base, changed) == ["experiment.seed (run has 1, given 9)"]


@pytest.mark.parametrize(
    ("overrides", "fragment"),
    [
        ({"brain.name": "telepathy"}, "key 'brain.name' must be one of"),
        ({"infancy.learner": "guessing"}, "key 'infancy.learner' must be one of"),
        ({"body.family": "lego"}, "key 'body.family' must be one of"),
        ({"infancy.learner": "neat"}, "key 'infancy.learner' must be a vector learner"),
        ({"brain.name": "cppn-cpg"}, "key 'infancy.learner' must be 'neat'"),
        ({"brain.options": {"bogus": 1}}, "key 'brain.options'"),
        ({"infancy.options": {"bogus": 1}}, "key 'infancy.options'"),
    ],
)
def test_components_and_options_are_checked_by_name(overrides: dict[str, object],
                                                     fragment: str) -> None:
    from ecosystem.experiment.config import check_components

    with pytest.raises(ConfigError, match=fragment):
        check_components(with_overrides(EvolveConfig(), overrides), "x.toml")


def test_shipped_experiments_have_known_components() -> None:
    from ecosystem.experiment.config import check_components

    for name in EVOLVE_EXPERIMENTS:
        path = ROOT / "experiments" / name
        check_components(load_config(path), str(path))  # raises ConfigError naming the key


def test_tournament_size_defaults_by_scheme() -> None:
    assert EvolveConfig().population.tournament == 2
    steady = with_overrides(EvolveConfig(), {"population.scheme": "steady-state"})
    assert steady.population.tournament == 4
    three = with_overrides(steady, {"population.tournament_size": 3})
    assert three.population.tournament == 3
