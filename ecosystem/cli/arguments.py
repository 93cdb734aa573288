"""Checked number arguments for every ``tol`` command, as argparse ``type=`` functions.

A value out of range raises :class:`argparse.ArgumentTypeError`, which argparse turns into one
usage line and ``error: argument --seed: ...`` on stderr with exit code 2, before any work starts.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

SEED_LIMIT = 2**63
"""Seeds are below 2**63: they are written to TOML and SQLite, whose integers are 64-bit signed."""


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None


def _at_least(low: int, what: str) -> Callable[[str], int]:
    def parse(text: str) -> int:
        value = _integer(text)
        if value < low:
            raise argparse.ArgumentTypeError(f"must be {what}, got {value}")
        return value

    return parse


positive_int = _at_least(1, "an integer >= 1")
"""An integer >= 1 (counts: evaluations, workers, modules, ids)."""

non_negative_int = _at_least(0, "an integer >= 0")
"""An integer >= 0 (limits where 0 means "none", such as a tree depth)."""


def seed(text: str) -> int:
    """A root random seed: an integer with 0 <= seed < 2**63."""
    value = _integer(text)
    if not 0 <= value < SEED_LIMIT:
        raise argparse.ArgumentTypeError(f"must be an integer in [0, 2**63), got {value}")
    return value


def positive_float(text: str) -> float:
    """A finite float > 0 (durations in s)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text}")
    return value


__all__ = ["SEED_LIMIT", "non_negative_int", "positive_float", "positive_int", "seed"]
