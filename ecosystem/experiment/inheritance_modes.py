"""The inheritance modes of an experiment (paper 001 sec. 2.6), light enough for ``tol``'s parser.

``darwinian``: a child is its genome, evaluated once as born; ``baldwinian``: it learns, and
learning only steers selection; ``lamarckian``: it learns and passes on what it learned
(:mod:`ecosystem.life.inheritance`).
"""

from __future__ import annotations

from typing import Literal, get_args

Inheritance = Literal["darwinian", "baldwinian", "lamarckian"]
INHERITANCE_MODES: tuple[str, ...] = get_args(Inheritance)

__all__ = ["INHERITANCE_MODES", "Inheritance"]
