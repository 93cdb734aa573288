"""Reading recordings back in tests: rows per entity, and the views of the blueprints."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

from rerun.chunk import RrdReader


def rows_per_entity(path: Path) -> Counter[str]:
    """Rows on a timeline per entity (static rows, such as plot names, left out), and 1 for an
    entity with static data only."""
    rows: Counter[str] = Counter()
    static: set[str] = set()
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.is_static:
            static.add(str(chunk.entity_path))
        else:
            rows[str(chunk.entity_path)] += chunk.num_rows
    for entity in static - set(rows):
        rows[entity] = 1
    return rows


def view_origins(path: Path) -> set[tuple[str, str]]:
    """(view class, origin) of every view in the file's blueprints."""
    reader = RrdReader(path)
    found: set[tuple[str, str]] = set()
    for store in reader.blueprints():
        for chunk in reader.stream(store=store).to_chunks():
            batch = chunk.to_record_batch()
            names = batch.schema.names
            if "ViewBlueprint:space_origin" not in names:
                continue
            kinds = batch.column("ViewBlueprint:class_identifier").to_pylist()
            origins = batch.column("ViewBlueprint:space_origin").to_pylist()
            found |= {(k[0], o[0]) for k, o in zip(kinds, origins, strict=True) if k and o}
    return found
