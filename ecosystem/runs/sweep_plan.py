"""What a replicate sweep is: one experiment over many seeds and a grid of settings.

A sweep has a *base* config (an evolution experiment, as ``tol evolve`` reads, or an arena
experiment, as ``tol arena`` reads, recognized by an ``[arena]``, ``[central]`` or
``[autonomous]`` table), the seeds, and a grid: axes ``KEY=V1,V2,...`` whose cartesian product
gives the *groups* (``experiment.inheritance=lamarckian,baldwinian`` gives two). Every group runs
every seed; run ``(group, seed)`` is the base config with the group's keys and
``experiment.seed = seed``, in its own run directory ``SWEEP/<group>/seed-<seed>`` (without a
grid ``SWEEP/seed-<seed>``). A group's name is its keys and values, ``inheritance=lamarckian``
(the key's last part unless two axes share it).

The plan is stored in ``SWEEP/sweep.json`` (:meth:`SweepPlan.manifest`); a sweep started again
with the same config and grid continues (more seeds may be added), anything else is refused.
"""

from __future__ import annotations

import itertools
import re
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from genome.errors import TolError

Kind = Literal["evolve", "arena"]
MANIFEST_NAME = "sweep.json"
ARENA_ONLY_SECTIONS = ("arena", "central", "autonomous")
"""Tables only an arena experiment has; a base config with one of them is an arena sweep."""
MAX_SEEDS = 100_000
_UNSAFE = re.compile(r"[^A-Za-z0-9._=+-]+")


class SweepError(TolError):
    """A bad sweep request or a sweep directory that holds another sweep."""


@dataclass(frozen=True, kw_only=True)
class GridAxis:
    """One setting the sweep varies: a dotted config key and its values (TOML values)."""

    key: str
    values: tuple[Any, ...]


@dataclass(frozen=True, kw_only=True)
class SweepRun:
    """One run of a sweep: its group, seed, the keys it sets on the base config and its
    directory relative to the sweep's."""

    group: str
    seed: int
    overrides: dict[str, Any]
    directory: Path


@dataclass(frozen=True, kw_only=True)
class SweepPlan:
    """A sweep: the base config's TOML text (``--set`` keys applied), seeds and grid."""

    kind: Kind
    config_toml: str
    seeds: tuple[int, ...]
    grid: tuple[GridAxis, ...] = ()

    def groups(self) -> list[tuple[str, dict[str, Any]]]:
        """Each group's name and keys, in grid order (the first axis varies slowest)."""
        names = short_key_names([axis.key for axis in self.grid])
        groups = []
        for values in itertools.product(*(axis.values for axis in self.grid)):
            keys = {axis.key: value for axis, value in zip(self.grid, values, strict=True)}
            name = ",".join(f"{names[k]}={toml_text(v)}" for k, v in keys.items())
            groups.append((name, keys))
        return groups

    def runs(self) -> list[SweepRun]:
        """Every run, seed by seed (all groups of a seed before the next seed), so that a sweep
        stopped midway holds about as many runs of every group."""
        runs = []
        for seed in self.seeds:
            for name, keys in self.groups():
                folder = Path(_UNSAFE.sub("-", name)) if name else Path()
                runs.append(SweepRun(group=name, seed=seed,
                                     overrides={**keys, "experiment.seed": seed},
                                     directory=folder / f"seed-{seed}"))
        return runs

    def manifest(self) -> dict[str, Any]:
        """The JSON-able plan, as ``sweep.json`` holds it."""
        return {
            "kind": self.kind,
            "config_toml": self.config_toml,
            "seeds": list(self.seeds),
            "grid": [{"key": axis.key, "values": list(axis.values)} for axis in self.grid],
        }

    @classmethod
    def from_manifest(cls, data: Mapping[str, Any], source: str) -> SweepPlan:
        try:
            kind = data["kind"]
            if kind not in ("evolve", "arena"):
                raise ValueError(f"unknown kind {kind!r}")
            return cls(
                kind=kind,
                config_toml=str(data["config_toml"]),
                seeds=tuple(int(s) for s in data["seeds"]),
                grid=tuple(GridAxis(key=str(a["key"]), values=tuple(a["values"]))
                           for a in data["grid"]),
            )
        except (KeyError, TypeError, ValueError) as error:
            raise SweepError(f"{source}: not a sweep manifest ({error})") from None


def continued(stored: SweepPlan, requested: SweepPlan, source: str) -> SweepPlan:
    """The plan of a sweep started again: ``requested`` must have the stored kind, config (its
    ``[execution]`` aside, which never changes results) and grid (SweepError naming what
    differs); the seeds are the union, stored ones first."""
    differences = [what for what, same in (
        ("kind of experiment", stored.kind == requested.kind),
        ("config", _results_tables(stored.config_toml) == _results_tables(requested.config_toml)),
        ("grid", stored.grid == requested.grid),
    ) if not same]
    if differences:
        raise SweepError(
            f"{source}: holds a sweep with a different {' and '.join(differences)}; "
            "give the same config, --set and --grid to continue it, or another --out"
        )
    extra = tuple(s for s in requested.seeds if s not in stored.seeds)
    return SweepPlan(kind=stored.kind, config_toml=stored.config_toml,
                     seeds=stored.seeds + extra, grid=stored.grid)


