"""What the compiler does to make the generated code fast without changing a result.

Each of these changes only the time taken: lets are pure, so computing one later (or not at all
on a path that never reads it) gives the same values; a pure built-in of constants gives the
same value at compile time as at run time; a percept fetch nobody reads changes nothing.
"""

from __future__ import annotations

import ast as py
import copy
from collections.abc import Callable
from typing import Any


def nonzero_constant(node: py.expr) -> bool:
    return isinstance(node, py.Constant) and type(node.value) is float and node.value != 0.0


def is_one(node: py.expr) -> bool:
    return isinstance(node, py.Constant) and type(node.value) is float and node.value == 1.0


def fold(impl: Callable[..., Any], values: list[Any]) -> py.Constant | None:
    """A pure function of constants, computed once here: the value it would give every step."""
    if any(type(v) not in (float, complex, bool) for v in values):
        return None
    try:
        value = impl(*values)
    except (ArithmeticError, ValueError):
        return None
    return py.Constant(value=value) if type(value) in (float, complex, bool) else None


def prune(prologue: list[py.stmt], body: list[py.stmt]) -> list[py.stmt]:
    """The prologue without the percept fetches that neither the body nor a kept fetch reads."""
    read = {n.id for statement in body for n in py.walk(statement) if isinstance(n, py.Name)}
    kept: list[py.stmt] = []
    for statement in reversed(prologue):
        assert isinstance(statement, py.Assign)
        target = statement.targets[0]
        if isinstance(target, py.Name) and target.id != "_" and target.id not in read:
            continue
        read.update(n.id for n in py.walk(statement.value) if isinstance(n, py.Name))
        kept.append(statement)
    return kept[::-1]


def _let_names(node: py.AST) -> set[str]:
    return {n.id[2:] for n in py.walk(node) if isinstance(n, py.Name) and n.id.startswith("L_")}


def place_lets(
    statements: list[py.stmt], lets: dict[str, list[py.stmt]], available: set[str]
) -> list[py.stmt]:
    """Compute each let just before the first statement on each path that needs it.

    A behaviour's lets cost nothing while another behaviour runs. `lets` maps names to the
    statements that compute them, in dependency order.
    """
    out: list[py.stmt] = []
    available = set(available)
    for statement in statements:
        own = statement.test if isinstance(statement, py.If) else statement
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
        if isinstance(statement, py.If):
            statement.body = place_lets(statement.body, lets, available)
            statement.orelse = place_lets(statement.orelse, lets, available)
        out.append(statement)
    return out
