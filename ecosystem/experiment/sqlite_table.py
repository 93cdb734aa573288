"""An SQLite table whose columns are the fields of a row dataclass, and the codec between them.

Scalar fields (``int``, ``float``, ``str``, ``bytes``) are columns of their SQL type, ``X | None``
ones the same type holding NULL for None; tuples and dicts are JSON text. The first field is the
primary key; every other column is NOT NULL unless it may hold None, or is a float column that
stores NaN (which SQLite keeps as NULL, read back as NaN).
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import types
import typing
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

Row = TypeVar("Row")

SQL_TYPES: dict[type, str] = {int: "INTEGER", float: "REAL", str: "TEXT", bytes: "BLOB"}
"""Column type of a scalar field; tuples and dicts are stored as JSON text."""

META_SCHEMA = "CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);"
"""The key/value text table every run database has."""


@dataclass(frozen=True)
class SqliteTable(Generic[Row]):
    """Table ``name`` of ``row_type`` rows: its schema, column names, statements and codec.

    ``constraints`` are extra table constraints (``UNIQUE (a, b)``); ``nan_as_null`` names the
    float columns that may hold NaN (nullable, NULL read back as NaN).
    """

    name: str
    row_type: type[Row]
    constraints: tuple[str, ...] = ()
    nan_as_null: frozenset[str] = frozenset()

    @functools.cached_property
    def kinds(self) -> dict[str, Any]:
        """Field name -> its type (``int``, ``float | None``, ``tuple[...]``, ``dict[...]``)."""
        return typing.get_type_hints(self.row_type)

    @functools.cached_property
    def columns(self) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(typing.cast(Any, self.row_type)))

    def schema(self) -> str:
        """``CREATE TABLE IF NOT EXISTS`` for this table."""
        lines = [self._column(name) for name in self.columns]
        lines[0] = lines[0].replace("NOT NULL", "PRIMARY KEY")
        body = ",\n    ".join([*lines, *self.constraints])
        return f"CREATE TABLE IF NOT EXISTS {self.name} (\n    {body}\n);"

    def _column(self, name: str) -> str:
        kind = self.kinds[name]
        scalar = _optional_scalar(kind)
        if scalar is not None:
            return f"{name} {SQL_TYPES[scalar]}"
        null = "" if name in self.nan_as_null else " NOT NULL"
        return f"{name} {SQL_TYPES.get(kind, 'TEXT')}{null}"

    def insert_statement(self, verb: str = "INSERT") -> str:
        """``VERB INTO name (columns) VALUES (?, ...)`` for :meth:`values`."""
        placeholders = ", ".join("?" for _ in self.columns)
        return f"{verb} INTO {self.name} ({', '.join(self.columns)}) VALUES ({placeholders})"

    def select_statement(self) -> str:
        """``SELECT columns FROM name``, whose result rows :meth:`row` decodes."""
        return f"SELECT {', '.join(self.columns)} FROM {self.name}"

    def values(self, row: Row) -> tuple[Any, ...]:
        kinds = self.kinds
        return tuple(_encode(kinds[name], getattr(row, name)) for name in self.columns)

    def row(self, values: Sequence[Any]) -> Row:
        """The row of stored ``values``; ValueError naming the column that does not decode."""
        kinds = self.kinds
        decoded = {}
        for name, value in zip(self.columns, values, strict=True):
            try:
                if value is None and name in self.nan_as_null:
                    decoded[name] = math.nan
                else:
                    decoded[name] = _decode(kinds[name], value)
            except (ValueError, TypeError, AttributeError, KeyError, IndexError) as error:
                raise ValueError(f"column {name!r} does not decode ({error})") from None
        return self.row_type(**decoded)


def _optional_scalar(kind: Any) -> type | None:
    """``X`` of an ``X | None`` field whose ``X`` is a scalar, else None."""
    if not isinstance(kind, types.UnionType) and typing.get_origin(kind) is not typing.Union:
        return None
    others = [arg for arg in typing.get_args(kind) if arg is not type(None)]
    return others[0] if len(others) == 1 and others[0] in SQL_TYPES else None


def _encode(kind: Any, value: Any) -> Any:
    if kind in SQL_TYPES or _optional_scalar(kind) is not None:
        return value
    return json.dumps(list(value) if typing.get_origin(kind) is tuple else value)


def _decode(kind: Any, value: Any) -> Any:
    if kind in SQL_TYPES:
        return kind(value)
    scalar = _optional_scalar(kind)
    if scalar is not None:
        return None if value is None else scalar(value)
    data, args = json.loads(value), typing.get_args(kind)
    if typing.get_origin(kind) is tuple:
        return tuple(_item(args[0], item) for item in data)
    return {_item(args[0], key): _item(args[1], item) for key, item in data.items()}


def _item(kind: Any, value: Any) -> Any:
    """A JSON item as ``kind`` (left as decoded for ``Any``)."""
    return value if kind is Any else kind(value)


__all__ = ["META_SCHEMA", "SQL_TYPES", "SqliteTable"]
