"""Parameter files the commands read (``tol simulate --params``, ``tol learn --x0``)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ecosystem.cli.errors import UserError


def read_json(path: Path, option: str) -> Any:
    """The JSON in ``path``; UserError naming ``option`` and the file if it cannot be read."""
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise UserError(f"{option} {path}: cannot read ({error.strerror})") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise UserError(f"{option} {path}: not valid JSON ({error})") from None


def read_parameter_vector(path: Path, option: str) -> np.ndarray:
    """A finite float vector from a JSON list, or from an object's ``parameters`` or
    ``best_parameters`` (so ``tol learn --json`` output can be passed back in)."""
    data = read_json(path, option)
    if isinstance(data, dict):
        key = next((k for k in ("parameters", "best_parameters") if k in data), None)
        if key is None:
            raise UserError(
                f"{option} {path}: an object needs a 'best_parameters' or 'parameters' key"
            )
        data = data[key]
    if not isinstance(data, list) or not all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in data
    ):
        raise UserError(f"{option} {path}: expected a JSON list of numbers")
    vector = np.asarray(data, dtype=float)
    if not np.all(np.isfinite(vector)):
        raise UserError(f"{option} {path}: parameters must be finite numbers")
    return vector
