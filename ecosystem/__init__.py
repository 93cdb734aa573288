"""Triangle of Life: the world and life of modular robots (simulation, infancy, populations).

The Python entry point of a population run is :func:`run_evolution` (defined in
:mod:`ecosystem.runs.evolution`, loaded on first use so that ``import ecosystem`` stays light);
``__version__`` is the installed distribution's version. See ``docs/python_api.md``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ecosystem.runs.evolution import EvolutionRun as EvolutionRun
    from ecosystem.runs.evolution import run_evolution as run_evolution

DISTRIBUTION = "triangle-of-life"
"""The name this project is installed under (``pip install triangle-of-life``)."""
_LAZY = frozenset({"run_evolution", "EvolutionRun"})


def _version() -> str:
    """The installed distribution's version; from ``pyproject.toml`` in a source tree that is
    not installed."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(DISTRIBUTION)
    except PackageNotFoundError:
        import tomllib
        from pathlib import Path

        pyproject = Path(__file__).resolve().parents[1] / "pyproject.toml"
        return str(tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]["version"])


__version__ = _version()


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        from ecosystem.runs import evolution

        return getattr(evolution, name)
    raise AttributeError(f"module 'ecosystem' has no attribute {name!r}")


__all__ = ["DISTRIBUTION", "EvolutionRun", "__version__", "run_evolution"]
