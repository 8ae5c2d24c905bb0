"""What the checker does to formulas beyond typing them: a let-function's formula copied with
its parameters renamed for one call, and the parts of a formula outside its aggregates."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace

from .. import nodes
from ..vocabulary import FUNCTIONS


def substitute(node: nodes.Node, names: dict[str, str]) -> nodes.Node:
    """A fresh copy of `node` (new nodes, same spans) with each name in `names` renamed."""
    if isinstance(node, nodes.Name):
        return nodes.Name(node.span, names.get(node.name, node.name))
    if isinstance(node, nodes.Number | nodes.Boolean | nodes.Invalid):
        return replace(node)
    if isinstance(node, nodes.Attribute):
        return nodes.Attribute(node.span, substitute(node.target, names), node.name)
    if isinstance(node, nodes.Call):
        return nodes.Call(
            node.span,
            node.function,
            node.function_span,
            tuple(substitute(a, names) for a in node.args),
            tuple(nodes.Keyword(k.span, k.name, substitute(k.value, names)) for k in node.keywords),
        )
    if isinstance(node, nodes.Vector):
        return nodes.Vector(node.span, substitute(node.x, names), substitute(node.y, names))
    if isinstance(node, nodes.Unary):
        return nodes.Unary(node.span, node.op, substitute(node.operand, names))
    if isinstance(node, nodes.Binary):
        return nodes.Binary(
            node.span, node.op, substitute(node.left, names), substitute(node.right, names)
        )
    if isinstance(node, nodes.IfElse):
        return nodes.IfElse(
            node.span,
            substitute(node.condition, names),
            substitute(node.then, names),
            substitute(node.otherwise, names),
        )
    if isinstance(node, nodes.Where):
        return nodes.Where(
            node.span, substitute(node.robots, names), substitute(node.condition, names)
        )
    if isinstance(node, nodes.Bound):
        return nodes.Bound(
            node.span, node.name, substitute(node.value, names), substitute(node.body, names)
        )
    raise TypeError(node)  # pragma: no cover


def free_nodes(node: nodes.Node) -> Iterator[nodes.Node]:
    """The nodes of a formula outside the per-robot arguments of its aggregates and `where`
    conditions (where `it` is the inner robot, not the one around the formula)."""
    yield node
    if isinstance(node, nodes.Call) and node.function in FUNCTIONS:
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
    if isinstance(node, nodes.Where):
        yield from free_nodes(node.robots)
        return
    for child in nodes.children(node):
        yield from free_nodes(child)
