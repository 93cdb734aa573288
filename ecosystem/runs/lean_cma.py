"""``cma`` imported without the modules its package loads for uses other than ask and tell.

``import cma`` loads ``matplotlib.pyplot`` (for ``cma.s``, its interactive-shell shortcuts) and
``scipy.stats`` (Kendall's tau for its surrogate models, ``cma.fitness_models``, which has its
own when scipy is missing): most of what ``tol learn gecko --brain cpg --learner cmaes`` spends
outside its learning run beyond the simulator's imports (``benchmarks/bench_startup.py``).
``cma.CMAEvolutionStrategy``'s ask and tell use neither; cma's plots import ``pyplot`` when they
are called.

:func:`keep_cma_import_lean` is a setting of a process, made where a process starts: ``tol``'s own
(:func:`ecosystem.cli.main.main`) and its worker processes (:mod:`ecosystem.runs.worker_start`,
the Dask worker plugin :mod:`ecosystem.runs.dask_worker_setup`). From then on the process's
first ``import cma``, wherever it happens (:mod:`learners.cmaes` imports it when the first CMA-ES
is made), runs with each of :data:`CMA_UNUSED_MODULES` that is not loaded yet marked absent, and
with cma's warning that its plots are then unavailable silenced. The marks are removed after, so
any later ``import matplotlib`` or ``import scipy.stats`` loads them as usual (another thread
importing one of them for the first time in that moment would fail). Modules already loaded are
left to cma. A cma that cannot import without them is imported whole.
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from importlib.abc import Loader, MetaPathFinder
from importlib.machinery import ModuleSpec
from types import ModuleType
from typing import Any

CMA_UNUSED_MODULES: tuple[str, ...] = ("matplotlib", "scipy.stats")
"""What ``cma``'s package imports for uses other than ask and tell, kept out of its import."""


def keep_cma_import_lean() -> None:
    """Have this process import ``cma`` without :data:`CMA_UNUSED_MODULES` (module doc), once
    it is first imported; nothing changes for a cma loaded already. Calling it again is a no-op.
    """
    if not any(isinstance(finder, _LeanCmaFinder) for finder in sys.meta_path):
        sys.meta_path.insert(0, _LeanCmaFinder())


class _LeanCmaFinder(MetaPathFinder):
    """Finds ``cma`` as the other finders do, and has it executed by a :class:`_LeanCmaLoader`."""

    def find_spec(
        self, fullname: str, path: Sequence[str] | None, target: ModuleType | None = None
    ) -> ModuleSpec | None:
        if fullname != "cma":
            return None
        for finder in sys.meta_path:
            if finder is self or not hasattr(finder, "find_spec"):
                continue
            spec: ModuleSpec | None = finder.find_spec(fullname, path, target)
            if spec is not None:
                if spec.loader is not None:
                    spec.loader = _LeanCmaLoader(spec.loader)
                return spec
        return None


class _LeanCmaLoader(Loader):
    """Executes ``cma`` with :data:`CMA_UNUSED_MODULES` marked absent, else whole."""

    def __init__(self, loader: Loader) -> None:
        self._loader = loader

    def create_module(self, spec: ModuleSpec) -> ModuleType | None:
        return self._loader.create_module(spec)

    def exec_module(self, module: ModuleType) -> None:
        try:
            with _marked_absent(CMA_UNUSED_MODULES), warnings.catch_warnings():
                warnings.filterwarnings("ignore", message="(?i)could not import matplotlib")
                self._loader.exec_module(module)
        except ImportError:
            for name in [name for name in sys.modules if name.startswith("cma.")]:
                del sys.modules[name]  # the part of cma imported before it failed
            self._loader.exec_module(module)

    def __getattr__(self, name: str) -> Any:
        """The wrapped loader's other methods (``get_source``, ``get_resource_reader``...)."""
        return getattr(self._loader, name)


@contextmanager
def _marked_absent(names: tuple[str, ...]) -> Iterator[None]:
    """Inside the block, importing one of ``names`` not loaded yet raises ImportError."""
    absent = [name for name in names if name not in sys.modules]
    for name in absent:
        sys.modules[name] = None  # type: ignore[assignment]  # the import system's "absent"
    try:
        yield
    finally:
        for name in absent:
            if sys.modules.get(name, 0) is None:
                del sys.modules[name]


__all__ = ["CMA_UNUSED_MODULES", "keep_cma_import_lean"]
