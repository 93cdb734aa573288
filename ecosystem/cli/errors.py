"""The CLI's own error type: a problem with the user's input that no library type names."""

from __future__ import annotations

from genome.errors import TolError


class UserError(TolError):
    """A problem with the user's input; printed as one line, exit code 2."""


__all__ = ["UserError"]
