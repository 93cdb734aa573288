"""Brain genomes: the two kinds a brain can take, and their one JSON reader and writer.

* ``"vector"``: a :class:`genome.vector.VectorGenome` (named parameter values of a direct brain);
* ``"cppn"``: a :class:`genome.cppn.CppnGenome` (the CPPN of a CPPN-encoded brain);
* ``"table"``: a :class:`genome.table.TableGenome` (the lookup tables of a cellular-automaton
  brain).

JSON forms: a vector genome is ``{"schema": 1, "kind": "vector", "values": {...}}``
(:func:`genome.vector.vector_to_dict`); a CPPN genome is wrapped as
``{"kind": "cppn", "cppn": {<CppnGenome.to_dict()>}}``; a table genome is
``{"schema": 1, "kind": "table", ...}`` (:func:`genome.table.table_to_dict`).
"""

from __future__ import annotations

import json
from typing import Any, Literal

from genome.cppn import CppnGenome
from genome.errors import GenomeError
from genome.table import TableGenome, table_from_dict, table_to_dict
from genome.vector import VectorGenome, vector_from_dict, vector_to_dict

GenomeKind = Literal["vector", "cppn", "table"]
"""What genome a brain takes (and what candidates a learner proposes)."""

BrainGenome = VectorGenome | CppnGenome | TableGenome
"""A brain genome of any kind."""


def brain_genome_to_json(genome: BrainGenome) -> str:
    """JSON text of a brain genome (``"kind": "vector"`` or ``"kind": "cppn"``)."""
    if isinstance(genome, CppnGenome):
        return json.dumps({"kind": "cppn", "cppn": genome.to_dict()})
    if isinstance(genome, TableGenome):
        return json.dumps(table_to_dict(genome))
    return json.dumps(vector_to_dict(genome))


def brain_genome_from_json(text: str, source: str = "<brain genome>") -> BrainGenome:
    """Inverse of :func:`brain_genome_to_json`; GenomeError naming ``source`` and the field."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise GenomeError(f"{source}: not valid JSON ({error})") from None
    return brain_genome_from_dict(data, source)


def brain_genome_from_dict(data: Any, source: str = "<brain genome>") -> BrainGenome:
    """A brain genome from its JSON data (see the module doc)."""
    if isinstance(data, dict) and data.get("kind") == "cppn":
        return CppnGenome.from_dict(data.get("cppn") or {}, source=source)
    if isinstance(data, dict) and data.get("kind") == "table":
        return table_from_dict(data, source)
    return vector_from_dict(data, source)


__all__ = [
    "BrainGenome",
    "GenomeKind",
    "brain_genome_from_dict",
    "brain_genome_from_json",
    "brain_genome_to_json",
]
