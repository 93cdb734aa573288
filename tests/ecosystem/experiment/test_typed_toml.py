"""The typed-TOML core of every config file: tables into frozen dataclasses, errors naming keys."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import pytest

from ecosystem.experiment.typed_toml import (
    ConfigError,
    TomlConfig,
    TomlSection,
    parse_assignment,
    require,
)
from genome.errors import TolError


@dataclass(frozen=True, kw_only=True)
class Pump:
    rate_hz: float = 2.0
    mode: Literal["on", "off"] = "on"
    options: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True, kw_only=True)
class Tank:
    litres: int = 10
    label: str = "tank"

    def __post_init__(self) -> None:
        if self.litres > 1000:
            raise TolError(f"{self.litres} litres do not fit")


@dataclass(frozen=True, kw_only=True)
class Plant:
    pump: Pump = field(default_factory=Pump)
    tank: Tank = field(default_factory=lambda: Tank(litres=20))
    log: Pump = field(default_factory=Pump)


def _validate(plant: Plant, source: str) -> None:
    require(plant.pump.rate_hz > 0, source, "pump.rate_hz", "must be positive", plant.pump.rate_hz)


PLANT = TomlConfig.of(
    Plant, _validate,
    special={"tank": TomlSection(Tank, ("litres",), lambda: Tank(litres=20))},
    runtime_sections=frozenset({"log"}),
)


def test_tables_become_the_sections_with_their_defaults() -> None:
    plant = PLANT.parse("[pump]\nrate_hz = 3\n[tank]\n", "plant.toml")
    assert plant == Plant(pump=Pump(rate_hz=3.0))
    assert isinstance(plant.pump.rate_hz, float)  # an integer is a number
    assert plant.tank == Tank(litres=20)  # the special section's default, not Tank()


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[pump]\nspeed = 1\n", "plant.toml: unknown key 'pump.speed' (known: mode, options, "
                                "rate_hz)"),
        ("[tank]\nlabel = 'x'\n", "plant.toml: unknown key 'tank.label' (known: litres)"),
        ("[valve]\n", "plant.toml: unknown section 'valve' (known: pump, tank, log)"),
        ("pump = 3\n", "plant.toml: 'pump' must be a table ([pump])"),
        ("[pump]\nrate_hz = 'fast'\n", "plant.toml: key 'pump.rate_hz' must be a number, "
                                       "got 'fast'"),
        ("[pump]\nrate_hz = nan\n", "plant.toml: key 'pump.rate_hz' must be finite, got nan"),
        ("[pump]\nmode = 'auto'\n", "plant.toml: key 'pump.mode' must be one of 'on', 'off', "
                                    "got 'auto'"),
        ("[tank]\nlitres = 2.5\n", "plant.toml: key 'tank.litres' must be an integer, got 2.5"),
        ("[tank]\nlitres = true\n", "plant.toml: key 'tank.litres' must be an integer, got True"),
        ("[pump]\noptions = 3\n", "plant.toml: key 'pump.options' must be a table, got 3"),
        ("[pump.options.deep]\nx = 1\n", "plant.toml: key 'pump.options.deep' must not be a "
                                         "table"),
        ("[tank]\nlitres = 5000\n", "plant.toml: section 'tank': 5000 litres do not fit"),
        ("[pump]\nrate_hz = 0\n", "plant.toml: key 'pump.rate_hz' must be positive, got 0.0"),
        ("[pump\n", "plant.toml: malformed TOML"),
    ],
)
def test_a_bad_table_is_one_error_naming_the_key(text: str, message: str) -> None:
    with pytest.raises(ConfigError) as error:
        PLANT.parse(text, "plant.toml")
    assert str(error.value).startswith(message)
    assert "\n" not in str(error.value)


def test_a_config_round_trips_through_its_toml_and_its_tables() -> None:
    plant = PLANT.with_overrides(Plant(), {"pump.options": {"gain": [1, 2], "name": "a \"b\""},
                                           "tank.litres": 7, "log.mode": "off"})
    assert PLANT.parse(PLANT.to_toml(plant)) == plant
    assert PLANT.from_tables(PLANT.to_tables(plant)) == plant
    assert list(PLANT.to_tables(plant)["tank"]) == ["litres"]
    assert "log" not in PLANT.identity(plant) and PLANT.identity(plant)["tank"] == {"litres": 7}


def test_overrides_replace_dotted_keys_and_are_checked_like_a_file() -> None:
    key, value = parse_assignment("pump.rate_hz = 4.5")
    assert PLANT.with_overrides(Plant(), {key: value}).pump.rate_hz == 4.5
    assert parse_assignment("pump.mode=off") == ("pump.mode", "off")  # a bare string
    with pytest.raises(ConfigError, match=r"^command line: unknown key 'valve\.x'$"):
        PLANT.with_overrides(Plant(), {"valve.x": 1})
    with pytest.raises(ConfigError, match=r"^cli: unknown key 'pump\.speed'"):
        PLANT.with_overrides(Plant(), {"pump.speed": 1}, "cli")
    with pytest.raises(ConfigError, match=r"^command line: key 'pump\.rate_hz' must be a number"):
        PLANT.with_overrides(Plant(), {"pump.rate_hz": "fast"})
    with pytest.raises(ConfigError, match="KEY=VALUE"):
        parse_assignment("pump.rate_hz")


def test_an_unreadable_file_is_a_config_error_naming_it(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"absent\.toml: cannot read"):
        PLANT.load(tmp_path / "absent.toml")
    (tmp_path / "plant.toml").write_text("[tank]\nlitres = 3\n")
    assert PLANT.load(tmp_path / "plant.toml").tank.litres == 3