def _results_tables(config_toml: str) -> dict[str, Any]:
    """The tables of a config that may change results (all but ``[execution]``)."""
    try:
        tables = tomllib.loads(config_toml)
    except tomllib.TOMLDecodeError:
        return {"": config_toml}
    return {name: table for name, table in tables.items() if name != "execution"}


def config_kind(config_toml: str, source: str) -> Kind:
    """``arena`` if the TOML text has an arena-only table, else ``evolve``."""
    try:
        tables = tomllib.loads(config_toml)
    except tomllib.TOMLDecodeError as error:
        raise SweepError(f"{source}: malformed TOML ({error})") from None
    return "arena" if any(name in tables for name in ARENA_ONLY_SECTIONS) else "evolve"


def parse_seeds(text: str) -> tuple[int, ...]:
    """``"1-30"``, ``"1,2,5-7"`` -> the seeds in that order, each once; SweepError otherwise."""
    seeds: list[int] = []
    seen: set[int] = set()
    for part in text.split(","):
        low, dash, high = part.strip().partition("-")
        try:
            first = int(low)
            last = int(high) if dash else first
        except ValueError:
            raise SweepError(f"--seeds: expected seeds like 1-30 or 1,2,5-7, got {text!r}") \
                from None
        if not 0 <= first <= last < 2**63:
            raise SweepError(f"--seeds: {part.strip()!r} is not a range of seeds >= 0")
        if last - first >= MAX_SEEDS or len(seeds) + last - first >= MAX_SEEDS:
            raise SweepError(f"--seeds: more than {MAX_SEEDS:,} seeds")
        for seed in range(first, last + 1):
            if seed not in seen:
                seen.add(seed)
                seeds.append(seed)
    return tuple(seeds)


def parse_grid_axis(text: str) -> GridAxis:
    """``"experiment.inheritance=lamarckian,baldwinian"`` -> its :class:`GridAxis`. Values are
    split at commas outside brackets and quotes; each is a TOML value, or a bare string."""
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep or "." not in key or not raw.strip():
        raise SweepError(f"--grid expects SECTION.KEY=V1,V2,..., got {text!r}")
    values = tuple(_value(item) for item in _split_top_level(raw))
    if len(set(map(repr, values))) != len(values):
        raise SweepError(f"--grid {key}: a value is given twice")
    return GridAxis(key=key, values=values)


def check_grid(grid: Sequence[GridAxis]) -> None:
    """SweepError if two axes have the same key or an axis sets the seed (``--seeds`` does)."""
    keys = [axis.key for axis in grid]
    if "experiment.seed" in keys:
        raise SweepError("--grid: the seeds are given by --seeds, not by a grid axis")
    repeated = sorted({k for k in keys if keys.count(k) > 1})
    if repeated:
        raise SweepError(f"--grid: key {repeated[0]!r} is given twice")


def _split_top_level(raw: str) -> list[str]:
    items, depth, quote, current = [], 0, "", ""
    for char in raw:
        if quote:
            quote = "" if char == quote else quote
        elif char in "\"'":
            quote = char
        elif char in "[{":
            depth += 1
        elif char in "]}":
            depth -= 1
        elif char == "," and depth == 0:
            items.append(current)
            current = ""
            continue
        current += char
    items.append(current)
    if any(not item.strip() for item in items):
        raise SweepError(f"--grid: empty value in {raw!r}")
    return [item.strip() for item in items]


def _value(raw: str) -> Any:
    try:
        return tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        return raw
    except RecursionError:
        raise SweepError("--grid: value nested too deep") from None


def short_key_names(keys: Sequence[str]) -> dict[str, str]:
    """Each key's last part, or the whole key where two keys share their last part."""
    last = [key.rsplit(".", 1)[-1] for key in keys]
    return {key: (short if last.count(short) == 1 else key)
            for key, short in zip(keys, last, strict=True)}


def toml_text(value: Any) -> str:
    """A setting's value as written in a name: TOML's ``true``/``false`` for booleans."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


__all__ = [
    "ARENA_ONLY_SECTIONS",
    "MANIFEST_NAME",
    "GridAxis",
    "Kind",
    "SweepError",
    "SweepPlan",
    "SweepRun",
    "check_grid",
    "config_kind",
    "continued",
    "parse_grid_axis",
    "parse_seeds",
    "short_key_names",
    "toml_text",
]
