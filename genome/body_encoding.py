"""Body encodings side by side: the direct tree (:mod:`genome.body`) and the CPPN
(:mod:`genome.cppn_body`). One JSON reader and writer and one random-genome entry for both.

A document's ``"kind"`` says which encoding it is: ``"body"`` (a module tree,
:mod:`genome.serialize`) or ``"cppn-body"`` (:mod:`genome.cppn_body`).
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from genome.body import DEFAULT_BODY_LIMITS, BodyGenome, BodyLimits, random_body
from genome.cppn_body import (
    CPPN_BODY_KIND,
    CppnBodyGenome,
    cppn_body_from_dict,
    cppn_body_to_json,
    random_cppn_body,
)
from genome.errors import GenomeError
from genome.serialize import KIND as TREE_KIND
from genome.serialize import body_to_json, from_dict

AnyBodyGenome = BodyGenome | CppnBodyGenome
ENCODINGS: tuple[str, ...] = ("tree", "cppn")
"""The body encodings, by their config name (``[body] encoding``)."""


def check_encoding(encoding: str, where: str = "encoding") -> str:
    """``encoding`` if it is one of :data:`ENCODINGS`, else GenomeError naming ``where``."""
    if encoding not in ENCODINGS:
        raise GenomeError(f"{where}: unknown body encoding {encoding!r} (known: tree, cppn)")
    return encoding


def encoding_of(genome: AnyBodyGenome) -> str:
    return "cppn" if isinstance(genome, CppnBodyGenome) else "tree"


def any_body_to_json(genome: AnyBodyGenome, *, indent: int | None = None) -> str:
    """The JSON text of a body genome of either encoding."""
    if isinstance(genome, CppnBodyGenome):
        return cppn_body_to_json(genome, indent=indent)
    return body_to_json(genome, indent=indent)


def any_body_from_json(text: str, source: str = "<string>") -> AnyBodyGenome:
    """A validated body genome of either encoding; GenomeError names ``source`` and the field."""
    try:
        data: Any = json.loads(text)
    except json.JSONDecodeError as error:
        raise GenomeError(f"{source}: not valid JSON: {error}") from None
    if isinstance(data, dict) and data.get("kind") == CPPN_BODY_KIND:
        return cppn_body_from_dict(data, source)
    if isinstance(data, dict) and data.get("kind") not in (TREE_KIND, None):
        raise GenomeError(
            f"{source}: field 'kind' must be {TREE_KIND!r} or {CPPN_BODY_KIND!r}, "
            f"got {data.get('kind')!r}"
        )
    return from_dict(data, source=source)


def random_body_genome(
    encoding: str,
    family: str,
    rng: np.random.Generator,
    limits: BodyLimits = DEFAULT_BODY_LIMITS,
) -> AnyBodyGenome:
    """A random body genome of ``encoding`` (``"tree"`` or ``"cppn"``)."""
    if check_encoding(encoding) == "cppn":
        return random_cppn_body(family, rng, limits)
    return random_body(family, rng, limits)


__all__ = [
    "ENCODINGS",
    "AnyBodyGenome",
    "any_body_from_json",
    "any_body_to_json",
    "check_encoding",
    "encoding_of",
    "random_body_genome",
]
