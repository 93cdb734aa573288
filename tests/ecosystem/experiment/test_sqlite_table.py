"""Row dataclasses as SQLite tables: the schema their types give, and values round trip."""

from __future__ import annotations

import math
import sqlite3
from dataclasses import dataclass
from typing import Any

import pytest

from ecosystem.experiment.sqlite_table import SqliteTable


@dataclass(frozen=True, kw_only=True)
class Reading:
    at_s: float
    sensor: int | None
    label: str | None
    level: float
    samples: tuple[float, ...]
    extra: dict[str, Any]
    blob: bytes


READINGS = SqliteTable("readings", Reading, ("UNIQUE (sensor, label)",),
                       nan_as_null=frozenset({"level"}))


def _columns(table: SqliteTable[Any]) -> list[tuple[str, str, int, int]]:
    """(name, type, NOT NULL, primary key) of each column SQLite made of the schema."""
    db = sqlite3.connect(":memory:")
    db.executescript(table.schema())
    return [(r[1], r[2], r[3], r[5]) for r in db.execute(f"PRAGMA table_info({table.name})")]


def test_the_schema_follows_the_field_types() -> None:
    assert _columns(READINGS) == [
        ("at_s", "REAL", 0, 1), ("sensor", "INTEGER", 0, 0), ("label", "TEXT", 0, 0),
        ("level", "REAL", 0, 0), ("samples", "TEXT", 1, 0), ("extra", "TEXT", 1, 0),
        ("blob", "BLOB", 1, 0),
    ]
    assert "UNIQUE (sensor, label)" in READINGS.schema()


def test_rows_round_trip_with_none_nan_and_json() -> None:
    db = sqlite3.connect(":memory:")
    db.executescript(READINGS.schema())
    rows = [
        Reading(at_s=0.5, sensor=None, label=None, level=math.nan, samples=(1.0, 2.5),
                extra={"where": [1, "a"], "n": 3}, blob=b"\x00\x01"),
        Reading(at_s=1.0, sensor=4, label="x", level=2.0, samples=(), extra={}, blob=b""),
    ]
    db.executemany(READINGS.insert_statement(), [READINGS.values(row) for row in rows])
    stored = db.execute(f"SELECT level, samples FROM {READINGS.name} ORDER BY at_s").fetchall()
    assert stored == [(None, "[1.0, 2.5]"), (2.0, "[]")]
    first, second = (READINGS.row(v) for v in db.execute(f"{READINGS.select_statement()} "
                                                          "ORDER BY at_s"))
    assert math.isnan(first.level) and first.extra == {"where": [1, "a"], "n": 3}
    assert (first.sensor, first.label, first.samples) == (None, None, (1.0, 2.5))
    assert second == rows[1]


def test_a_value_that_does_not_decode_names_its_column() -> None:
    with pytest.raises(ValueError, match="column 'samples' does not decode"):
        READINGS.row((0.0, None, None, 1.0, "not json", "{}", b""))
