"""The house rules of DESIGN.md, checked on the source: who may import whom (packages, and the
layers inside ``ecosystem``), no import circle between modules, and where pybullet and rerun may
appear."""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import networkx as nx
import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("genome", "bodies", "brains", "learners", "ecosystem")

# package -> project packages it may import
ALLOWED = {
    "genome": {"genome"},
    "bodies": {"genome", "bodies"},
    "brains": {"genome", "bodies", "brains"},
    "learners": {"genome", "learners"},
    "ecosystem": set(PACKAGES),
}

LAYERS = ("sim", "experiment", "life", "runs", "studies", "cli")
"""The layers inside ``ecosystem``, bottom first: a layer imports only itself and layers below."""


def source_files(package: str) -> list[Path]:
    return sorted((ROOT / package).rglob("*.py"))


def module_name(path: Path) -> str:
    """``a/b/c.py`` -> ``a.b.c``; ``a/b/__init__.py`` -> ``a.b``."""
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _import_nodes(tree: ast.AST) -> Iterator[ast.Import | ast.ImportFrom]:
    """Every import statement, at any depth (functions, ``if TYPE_CHECKING:`` blocks included)."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node


def imported_names(path: Path) -> set[str]:
    """Dotted names that the module at ``path`` imports (see :func:`names_in_source`)."""
    return names_in_source(path.read_text(encoding="utf-8"), module_name(path),
                           is_package=path.name == "__init__.py")


def names_in_source(source: str, module: str, *, is_package: bool = False) -> set[str]:
    """Dotted names that ``source`` (module ``module``) imports, relative imports resolved.

    ``from a import b`` gives both ``a`` and ``a.b`` (``b`` may be a module or a name in ``a``).
    """
    own = module.split(".")
    package = own if is_package else own[:-1]
    names: set[str] = set()
    for node in _import_nodes(ast.parse(source)):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
            continue
        base = package[: len(package) - node.level + 1] if node.level else []
        stem = ".".join([*base, *([node.module] if node.module else [])])
        if stem:
            names.add(stem)
        names.update(f"{stem}.{alias.name}" if stem else alias.name for alias in node.names)
    return names


def project_modules() -> dict[str, Path]:
    return {module_name(path): path for package in PACKAGES for path in source_files(package)}


def resolve(name: str, modules: dict[str, Path] | set[str]) -> str | None:
    """The project module that ``name`` denotes: the longest dotted prefix that is one."""
    parts = name.split(".")
    for end in range(len(parts), 0, -1):
        candidate = ".".join(parts[:end])
        if candidate in modules:
            return candidate
    return None


def import_graph() -> nx.DiGraph:
    """Module -> module it imports, over the five packages."""
    modules = project_modules()
    graph = nx.DiGraph()
    graph.add_nodes_from(modules)
    for name, path in modules.items():
        for imported in imported_names(path):
            target = resolve(imported, modules)
            if target is not None and target != name:
                graph.add_edge(name, target)
    return graph


def find_cycles(graph: nx.DiGraph) -> list[list[str]]:
    """One cycle per strongly connected knot of ``graph`` (each as the list of its modules)."""
    cycles = []
    for component in nx.strongly_connected_components(graph):
        if len(component) > 1:
            cycle = nx.find_cycle(graph.subgraph(component))
            cycles.append([edge[0] for edge in cycle])
    return sorted(cycles)


def describe(cycle: list[str]) -> str:
    return " -> ".join([*cycle, cycle[0]])


def layer_of(module: str) -> str | None:
    """The ``ecosystem`` layer a module belongs to (None for modules outside ecosystem's layers)."""
    parts = module.split(".")
    return parts[1] if parts[0] == "ecosystem" and len(parts) > 1 else None


def layer_offenders(graph: nx.DiGraph) -> list[str]:
    """Edges of ``graph`` that point from an ecosystem layer to a layer above it."""
    offenders = []
    for source, target in graph.edges:
        low, high = layer_of(target), layer_of(source)
        if low is not None and high is not None and LAYERS.index(low) > LAYERS.index(high):
            offenders.append(f"{source} ({high}) imports {target} ({low})")
    return sorted(offenders)


@pytest.mark.parametrize("package", PACKAGES)
def test_dependencies_point_one_way(package: str) -> None:
    offenders = []
    for path in source_files(package):
        for name in imported_names(path):
            top = name.split(".")[0]
            if top in PACKAGES and top not in ALLOWED[package]:
                offenders.append(f"{path.relative_to(ROOT)} imports {name}")
    assert not offenders, "\n".join(offenders)


def test_every_ecosystem_folder_is_a_known_layer() -> None:
    folders = {p.name for p in (ROOT / "ecosystem").iterdir() if (p / "__init__.py").exists()}
    files = {p.stem for p in (ROOT / "ecosystem").glob("*.py")}
    assert folders == set(LAYERS), f"layers {LAYERS}, folders {sorted(folders)}"
    assert files == {"__init__"}, f"ecosystem/ holds modules outside its layers: {sorted(files)}"


TOP_LEVEL_IMPORTS = {
    "__future__", "__future__.annotations", "typing", "typing.TYPE_CHECKING", "typing.Any",
    "importlib.metadata", "importlib.metadata.PackageNotFoundError", "importlib.metadata.version",
    "tomllib", "pathlib", "pathlib.Path",
    "ecosystem.runs", "ecosystem.runs.evolution", "ecosystem.runs.evolution.EvolutionRun",
    "ecosystem.runs.evolution.run_evolution",
}
"""``import ecosystem`` loads nothing of the project: its top level finds its version and, on
first use only, loads the Python API of runs (:mod:`ecosystem.runs.evolution`)."""


def test_ecosystem_top_level_imports_only_its_version_and_the_lazy_api() -> None:
    assert imported_names(ROOT / "ecosystem" / "__init__.py") <= TOP_LEVEL_IMPORTS


def test_importing_ecosystem_loads_none_of_its_layers() -> None:
    import subprocess
    import sys

    code = ("import sys, ecosystem; "
            "print(sorted(m for m in sys.modules if m.startswith('ecosystem.')))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True, cwd=ROOT).stdout.strip()
    assert loaded == "[]"


def test_ecosystem_layers_import_only_themselves_and_below() -> None:
    offenders = layer_offenders(import_graph())
    assert not offenders, "layer order " + " < ".join(LAYERS) + ":\n" + "\n".join(offenders)


def test_no_import_circle_between_modules() -> None:
    cycles = find_cycles(import_graph())
    assert not cycles, "import circles:\n" + "\n".join(describe(c) for c in cycles)


def test_cycle_finder_names_a_circle_and_passes_a_tree() -> None:
    graph = nx.DiGraph([("a.x", "a.y"), ("a.y", "a.z"), ("a.z", "a.x"), ("a.z", "b.w")])
    (cycle,) = find_cycles(graph)
    assert set(cycle) == {"a.x", "a.y", "a.z"}
    assert describe(cycle).count(" -> ") == 3
    graph.remove_edge("a.z", "a.x")
    assert find_cycles(graph) == []


def test_layer_check_flags_an_upward_import() -> None:
    graph = nx.DiGraph([("ecosystem.sim.episode", "ecosystem.runs.recorder"),
                        ("ecosystem.runs.recorder", "ecosystem.sim.kinematics")])
    assert layer_offenders(graph) == [
        "ecosystem.sim.episode (sim) imports ecosystem.runs.recorder (runs)"
    ]


def test_imports_are_read_at_every_depth_and_relative_ones_resolved() -> None:
    source = (
        "from typing import TYPE_CHECKING\n"
        "from . import world\n"
        "from ..runs.recorder import RerunRecorder\n"
        "if TYPE_CHECKING:\n    from ecosystem.life import individual\n"
        "def f():\n    import ecosystem.cli.main\n"
    )
    names = names_in_source(source, "ecosystem.sim.probe")
    resolved = {resolve(name, project_modules()) for name in names} - {None}
    assert resolved == {"ecosystem.sim", "ecosystem.sim.world", "ecosystem.runs.recorder",
                        "ecosystem.life", "ecosystem.life.individual", "ecosystem.cli.main"}
    assert names_in_source("from . import b", "pkg", is_package=True) == {"pkg", "pkg.b"}


def test_pybullet_is_imported_only_in_ecosystem_sim() -> None:
    offenders = [
        str(path.relative_to(ROOT))
        for package in PACKAGES
        for path in source_files(package)
        if any(n.split(".")[0] in {"pybullet", "pybullet_data", "pybullet_utils"}
               for n in imported_names(path))
        and not path.is_relative_to(ROOT / "ecosystem" / "sim")
    ]
    assert not offenders, offenders


def test_rerun_is_imported_only_in_ecosystem_runs() -> None:
    offenders = [
        str(path.relative_to(ROOT))
        for package in PACKAGES
        for path in source_files(package)
        if any(n.split(".")[0] == "rerun" for n in imported_names(path))
        and not path.is_relative_to(ROOT / "ecosystem" / "runs")
    ]
    assert not offenders, offenders
