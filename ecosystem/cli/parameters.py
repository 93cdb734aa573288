"""Parameter files the commands read (``tol simulate --params``, ``tol learn --x0``), and the
nesting check every JSON input of ``tol`` passes before it is parsed."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ecosystem.cli.errors import UserError

if TYPE_CHECKING:
    from brains.base import Brain


MAX_JSON_DEPTH = 200
"""The deepest nesting of arrays and objects a JSON input may have (a body genome of the deepest
allowed tree nests far less); deeper text is refused before Python's parser recurses into it."""

_STRING = re.compile(r'"(?:[^"\\]|\\.)*"')


def json_depth(text: str) -> int:
    """The deepest nesting of ``[``/``{`` in JSON ``text`` (brackets inside strings ignored)."""
    depth = deepest = 0
    for char in _STRING.sub("", text):
        if char in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif char in "]}":
            depth -= 1
    return deepest


def check_json_depth(text: str, source: str) -> None:
    """UserError naming ``source`` if ``text`` nests deeper than :data:`MAX_JSON_DEPTH`."""
    depth = json_depth(text)
    if depth > MAX_JSON_DEPTH:
        raise UserError(
            f"{source}: JSON nested {depth} levels deep, more than the {MAX_JSON_DEPTH} allowed"
        )


def read_json(path: Path, option: str) -> Any:
    """The JSON in ``path``; UserError naming ``option`` and the file if it cannot be read."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise UserError(f"{option} {path}: cannot read ({error.strerror})") from None
    except UnicodeDecodeError as error:
        raise UserError(f"{option} {path}: not valid JSON ({error})") from None
    check_json_depth(text, f"{option} {path}")
    try:
        return json.loads(text)
    except json.JSONDecodeError as error:
        raise UserError(f"{option} {path}: not valid JSON ({error})") from None


def read_parameter_vector(
    path: Path, option: str, names: tuple[str, ...] | None = None
) -> np.ndarray:
    """A finite float vector from a JSON list, or from an object's ``parameters`` or
    ``best_parameters`` (so ``tol learn --json`` output can be passed back in), or, given the
    brain's parameter ``names``, from an object with one value per name (a walking pattern:
    ``{"n_step_ph": 58, "h_COM": 0.285, ...}``); a missing or unknown name is refused."""
    data = read_json(path, option)
    if isinstance(data, dict):
        key = next((k for k in ("parameters", "best_parameters") if k in data), None)
        if key is None and names is not None and set(data) & set(names):
            data = _by_name(data, names, f"{option} {path}")
        elif key is None:
            raise UserError(
                f"{option} {path}: an object needs a 'best_parameters' or 'parameters' key"
                + (" or the brain's parameter names" if names else "")
            )
        else:
            data = data[key]
    if not isinstance(data, list) or not all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in data
    ):
        raise UserError(f"{option} {path}: expected a JSON list of numbers")
    vector = np.asarray(data, dtype=float)
    if not np.all(np.isfinite(vector)):
        raise UserError(f"{option} {path}: parameters must be finite numbers")
    return vector


def _by_name(data: dict[str, Any], names: tuple[str, ...], label: str) -> list[Any]:
    """The values of ``data`` in the order of ``names``; UserError naming a missing or unknown
    name."""
    listed = ", ".join(names) if len(names) <= 8 else f"{len(names)} parameter names"
    missing = [name for name in names if name not in data]
    if missing:
        raise UserError(f"{label}: missing {missing[0]!r} (needs {listed})")
    unknown = sorted(set(data) - set(names))
    if unknown:
        raise UserError(f"{label}: unknown key {unknown[0]!r} (expected {listed})")
    return [data[name] for name in names]


def check_within_bounds(brain: Brain, vector: np.ndarray, label: str) -> None:
    """UserError naming ``label`` if a parameter vector lies outside ``brain``'s bounds.

    A brain would clip such values silently (or, for ``cpg``, overflow to NaN); a parameter
    file the user gives is refused instead. A vector of the wrong length is left for the brain
    to refuse with its own message.
    """
    from brains.base import BrainError

    try:
        start = brain.learner_start("vector", vector, np.random.default_rng(0))
    except BrainError:
        return
    if start.bounds is None:
        return
    low, high = (np.asarray(b, dtype=float) for b in start.bounds)
    if low.shape != vector.shape:
        return
    outside = np.flatnonzero((vector < low) | (vector > high))
    if outside.size:
        i = int(outside[0])
        names = getattr(start.brain, "parameter_names", lambda: ())()
        name = f" ({names[i]})" if i < len(names) else ""
        raise UserError(
            f"{label}: {outside.size} of {vector.size} parameters lie outside the brain's "
            f"bounds; the first, entry {i}{name} = {vector[i]:g}, is not in "
            f"[{low[i]:g}, {high[i]:g}]"
        )
