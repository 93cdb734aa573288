"""Infancy checkpoints: a life in parts equals one life, the store keeps the latest checkpoint
and drops it with the individual, damage and bad intervals are clear errors. (A real `tol evolve`
killed mid-infancy: test_evolve_cli.py.)"""

from __future__ import annotations

import dataclasses
import sqlite3
from pathlib import Path

import pytest

from ecosystem.experiment.config import EvolveConfig, parse_config, with_overrides
from ecosystem.experiment.run_rows import CheckpointRow, IndividualRow
from ecosystem.experiment.store import RunStore
from ecosystem.experiment.store_error import StoreError
from ecosystem.experiment.typed_toml import ConfigError
from ecosystem.life.individual import Conception, live
from ecosystem.life.life_checkpoint import LifeCheckpoint, checkpoint_from_row, checkpoint_row
from ecosystem.life.population import life_settings
from ecosystem.life.reproduction import Breeder

CONFIG = with_overrides(EvolveConfig(), {
    "experiment.seed": 3, "infancy.evaluations": 7, "episode.seconds": 0.3,
    "episode.settle_s": 0.1, "body.max_modules": 5,
})
ESSENCE = ("fitness", "initial_fitness", "curve", "learned_brain", "reason", "terms",
           "evaluations", "descriptors")


def conception(slot: int = 0) -> Conception:
    return Breeder(config=CONFIG).conceive_random(individual_id=slot + 1, generation=0, slot=slot)


def essence(row: IndividualRow) -> dict[str, object]:
    return {name: getattr(row, name) for name in ESSENCE}


def test_a_life_in_parts_through_the_store_format_equals_one_life() -> None:
    settings = life_settings(CONFIG)
    child = conception()
    whole = live(child, settings)
    assert isinstance(whole, IndividualRow) and whole.reason == "ok", whole.reason
    stops: list[int] = []
    part = live(child, settings, pause_at=2)
    while isinstance(part, LifeCheckpoint):
        stops.append(part.evaluations)
        part = checkpoint_from_row(checkpoint_row(part), "test")  # as the run store keeps it
        part = live(child, settings, resume=part, pause_at=part.evaluations + 2)
    assert stops == [2, 4, 6]  # RL PoWER tells one evaluation at a time
    assert isinstance(part, IndividualRow)
    assert essence(part) == essence(whole)
    assert part.terms  # the best episode's terms survive the pauses


def _stored_run(tmp_path: Path) -> RunStore:
    from ecosystem.experiment.config import config_to_toml

    return RunStore.create(tmp_path / "run", config_toml=config_to_toml(CONFIG))


def test_the_store_keeps_the_latest_checkpoint_and_drops_it_with_the_individual(
    tmp_path: Path,
) -> None:
    settings = life_settings(CONFIG)
    child = conception()
    first = live(child, settings, pause_at=2)
    assert isinstance(first, LifeCheckpoint)
    second = live(child, settings, resume=first, pause_at=4)
    assert isinstance(second, LifeCheckpoint)
    with _stored_run(tmp_path) as store:
        store.save_checkpoint(checkpoint_row(first))
        store.save_checkpoint(checkpoint_row(second))
        rows = store.checkpoints()
        assert list(rows) == [1] and rows[1].evaluations == 4
        resumed = checkpoint_from_row(rows[1], str(store.directory))
        assert resumed.infancy.curve == second.infancy.curve
        finished = live(child, settings, resume=resumed)
        assert isinstance(finished, IndividualRow)
        store.add_individual(finished)
        assert store.checkpoints() == {}


def test_a_damaged_checkpoint_is_a_store_error_naming_the_individual() -> None:
    row = CheckpointRow(individual_id=4, evaluations=3, saved_at=0.0, state=b"not a pickle")
    with pytest.raises(StoreError, match="checkpoint of individual 4 is damaged"):
        checkpoint_from_row(row, "RUN")


def test_a_run_made_before_the_checkpoint_table_gets_it_when_opened_for_writing(
    tmp_path: Path,
) -> None:
    with _stored_run(tmp_path):
        pass
    database = tmp_path / "run" / "run.sqlite"
    connection = sqlite3.connect(database)
    connection.execute("DROP TABLE infancy_checkpoints")
    connection.commit()
    connection.close()
    with RunStore.open(tmp_path / "run") as reader:
        assert reader.checkpoints() == {}
    with RunStore.open(tmp_path / "run", writer=True) as writer:
        writer.save_checkpoint(CheckpointRow(individual_id=1, evaluations=2, saved_at=0.0,
                                             state=b"x"))
        assert list(writer.checkpoints()) == [1]


@pytest.mark.parametrize("value", ["-1", "2.5", "true"])
def test_a_bad_checkpoint_interval_is_a_config_error_naming_the_key(value: str) -> None:
    with pytest.raises(ConfigError, match=r"execution\.infancy_checkpoint_every"):
        parse_config(f"[execution]\ninfancy_checkpoint_every = {value}\n", source="x.toml")


def test_the_interval_is_a_runtime_key() -> None:
    from ecosystem.experiment.config import identity_differences

    changed = dataclasses.replace(
        CONFIG, execution=dataclasses.replace(CONFIG.execution, infancy_checkpoint_every=0)
    )
    assert identity_differences(CONFIG, changed) == []
