"""Lookup-table genomes: a vector of discrete table entries (cellular-automaton controllers).

A :class:`TableGenome` is the chromosome of paper 002 (Barfoot, Earon, D'Eleuterio 2006, sec. 3):
the concatenation of every entry of a controller's lookup tables, each an integer in
``[0, n_values)``. ``layout`` names the table layout the entries belong to (for the hexapod
automata: the output discretization, ``"4-zone"``, ``"3-zone"`` or ``"binary"``); the genome
does not interpret it, the brain that reads the genome checks it.

Variation (paper sec. 3): :func:`random_table` draws every entry uniformly;
:func:`mutate_table` replaces each entry with probability ``rate`` by a uniformly drawn value
(which may equal the old one, as in the paper's "variable ... selected from a uniform random
distribution"); :func:`crossover_table` is single-site crossover: the child takes the first
parent's entries before a uniformly drawn cut and the second parent's from it on.

JSON form (schema 1)::

    {"schema": 1, "kind": "table", "layout": "binary", "n_values": 2, "values": [0, 1, ...]}
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from genome.errors import GenomeError

TABLE_SCHEMA = 1


@dataclass(frozen=True, kw_only=True)
class TableGenome:
    """Discrete table entries, each in ``[0, n_values)``, of the table layout ``layout``."""

    layout: str
    n_values: int
    values: tuple[int, ...]

    def __post_init__(self) -> None:
        if isinstance(self.n_values, bool) or not isinstance(self.n_values, int):
            raise GenomeError(f"table genome: n_values must be an integer, got {self.n_values!r}")
        if self.n_values < 2:
            raise GenomeError(f"table genome: n_values must be >= 2, got {self.n_values}")
        if not self.values:
            raise GenomeError("table genome: no entries")
        for index, value in enumerate(self.values):
            if isinstance(value, bool) or not isinstance(value, int):
                raise GenomeError(f"table genome: entry {index} is {value!r}, not an integer")
            if not 0 <= value < self.n_values:
                raise GenomeError(
                    f"table genome: entry {index} is {value}, outside [0, {self.n_values - 1}]"
                )

    @classmethod
    def from_array(cls, layout: str, n_values: int, values: Sequence[int] | np.ndarray
                   ) -> TableGenome:
        """A genome from an integer array (checked like any genome)."""
        array = np.asarray(values)
        if array.dtype.kind not in "iu" and not np.all(np.equal(np.mod(array, 1), 0)):
            raise GenomeError("table genome: entries must be whole numbers")
        return cls(layout=layout, n_values=int(n_values), values=tuple(int(v) for v in array))

    def array(self) -> np.ndarray:
        """The entries as an int64 array."""
        return np.asarray(self.values, dtype=np.int64)


def random_table(layout: str, n_values: int, size: int, rng: np.random.Generator) -> TableGenome:
    """``size`` entries drawn uniformly from ``[0, n_values)``."""
    return TableGenome.from_array(layout, n_values, rng.integers(0, n_values, size=size))


def mutate_table(genome: TableGenome, rng: np.random.Generator, *, rate: float) -> TableGenome:
    """Each entry replaced with probability ``rate`` by a uniform value (a new genome)."""
    if not 0.0 <= rate <= 1.0:
        raise GenomeError(f"table mutation rate must be in [0, 1], got {rate}")
    values = genome.array()
    hit = rng.random(values.size) < rate
    values[hit] = rng.integers(0, genome.n_values, size=int(hit.sum()))
    return TableGenome.from_array(genome.layout, genome.n_values, values)


def crossover_table(a: TableGenome, b: TableGenome, rng: np.random.Generator) -> TableGenome:
    """Single-site crossover: ``a`` before a uniform cut in ``[1, size)``, ``b`` from it on."""
    if (a.layout, a.n_values, len(a.values)) != (b.layout, b.n_values, len(b.values)):
        raise GenomeError("table crossover: the parents have different layouts or sizes")
    if len(a.values) < 2:
        return a
    cut = int(rng.integers(1, len(a.values)))
    return TableGenome(layout=a.layout, n_values=a.n_values, values=a.values[:cut] + b.values[cut:])


def table_to_dict(genome: TableGenome) -> dict[str, Any]:
    """The JSON data of ``genome`` (see the module doc)."""
    return {"schema": TABLE_SCHEMA, "kind": "table", "layout": genome.layout,
            "n_values": genome.n_values, "values": list(genome.values)}


def table_from_dict(data: Any, source: str = "<table genome>") -> TableGenome:
    """Inverse of :func:`table_to_dict`; GenomeError naming ``source`` and the field."""
    if not isinstance(data, dict):
        raise GenomeError(f"{source}: a table genome must be a JSON object")
    if data.get("schema") != TABLE_SCHEMA or data.get("kind") != "table":
        raise GenomeError(f"{source}: not a table genome (schema {TABLE_SCHEMA}, kind 'table')")
    for key in ("layout", "n_values", "values"):
        if key not in data:
            raise GenomeError(f"{source}: missing field {key!r}")
    if not isinstance(data["layout"], str) or not isinstance(data["values"], list):
        raise GenomeError(f"{source}: field 'layout' must be a string and 'values' a list")
    try:
        return TableGenome(layout=data["layout"], n_values=data["n_values"],
                           values=tuple(data["values"]))
    except GenomeError as error:
        raise GenomeError(f"{source}: {error}") from None


def table_to_json(genome: TableGenome) -> str:
    return json.dumps(table_to_dict(genome))


__all__ = [
    "TABLE_SCHEMA",
    "TableGenome",
    "crossover_table",
    "mutate_table",
    "random_table",
    "table_from_dict",
    "table_to_dict",
    "table_to_json",
]
