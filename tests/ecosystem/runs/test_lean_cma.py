"""``ecosystem.runs.lean_cma``: cma imported without the plotting and statistics modules its
package loads, the same CMA-ES, and those modules still importable after."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

NOT_FOR_ASK_AND_TELL = ("matplotlib", "matplotlib.pyplot", "scipy.stats")

LEAN = "from ecosystem.runs.lean_cma import keep_cma_import_lean\nkeep_cma_import_lean()\n"

CMAES_RUN = """
import numpy as np
from learners import make_learner
learner = make_learner("cmaes", x0=np.full(6, 0.3), bounds=(np.zeros(6), np.ones(6)),
                       rng=np.random.default_rng(7))
for _ in range(10):
    batch = learner.ask()
    learner.tell(batch, [-float(np.sum((x - 0.8) ** 2)) for x in batch])
print(repr(learner.best.fitness), *learner.best.parameters.tolist())
"""


def run_python(script: str, *, path_first: Path | None = None) -> str:
    """The last line a fresh interpreter prints running ``script`` (``path_first`` ahead of the
    module search path)."""
    environment = dict(os.environ)
    if path_first is not None:
        environment["PYTHONPATH"] = os.pathsep.join(
            [str(path_first), *filter(None, [environment.get("PYTHONPATH")])])
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            check=True, env=environment)
    assert result.stderr == ""  # cma's warning that its plots are unavailable stays silent
    return result.stdout.strip().split("\n")[-1]


def test_cma_imports_without_pyplot_or_scipy_stats_which_load_after_as_usual() -> None:
    loaded = run_python(
        "import sys\n"
        f"{LEAN}import cma\n"
        f"print(cma.CMAEvolutionStrategy.__name__, *[n for n in {NOT_FOR_ASK_AND_TELL!r} "
        "if n in sys.modules])\n"
        "import matplotlib.pyplot, scipy.stats\n"
        "print(scipy.stats.kendalltau([1, 2, 3], [1, 3, 2]).statistic, "
        "matplotlib.pyplot.__name__)\n"
    )
    assert loaded.split()[1] == "matplotlib.pyplot"
    first = run_python(f"{LEAN}import sys\nimport cma\n"
                       f"print(*[n for n in {NOT_FOR_ASK_AND_TELL!r} if n in sys.modules])")
    assert first == ""


def test_modules_already_loaded_are_left_to_cma() -> None:
    kept = run_python(
        "import scipy.stats\n"
        f"{LEAN}import cma\n"
        "print(cma.fitness_models._kendalltau is scipy.stats.kendalltau)\n"
    )
    assert kept == "True"


def test_cmaes_runs_alike_whether_cma_was_imported_whole_or_without_them() -> None:
    without = run_python(LEAN + CMAES_RUN)
    whole = run_python(CMAES_RUN)
    assert without == whole
    assert float(without.split()[0]) > -0.75  # it learned: the start's fitness is -1.5


def test_a_cma_that_needs_them_is_imported_whole(tmp_path: Path) -> None:
    package = tmp_path / "cma"
    package.mkdir()
    (package / "__init__.py").write_text("from . import part\nimport matplotlib\n")
    (package / "part.py").write_text("VALUE = 3\n")
    whole = run_python(
        "import sys\n"
        f"{LEAN}import cma\n"
        "print(cma.part.VALUE, 'matplotlib' in sys.modules)\n",
        path_first=tmp_path,
    )
    assert whole == "3 True"


def test_the_setting_is_made_once_per_process() -> None:
    finders = run_python(f"{LEAN}{LEAN}import sys\n"
                         "print(sum(type(f).__name__ == '_LeanCmaFinder' for f in sys.meta_path))")
    assert finders == "1"


def test_worker_processes_import_cma_lean() -> None:
    loaded = run_python("import sys\n"
                        "from ecosystem.runs.worker_start import import_worker_modules\n"
                        "import_worker_modules()\nimport cma\n"
                        f"print('cma', *[n for n in {NOT_FOR_ASK_AND_TELL!r} if n in sys.modules])")
    assert loaded == "cma"
