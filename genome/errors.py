"""The project's root error type, and the error type of the ``genome`` package.

Every error type of the five packages derives from :class:`TolError`. Code that turns failures
into data (a failed individual with its reason, a CLI exit code 2) catches ``TolError`` only; any
other exception is a bug and propagates.
"""

from __future__ import annotations


class TolError(Exception):
    """Root of every Triangle of Life error: bad input or a failure the project knows about."""


class GenomeError(TolError):
    """A malformed genome or a bad genome operation; the message names the field or module."""


__all__ = ["GenomeError", "TolError"]
