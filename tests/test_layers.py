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
