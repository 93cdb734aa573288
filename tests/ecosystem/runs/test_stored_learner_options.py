"""A run's stored config records the learner options its infancies use (the tuned ones merged
with the file's), and resuming compares what runs: the default file, a stored config with or
without the tuned options and the tuned options spelt out are the same experiment."""

from __future__ import annotations

import argparse
from pathlib import Path
from types import SimpleNamespace

import pytest

from ecosystem.cli.evolve import cli_overrides
from ecosystem.cli.main import build_parser
from ecosystem.experiment.config import EvolveConfig, config_to_toml
from ecosystem.experiment.typed_toml import ConfigError
from ecosystem.life.learner_setup import learner_options
from ecosystem.runs.evolution import requested_config, resumed_run_config

DEFAULT = Path(__file__).resolve().parents[3] / "experiments" / "default.toml"


def arguments(*argv: str) -> argparse.Namespace:
    return build_parser().parse_args(["evolve", *argv])


def stored_run(config: EvolveConfig) -> SimpleNamespace:
    """What :func:`resumed_run_config` reads of a store: its config text and directory."""
    return SimpleNamespace(config_toml=config_to_toml(config), directory=Path("run"))


def requested(*argv: str) -> EvolveConfig:
    """The config ``tol evolve ARGV`` asks for a new run."""
    args = arguments(*argv)
    return requested_config(args.config or EvolveConfig(), cli_overrides(args))


def resumed(store: SimpleNamespace, *argv: str) -> EvolveConfig:
    """The config ``tol evolve ARGV --resume`` goes on with in ``store``."""
    args = arguments(*argv, "--resume")
    given = None if args.config is None else requested_config(args.config, cli_overrides(args))
    return resumed_run_config(store, given, cli_overrides(args))  # type: ignore[arg-type]


def test_a_new_run_records_the_tuned_options() -> None:
    config = requested("--set", "infancy.learner=power-es")
    assert config.infancy.options == learner_options("power-es", "cpg")
    assert config.infancy.options  # power-es has tuned options for cpg brains


@pytest.mark.parametrize("stored_with_tuned", [True, False])
def test_resuming_with_the_same_experiment_is_accepted(stored_with_tuned: bool) -> None:
    new = requested()
    stored = new if stored_with_tuned else EvolveConfig()  # a run stored before the rule
    for argv in ([], [str(DEFAULT)], ["--set", f"infancy.options={_inline(new)}"]):
        assert resumed(stored_run(stored), *argv).infancy == new.infancy


def test_resuming_with_other_learner_options_is_refused() -> None:
    stored = stored_run(requested())
    with pytest.raises(ConfigError, match=r"infancy\.options \(run has"):
        resumed(stored, "--set", "infancy.options={sigma = 0.3}")


def _inline(config: EvolveConfig) -> str:
    """The config's learner options as an inline TOML table."""
    return "{" + ", ".join(f"{k} = {v!r}" for k, v in config.infancy.options.items()) + "}"
