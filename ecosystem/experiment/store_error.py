"""The error of run storage: a run directory or database problem the user can act on."""

from __future__ import annotations

from genome.errors import TolError


class StoreError(TolError):
    """A run directory or database problem the user can act on (names the path)."""


__all__ = ["StoreError"]
