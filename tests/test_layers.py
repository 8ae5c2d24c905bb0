"""The layers hold: a lower layer never imports a higher one (docs/architecture.md).

Every import in the package, at the top of a module or inside a function, is checked against
the layer of the module that makes it.
"""

from __future__ import annotations

import ast
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE_DIRS = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
    "package-dir"
]
# each subpackage of `teamplay` and the subpackages it may import (its own is always allowed)
MAY_IMPORT = {
    "util": set(),
    "engine": {"util"},
    "learn": {"util"},
    "dsl": {"util", "engine", "learn", "strategies"},
    "apps": {"util", "engine", "learn", "dsl", "experiments"},
    "env": {"util", "engine", "learn", "dsl", "apps"},
    "cli": {"util", "engine", "learn", "dsl", "apps"},
    # the names a user imports, `python -m teamplay`, teamplay.testing and the pytest plugin
    "facade": {"util", "engine", "dsl", "apps", "cli"},
    "strategies": set(),
    "experiments": set(),
}


def _modules():
    """(layer, module name, path) of every Python module of the package."""
    for package, folder in PACKAGE_DIRS.items():
        layer = "facade" if package == "teamplay" else package.split(".")[1]
        base = ROOT / folder
        files = sorted(base.glob("*.py")) if package == "teamplay" else sorted(base.rglob("*.py"))
        for path in files:
            parts = path.relative_to(base).with_suffix("").parts
            yield layer, ".".join([package, *parts]), path


def _imports(module: str, path: Path):
    """Every teamplay module this one imports, with the line."""
    tree = ast.parse(path.read_text(), str(path))
    is_package = path.name == "__init__.py"
    here = module.split(".") if is_package else module.split(".")[:-1]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = here[: len(here) - node.level + 1] if node.level else []
            target = ".".join([*base, *(node.module.split(".") if node.module else [])])
            names = [target]
        else:
            continue
        for name in names:
            if name.split(".")[0] == "teamplay":
                yield name, node.lineno


FACADE = {p.stem for p in (ROOT / PACKAGE_DIRS["teamplay"]).glob("*.py")}  # teamplay.testing


def _layer(name: str) -> str:
    parts = name.split(".")
    return "facade" if len(parts) == 1 or parts[1] in FACADE else parts[1]


MODULES = list(_modules())


def test_every_folder_is_a_layer():
    assert {layer for layer, _, _ in MODULES} == set(MAY_IMPORT)
    assert len(MODULES) > 50


@pytest.mark.parametrize("layer, module, path", MODULES, ids=[m for _, m, _ in MODULES])
def test_no_module_imports_a_higher_layer(layer, module, path):
    wrong = [
        f"{path.relative_to(ROOT)}:{line} imports {name}"
        for name, line in _imports(module, path)
        if _layer(name) != layer and _layer(name) not in MAY_IMPORT[layer]
    ]
    assert not wrong, "\n".join(wrong)


def test_the_contract_itself_has_no_cycle():
    """Lowest first: each layer imports only layers listed before it."""
    order = [
        "util",
        "engine",
        "learn",
        "strategies",
        "experiments",
        "dsl",
        "apps",
        "env",
        "cli",
        "facade",
    ]
    for position, layer in enumerate(order):
        assert MAY_IMPORT[layer] <= set(order[:position]), layer


# ------------------------------------------------------------------ inside the language

DSL = "teamplay.dsl"
# the order inside dsl/, lowest first: a part imports only the parts listed before it (and
# itself); `runtime` is what generated code calls, so it sits below everything that compiles
DSL_ORDER = [
    {"native", "nodes", "shipped"},
    {"diagnostics"},
    {"vocabulary"},
    {"runtime"},
    {"strategy"},
    {"parser"},
    {"load", "check", "compile", "kinds"},  # the stages and the kinds' registry: by file below
    {"schema", "docgen", "compiled"},
    {"pipeline", "trace"},
    {"teams"},
]
DSL_MODULES: dict[str, Path] = {}  # every dsl file's module (an __init__ as `pkg.__init__`)


def _dsl_target(name: str, alias: str | None) -> str | None:
    """The dsl file an import reaches: `from X import y` is X.y when y is a module, else X."""
    if not name.startswith(DSL):
        return None
    if alias is not None and f"{name}.{alias}" in DSL_MODULES:
        return f"{name}.{alias}"
    if name in DSL_MODULES:
        return name
    if f"{name}.__init__" in DSL_MODULES:
        return f"{name}.__init__"
    return None


def _dsl_edges(module: str, path: Path):
    """(the dsl module imported, line) of every import in a dsl file: at the top, inside a
    function or under TYPE_CHECKING alike."""
    tree = ast.parse(path.read_text(), str(path))
    here = module.split(".")[:-1]  # the package a module (or an __init__) is in
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            pairs = [(alias.name, None) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = here[: len(here) - node.level + 1] if node.level else []
            target = ".".join([*base, *(node.module.split(".") if node.module else [])])
            pairs = [(target, alias.name) for alias in node.names]
        else:
            continue
        for name, alias in pairs:
            found = _dsl_target(name, alias)
            if found is not None and found != module:
                yield found, node.lineno


def _graph() -> dict[str, set[str]]:
    files = {}
    for _, module, path in MODULES:
        if module.startswith(DSL + ".") or module == DSL:
            files[module] = path
    DSL_MODULES.clear()
    DSL_MODULES.update(files)
    return {m: {t for t, _ in _dsl_edges(m, p)} for m, p in files.items()}


def test_no_import_cycle_between_the_language_s_files():
    """Tarjan's strongly connected components of the dsl files' imports: each one file."""
    graph = _graph()
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    cycles: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    assert not cycles, "import cycles inside dsl/: " + "; ".join(" <-> ".join(c) for c in cycles)
    assert len(graph) > 60


def _part(module: str) -> str:
    return module.removeprefix(DSL + ".").split(".")[0]


def test_each_part_of_the_language_imports_only_the_parts_below_it():
    graph = _graph()
    rank = {part: k for k, parts in enumerate(DSL_ORDER) for part in parts}
    assert {_part(m) for m in graph if m != f"{DSL}.__init__"} == set(rank)
    wrong = [
        f"{m} imports {t}"
        for m, targets in graph.items()
        for t in targets
        if m != f"{DSL}.__init__"
        and _part(t) != _part(m)
        and rank[_part(t)] >= rank[_part(m)]
        and not (rank[_part(t)] == rank[_part(m)] == rank["kinds"])
    ]
    assert not wrong, "\n".join(wrong)
