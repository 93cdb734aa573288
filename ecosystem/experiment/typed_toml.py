"""Typed TOML configuration: the tables of a file read into frozen keyword-only dataclasses.

A config is a dataclass whose fields are its sections, one TOML table each; a section is a
frozen keyword-only dataclass whose fields are its keys (``int``, ``float``, ``bool``, ``str``,
a ``Literal`` of choices, or a ``dict`` of options). :class:`TomlConfig` reads a file, text or
nested tables into a config and writes one back, and applies ``--set KEY=VALUE`` overrides
(:func:`parse_assignment`). Every problem is a :class:`ConfigError` naming the source and the
key (``population.mu``): an unknown section or key, a value of the wrong type, and whatever the
config's own validation finds (its range checks use :func:`require`).
"""

from __future__ import annotations

import dataclasses
import json
import math
import tomllib
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Generic, Literal, TypeVar, get_args, get_origin

from genome.errors import TolError

Config = TypeVar("Config")


class ConfigError(TolError):
    """A bad config file or override; the message names the file and the key."""


@dataclass(frozen=True)
class TomlSection:
    """How one table becomes a section: ``kind`` is its dataclass, ``keys`` the fields a file
    may set (all of them when empty), ``default`` makes the value whose keys the file replaces
    (``kind()`` when None). A :class:`~genome.errors.TolError` that ``kind`` raises for the
    values is a ConfigError naming the section."""

    kind: type
    keys: tuple[str, ...] = ()
    default: Callable[[], Any] | None = None

    @property
    def known(self) -> tuple[str, ...]:
        """The keys a file may set."""
        return self.keys or tuple(f.name for f in dataclasses.fields(self.kind))

    def build(self, name: str, table: Mapping[str, Any], source: str) -> Any:
        """The section's value of ``table``; ConfigError naming an unknown or badly typed key."""
        hints = typing.get_type_hints(self.kind)
        known = self.known
        values: dict[str, Any] = {}
        for key, value in table.items():
            if key not in known:
                raise ConfigError(
                    f"{source}: unknown key '{name}.{key}' (known: {', '.join(sorted(known))})"
                )
            values[key] = checked_value(value, hints[key], f"{name}.{key}", source)
        try:
            return dataclasses.replace((self.default or self.kind)(), **values)
        except TolError as error:  # the section's own checks of its values
            raise ConfigError(f"{source}: section '{name}': {error}") from None


@dataclass(frozen=True)
class TomlConfig(Generic[Config]):
    """The file format of a config dataclass ``kind``: its ``sections`` by table name, in
    field order (:meth:`of` derives them), ``validate(config, source)`` raising ConfigError for
    what types alone cannot say, and the ``runtime_sections`` that do not change results."""

    kind: type[Config]
    sections: Mapping[str, TomlSection]
    validate: Callable[[Config, str], None]
    runtime_sections: frozenset[str] = field(default_factory=frozenset)

    @classmethod
    def of(
        cls,
        kind: type[Config],
        validate: Callable[[Config, str], None],
        *,
        special: Mapping[str, TomlSection] | None = None,
        runtime_sections: frozenset[str] = frozenset(),
    ) -> TomlConfig[Config]:
        """The format whose sections are ``kind``'s fields (each a :class:`TomlSection` of its
        dataclass, or the one ``special`` gives for its name)."""
        hints = typing.get_type_hints(kind)
        sections = {f.name: TomlSection(hints[f.name])
                    for f in dataclasses.fields(typing.cast(Any, kind))}
        sections.update(special or {})
        return cls(kind, sections, validate, runtime_sections)

    def load(self, path: str | Path) -> Config:
        """Read and validate a config file."""
        return self.parse(read_config_text(path), source=str(path))

    def parse(self, text: str, source: str = "<string>") -> Config:
        """Read and validate config TOML text."""
        return self.from_tables(parse_toml(text, source), source)

    def from_tables(self, data: Mapping[str, Any], source: str = "<dict>") -> Config:
        """Build and validate a config from nested tables (as TOML gives them)."""
        config = self.kind(**self.sections_from_tables(data, source))
        self.validate(config, source)
        return config

    def sections_from_tables(self, data: Mapping[str, Any], source: str) -> dict[str, Any]:
        """Each table of ``data`` as its section's value; ConfigError naming an unknown section,
        a table that is not one, or a bad key."""
        built: dict[str, Any] = {}
        for name, table in data.items():
            if name not in self.sections:
                raise ConfigError(
                    f"{source}: unknown section {name!r} (known: {', '.join(self.sections)})"
                )
            if not isinstance(table, dict):
                raise ConfigError(f"{source}: {name!r} must be a table ([{name}])")
            built[name] = self.sections[name].build(name, table, source)
        return built

    def to_tables(self, config: Config) -> dict[str, dict[str, Any]]:
        """Nested plain dicts (TOML-able), sections and keys in declaration order."""
        return {
            name: {key: plain(getattr(getattr(config, name), key)) for key in section.known}
            for name, section in self.sections.items()
        }

    def to_toml(self, config: Config) -> str:
        """TOML text that :meth:`parse` reads back to an equal config."""
        return tables_to_toml(self.to_tables(config))

    def with_overrides(
        self, config: Config, overrides: Mapping[str, Any], source: str = "command line"
    ) -> Config:
        """A copy of ``config`` with dotted keys (``"experiment.seed"``) replaced, then
        validated."""
        return self.from_tables(overridden(self.to_tables(config), overrides, source), source)

    def identity(self, config: Config) -> dict[str, dict[str, Any]]:
        """The sections that determine the results (all but :attr:`runtime_sections`)."""
        return {k: v for k, v in self.to_tables(config).items() if k not in self.runtime_sections}


