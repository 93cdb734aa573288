"""The tiny ``tol evolve`` experiment of the end-to-end tests (evolve, replicate, recording).

Two parents, two children a generation, two generations: six individuals in generations 0, 1
and 2, each learning for two evaluations of 0.4-s episodes on bodies of at most 5 modules. A
test file names what it needs on top (a seed, the workers, the recording) as ``"section.key"``
overrides, and gets the TOML text or a file of it.
"""

from __future__ import annotations

import json
import tomllib
from collections.abc import Mapping
from pathlib import Path

Scalar = bool | int | float | str
"""A TOML value of the tiny experiment (every key it sets is a scalar)."""

TINY_EVOLVE: dict[str, dict[str, Scalar]] = {
    "experiment": {"name": "tiny"},
    "population": {"mu": 2, "offspring": 2, "generations": 2},
    "body": {"max_modules": 5},
    "infancy": {"evaluations": 2},
    "episode": {"seconds": 0.4, "settle_s": 0.1},
}
"""The experiment's sections and keys; every other key keeps its default."""


def tiny_evolve_toml(overrides: Mapping[str, Scalar] | None = None) -> str:
    """The tiny experiment as TOML, with ``overrides`` (``"section.key": value``) set."""
    sections = {name: dict(keys) for name, keys in TINY_EVOLVE.items()}
    for dotted, value in (overrides or {}).items():
        section, key = dotted.split(".")
        sections.setdefault(section, {})[key] = value
    lines: list[str] = []
    for name, keys in sections.items():
        lines.append(f"[{name}]")
        lines.extend(f"{key} = {_toml_value(value)}" for key, value in keys.items())
    text = "\n".join(lines) + "\n"
    tomllib.loads(text)  # a value this writer cannot spell fails here, not in the test
    return text


def write_tiny_evolve(directory: Path, overrides: Mapping[str, Scalar] | None = None) -> Path:
    """``directory/tiny.toml`` holding :func:`tiny_evolve_toml` of ``overrides``."""
    path = directory / "tiny.toml"
    path.write_text(tiny_evolve_toml(overrides))
    return path


def _toml_value(value: Scalar) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string for the names and modes used here
    return repr(value)
