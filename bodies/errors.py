"""The error type of the ``bodies`` package."""

from __future__ import annotations

from genome.errors import TolError


class BodyError(TolError):
    """A bad body request: unknown reference body, unknown family catalog, bad body file."""


__all__ = ["BodyError"]
