"""What the checker does to formulas beyond typing them: a let-function's formula copied with
its parameters renamed for one call, and the parts of a formula outside its aggregates."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace

from .. import ast
from ..vocabulary import FUNCTIONS


def substitute(node: ast.Node, names: dict[str, str]) -> ast.Node:
    """A fresh copy of `node` (new nodes, same spans) with each name in `names` renamed."""
    if isinstance(node, ast.Name):
        return ast.Name(node.span, names.get(node.name, node.name))
    if isinstance(node, ast.Number | ast.Boolean | ast.Invalid):
        return replace(node)
    if isinstance(node, ast.Attribute):
        return ast.Attribute(node.span, substitute(node.target, names), node.name)
    if isinstance(node, ast.Call):
        return ast.Call(
            node.span,
            node.function,
            node.function_span,
            tuple(substitute(a, names) for a in node.args),
            tuple(ast.Keyword(k.span, k.name, substitute(k.value, names)) for k in node.keywords),
        )
    if isinstance(node, ast.Vector):
        return ast.Vector(node.span, substitute(node.x, names), substitute(node.y, names))
    if isinstance(node, ast.Unary):
        return ast.Unary(node.span, node.op, substitute(node.operand, names))
    if isinstance(node, ast.Binary):
        return ast.Binary(
            node.span, node.op, substitute(node.left, names), substitute(node.right, names)
        )
    if isinstance(node, ast.IfElse):
        return ast.IfElse(
            node.span,
            substitute(node.condition, names),
            substitute(node.then, names),
            substitute(node.otherwise, names),
        )
    if isinstance(node, ast.Where):
        return ast.Where(
            node.span, substitute(node.robots, names), substitute(node.condition, names)
        )
    if isinstance(node, ast.Bound):
        return ast.Bound(
            node.span, node.name, substitute(node.value, names), substitute(node.body, names)
        )
    raise TypeError(node)  # pragma: no cover


def free_nodes(node: ast.Node) -> Iterator[ast.Node]:
    """The nodes of a formula outside the per-robot arguments of its aggregates and `where`
    conditions (where `it` is the inner robot, not the one around the formula)."""
    yield node
    if isinstance(node, ast.Call) and node.function in FUNCTIONS:
        fn = FUNCTIONS[node.function]
        inner = {p.name for p in fn.params if p.per_robot}
        names = [p.name for p in fn.params]
        for position, arg in enumerate(node.args):
            if position < len(names) and names[position] in inner:
                continue
            yield from free_nodes(arg)
        for keyword in node.keywords:
            if keyword.name not in inner:
                yield from free_nodes(keyword.value)
        return
    if isinstance(node, ast.Where):
        yield from free_nodes(node.robots)
        return
    for child in ast.children(node):
        yield from free_nodes(child)
