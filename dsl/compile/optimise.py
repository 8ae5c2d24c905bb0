"""What the compiler does to make the generated code fast without changing a result.

Each of these changes only the time taken: lets are pure, so computing one later (or not at all
on a path that never reads it) gives the same values; a pure built-in of constants gives the
same value at compile time as at run time; a percept fetch nobody reads changes nothing.
"""

from __future__ import annotations

import ast
import copy
from collections.abc import Callable
from typing import Any


def nonzero_constant(node: ast.expr) -> bool:
    return isinstance(node, ast.Constant) and type(node.value) is float and node.value != 0.0


def is_one(node: ast.expr) -> bool:
    return isinstance(node, ast.Constant) and type(node.value) is float and node.value == 1.0


def fold(impl: Callable[..., Any], values: list[Any]) -> ast.Constant | None:
    """A pure function of constants, computed once here: the value it would give every step."""
    if any(type(v) not in (float, complex, bool) for v in values):
        return None
    try:
        value = impl(*values)
    except (ArithmeticError, ValueError):
        return None
    return ast.Constant(value=value) if type(value) in (float, complex, bool) else None


def prune(prologue: list[ast.stmt], body: list[ast.stmt]) -> list[ast.stmt]:
    """The prologue without the percept fetches that neither the body nor a kept fetch reads."""
    read = {n.id for statement in body for n in ast.walk(statement) if isinstance(n, ast.Name)}
    kept: list[ast.stmt] = []
    for statement in reversed(prologue):
        assert isinstance(statement, ast.Assign)
        target = statement.targets[0]
        if isinstance(target, ast.Name) and target.id != "_" and target.id not in read:
            continue
        read.update(n.id for n in ast.walk(statement.value) if isinstance(n, ast.Name))
        kept.append(statement)
    return kept[::-1]


def _let_names(node: ast.AST) -> set[str]:
    return {n.id[2:] for n in ast.walk(node) if isinstance(n, ast.Name) and n.id.startswith("L_")}


def place_lets(
    statements: list[ast.stmt], lets: dict[str, list[ast.stmt]], available: set[str]
) -> list[ast.stmt]:
    """Compute each let just before the first statement on each path that needs it.

    A behaviour's lets cost nothing while another behaviour runs. `lets` maps names to the
    statements that compute them, in dependency order.
    """
    out: list[ast.stmt] = []
    available = set(available)
    for statement in statements:
        own = statement.test if isinstance(statement, ast.If) else statement
        wanted = _let_names(own)
        closure: set[str] = set()
        while wanted - closure:  # a let's own inputs come first
            name = (wanted - closure).pop()
            closure.add(name)
            for part in lets[name]:
                wanted |= _let_names(part)
        for name in lets:  # dependency order
            if name in closure and name not in available:
                out.extend(copy.deepcopy(lets[name]))
                available.add(name)
        if isinstance(statement, ast.If):
            statement.body = place_lets(statement.body, lets, available)
            statement.orelse = place_lets(statement.orelse, lets, available)
        out.append(statement)
    return out
