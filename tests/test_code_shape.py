"""The code keeps the shape a new maintainer can read: no module over 600 lines, no function
over 80, and no shipped team named in the package's code (teams are data: strategies/)."""

from __future__ import annotations

import ast
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
    "package-dir"
].values()
SOURCES = sorted({p for folder in FOLDERS for p in (ROOT / folder).rglob("*.py")})
MODULE_LINES, FUNCTION_LINES = 600, 80


def _functions(tree: ast.AST):
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            yield node


def test_no_module_is_over_600_lines():
    long = {
        str(p.relative_to(ROOT)): n
        for p in SOURCES
        if (n := len(p.read_text().splitlines())) > MODULE_LINES
    }
    assert not long, long


def test_no_function_is_over_80_lines():
    long = {}
    for path in SOURCES:
        for fn in _functions(ast.parse(path.read_text())):
            length = fn.end_lineno - fn.lineno + 1
            if length > FUNCTION_LINES:
                long[f"{path.relative_to(ROOT)}:{fn.lineno} {fn.name}"] = length
    assert not long, long


# shipped names that are also English words, found only as a whole string ("static roles")
WORDS = {"static", "market"}


def test_no_module_names_a_shipped_team():
    """Which teams the paper's experiments train and play is data (experiments/paper.yaml)."""
    names = {p.stem for p in (ROOT / "strategies").glob("*.yaml")}
    assert names >= WORDS and len(names) > 5
    found = []
    for path in SOURCES:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Constant) and isinstance(node.value, str):
                words = {w.strip(".,:;()`'\"") for w in node.value.split()}
                hits = {n for n in names - WORDS if n in words}
                hits |= {n for n in names if node.value == n or f"{n}.yaml" in words}
                found += [f"{path.relative_to(ROOT)}:{node.lineno} {sorted(hits)}"] if hits else []
    assert not found, "\n".join(found)
