"""The house rules of DESIGN.md, checked on the source: who may import whom (packages, and the
layers inside ``ecosystem``), no import circle between modules, and where pybullet and rerun may
appear.

An import is an ``import`` statement at any depth, or a module named by a string that the module
hands to ``importlib.import_module``, ``__import__`` or a fork server's
``set_forkserver_preload`` (a literal, or a name bound to one by an assignment, a loop or a call
of the module's own function)."""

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


STRING_IMPORTS = frozenset({"import_module", "__import__", "set_forkserver_preload"})
"""Calls whose string arguments name modules to import."""


def source_files(package: str, root: Path = ROOT) -> list[Path]:
    return sorted((root / package).rglob("*.py"))


def module_name(path: Path, root: Path = ROOT) -> str:
    """``a/b/c.py`` -> ``a.b.c``; ``a/b/__init__.py`` -> ``a.b``."""
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _import_nodes(tree: ast.AST) -> Iterator[ast.Import | ast.ImportFrom]:
    """Every import statement, at any depth (functions, ``if TYPE_CHECKING:`` blocks included)."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node


def imported_names(path: Path, root: Path = ROOT) -> set[str]:
    """Dotted names that the module at ``path`` imports (see :func:`names_in_source`)."""
    return names_in_source(path.read_text(encoding="utf-8"), module_name(path, root),
                           is_package=path.name == "__init__.py")


def _called_name(call: ast.Call) -> str | None:
    function = call.func
    if isinstance(function, ast.Attribute):
        return function.attr
    return function.id if isinstance(function, ast.Name) else None


def _bindings(tree: ast.AST) -> dict[str, list[ast.expr]]:
    """Name -> the expressions bound to it: assigned, iterated by a ``for`` loop, or passed to
    the parameter of that name in a call of a function the module defines."""
    functions = {node.name: node for node in ast.walk(tree)
                 if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)}
    bound: dict[str, list[ast.expr]] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign | ast.AnnAssign) and node.value is not None:
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for target in targets:
                if isinstance(target, ast.Name):
                    bound.setdefault(target.id, []).append(node.value)
        elif isinstance(node, ast.For | ast.comprehension) and isinstance(node.target, ast.Name):
            bound.setdefault(node.target.id, []).append(node.iter)
        elif isinstance(node, ast.Call) and (called := _called_name(node)) in functions:
            parameters = [a.arg for a in functions[called].args.args]
            for parameter, argument in zip(parameters, node.args, strict=False):
                bound.setdefault(parameter, []).append(argument)
            for keyword in node.keywords:
                if keyword.arg is not None:
                    bound.setdefault(keyword.arg, []).append(keyword.value)
    return bound


def _strings(node: ast.expr, bound: dict[str, list[ast.expr]], seen: set[str]) -> set[str]:
    """The string literals ``node`` is made of, following names through ``bound`` (an f-string
    is not followed: its name is made at run time)."""
    if isinstance(node, ast.Constant):
        return {node.value} if isinstance(node.value, str) else set()
    if isinstance(node, ast.Name):
        if node.id in seen:
            return set()
        seen.add(node.id)
        return set().union(*(_strings(value, bound, seen) for value in bound.get(node.id, [])))
    if isinstance(node, ast.JoinedStr):
        return set()
    return set().union(*(_strings(child, bound, seen) for child in ast.iter_child_nodes(node)
                         if isinstance(child, ast.expr)))


def string_imports(tree: ast.AST) -> set[str]:
    """Module names given as strings to the :data:`STRING_IMPORTS` calls of ``tree``."""
    bound = _bindings(tree)
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and _called_name(node) in STRING_IMPORTS:
            for argument in node.args:
                names |= _strings(argument, bound, set())
    return names


def names_in_source(source: str, module: str, *, is_package: bool = False) -> set[str]:
    """Dotted names that ``source`` (module ``module``) imports, relative imports resolved.

    ``from a import b`` gives both ``a`` and ``a.b`` (``b`` may be a module or a name in ``a``);
    module names given as strings to an import call are imports too (:func:`string_imports`).
    """
    own = module.split(".")
    package = own if is_package else own[:-1]
    tree = ast.parse(source)
    names = string_imports(tree)
    for node in _import_nodes(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
            continue
        base = package[: len(package) - node.level + 1] if node.level else []
        stem = ".".join([*base, *([node.module] if node.module else [])])
        if stem:
            names.add(stem)
        names.update(f"{stem}.{alias.name}" if stem else alias.name for alias in node.names)
    return names


def project_modules(root: Path = ROOT, packages: tuple[str, ...] = PACKAGES) -> dict[str, Path]:
    return {module_name(path, root): path
            for package in packages for path in source_files(package, root)}


def resolve(name: str, modules: dict[str, Path] | set[str]) -> str | None:
    """The project module that ``name`` denotes: the longest dotted prefix that is one."""
    parts = name.split(".")
    for end in range(len(parts), 0, -1):
        candidate = ".".join(parts[:end])
        if candidate in modules:
            return candidate
    return None


def import_graph(root: Path = ROOT, packages: tuple[str, ...] = PACKAGES) -> nx.DiGraph:
    """Module -> module it imports, over the ``packages`` below ``root`` (the five packages)."""
    modules = project_modules(root, packages)
    graph = nx.DiGraph()
    graph.add_nodes_from(modules)
    for name, path in modules.items():
        for imported in imported_names(path, root):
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


def private_imports(source: str) -> list[str]:
    """``module._name`` for every private name that ``source`` imports from a project module."""
    found = []
    for node in _import_nodes(ast.parse(source)):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module is not None:
            top = node.module.split(".")[0]
            if top in PACKAGES or top == "tests":
                found += [f"{node.module}.{alias.name}" for alias in node.names
                          if alias.name.startswith("_") and not alias.name.startswith("__")]
    return found


def test_private_imports_are_found() -> None:
    source = "from ecosystem.sim.world import World, _disconnect\nfrom os import _exit\n"
    assert private_imports(source) == ["ecosystem.sim.world._disconnect"]


def test_no_module_imports_another_modules_private_names() -> None:
    offenders = [
        f"{path.relative_to(ROOT)} imports {name}"
        for folder in (*PACKAGES, "tests", "benchmarks")
        for path in source_files(folder)
        for name in private_imports(path.read_text(encoding="utf-8"))
    ]
    assert not offenders, "\n".join(offenders)


def test_every_ecosystem_folder_is_a_known_layer() -> None:
    folders = {p.name for p in (ROOT / "ecosystem").iterdir() if (p / "__init__.py").exists()}
    files = {p.stem for p in (ROOT / "ecosystem").glob("*.py")}
    assert folders == set(LAYERS), f"layers {LAYERS}, folders {sorted(folders)}"
    assert files == {"__init__"}, f"ecosystem/ holds modules outside its layers: {sorted(files)}"


def test_ecosystem_tests_live_in_the_folder_of_their_layer() -> None:
    tests = ROOT / "tests" / "ecosystem"
    loose = sorted(p.name for p in tests.glob("test_*.py"))
    folders = {p.name for p in tests.iterdir() if p.is_dir() and p.name != "__pycache__"}
    assert not loose, f"tests/ecosystem/ holds tests outside a layer folder: {loose}"
    assert folders == set(LAYERS), f"layers {LAYERS}, test folders {sorted(folders)}"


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


def _write_tree(root: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")


def test_a_circle_closed_by_import_module_or_a_fork_server_preload_is_found(
    tmp_path: Path,
) -> None:
    _write_tree(tmp_path, {
        "pkg/__init__.py": "",
        "pkg/start.py": "from pkg.preloaded import READY\n",
        "pkg/preloaded.py": (
            "import importlib\n"
            "READY = True\n"
            "def _load(names):\n"
            "    for name in names:\n"
            "        importlib.import_module(name)\n"
            "_load(('pkg.start',))\n"
        ),
        "pkg/server.py": (
            "import multiprocessing\n"
            "PRELOAD = ('pkg.client',)\n"
            "def start():\n"
            "    multiprocessing.get_context('forkserver').set_forkserver_preload(list(PRELOAD))\n"
        ),
        "pkg/client.py": "def run():\n    import pkg.server\n",
        "pkg/dynamic.py": "import importlib\nimportlib.import_module(f'pkg.{1}')\n",
    })
    cycles = find_cycles(import_graph(tmp_path, ("pkg",)))
    assert sorted(map(sorted, cycles)) == [["pkg.client", "pkg.server"],
                                           ["pkg.preloaded", "pkg.start"]]


def test_a_module_that_names_its_own_preload_is_no_circle(tmp_path: Path) -> None:
    _write_tree(tmp_path, {
        "pkg/__init__.py": "",
        "pkg/workers.py": "import multiprocessing\n"
                          "multiprocessing.set_forkserver_preload(['pkg.workers'])\n",
    })
    assert find_cycles(import_graph(tmp_path, ("pkg",))) == []


def test_layer_check_flags_an_upward_import() -> None:
    graph = nx.DiGraph([("ecosystem.sim.episode", "ecosystem.runs.recorder"),
                        ("ecosystem.runs.recorder", "ecosystem.sim.outcome")])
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