def read_config_text(path: str | Path) -> str:
    """The text of a config file; ConfigError naming it if it cannot be read."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as error:
        raise ConfigError(f"{path}: cannot read ({error.strerror})") from None


def parse_toml(text: str, source: str) -> dict[str, Any]:
    """The tables of TOML ``text``; ConfigError naming ``source`` if it is malformed or nested so
    deep that the parser would recurse out of its stack (tomllib is pure: nothing is left half
    done)."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"{source}: malformed TOML ({error})") from None
    except RecursionError:
        raise ConfigError(f"{source}: TOML nested too deep to read") from None


_SCALARS: dict[type, tuple[str, Callable[[Any], bool]]] = {
    bool: ("true or false", lambda value: isinstance(value, bool)),
    int: ("an integer", lambda value: isinstance(value, int) and not isinstance(value, bool)),
    float: ("a number",
            lambda value: isinstance(value, int | float) and not isinstance(value, bool)),
    str: ("a string", lambda value: isinstance(value, str)),
}
"""Scalar key type -> what its values must be (for the message) and whether a value is one."""


def checked_value(value: Any, hint: Any, key: str, source: str) -> Any:
    """``value`` of ``key`` if it has the type ``hint`` (an int is a float), else ConfigError."""
    origin = get_origin(hint)
    if origin is Literal:
        choices = get_args(hint)
        if value not in choices:
            raise ConfigError(
                f"{source}: key '{key}' must be one of {', '.join(map(repr, choices))}, "
                f"got {value!r}"
            )
        return value
    if origin is dict:
        if not isinstance(value, dict):
            raise ConfigError(f"{source}: key '{key}' must be a table, got {value!r}")
        for option, option_value in value.items():
            if isinstance(option_value, dict):
                raise ConfigError(f"{source}: key '{key}.{option}' must not be a table")
        return dict(value)
    if hint not in _SCALARS:  # pragma: no cover - a section field of another type
        raise ConfigError(f"{source}: key '{key}' has an unsupported type {hint}")
    what, fits = _SCALARS[hint]
    if not fits(value):
        raise ConfigError(f"{source}: key '{key}' must be {what}, got {value!r}")
    if hint is float and not math.isfinite(value):
        raise ConfigError(f"{source}: key '{key}' must be finite, got {value!r}")
    return float(value) if hint is float else value


def require(ok: bool, source: str, key: str, what: str, value: Any) -> None:
    """ConfigError ``SOURCE: key 'KEY' WHAT, got VALUE`` unless ``ok``."""
    if not ok:
        raise ConfigError(f"{source}: key '{key}' {what}, got {value!r}")


def require_between(value: float, low: float, high: float, source: str, key: str) -> None:
    """ConfigError unless ``low <= value <= high``."""
    require(low <= value <= high, source, key, f"must be in [{low:,g}, {high:,g}]", value)


def require_probability(value: float, source: str, key: str) -> None:
    """ConfigError unless ``value`` is in [0, 1]."""
    require(0.0 <= value <= 1.0, source, key, "must be a probability in [0, 1]", value)


def overridden(
    data: dict[str, dict[str, Any]], overrides: Mapping[str, Any], source: str
) -> dict[str, dict[str, Any]]:
    """``data`` (nested tables) with dotted keys replaced; ConfigError for an unknown section."""
    for dotted, value in overrides.items():
        section, _, key = dotted.partition(".")
        if section not in data or not key:
            raise ConfigError(f"{source}: unknown key {dotted!r}")
        data[section][key] = value
    return data


def parse_assignment(text: str) -> tuple[str, Any]:
    """``"population.mu=8"`` -> ``("population.mu", 8)``; the value is a TOML value, or a bare
    string when it does not parse as one."""
    key, sep, raw = text.partition("=")
    if not sep or not key.strip():
        raise ConfigError(f"command line: --set expects KEY=VALUE, got {text!r}")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    except RecursionError:
        raise ConfigError(f"command line: --set {key.strip()}: value nested too deep") from None
    return key.strip(), value


def plain(value: Any) -> Any:
    """``value`` with its tuples as lists, recursively (TOML-able)."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    return value


def tables_to_toml(tables: Mapping[str, Mapping[str, Any]]) -> str:
    """TOML text of nested plain tables (one ``[section]`` each)."""
    lines: list[str] = []
    for section, table in tables.items():
        lines.append(f"[{section}]")
        lines.extend(f"{key} = {_toml_value(value)}" for key, value in table.items())
        lines.append("")
    return "\n".join(lines)


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        items = (f"{json.dumps(k)} = {_toml_value(v)}" for k, v in value.items())
        return "{" + ", ".join(items) + "}"
    raise ConfigError(f"cannot write {value!r} as TOML")


__all__ = [
    "ConfigError",
    "TomlConfig",
    "TomlSection",
    "checked_value",
    "overridden",
    "parse_assignment",
    "parse_toml",
    "plain",
    "read_config_text",
    "require",
    "require_between",
    "require_probability",
    "tables_to_toml",
]
