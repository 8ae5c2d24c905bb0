"""The expression AST: frozen, slotted nodes, each with the span of its source text.

The AST is the contract between the parser, the checker, the compiler and the docs; a second
backend reads the same nodes. `unparse` prints a node back as source the parser reads again.
The strategy around the formulas (roles, behaviours, assign steps) is `dsl/strategy.py`.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from teamplay.util.errors import Place


@dataclass(frozen=True, slots=True)
class Span:
    """Where a node's text stands: file, line and column of its first and last character."""

    path: str
    line: int
    column: int
    end_line: int
    end_column: int

    @property
    def place(self) -> Place:
        return Place(self.path, self.line, self.column)

    @staticmethod
    def at(place: Place, length: int = 1) -> Span:
        return Span(place.path, place.line, place.column, place.line, place.column + length)


@dataclass(frozen=True, slots=True)
class Node:
    span: Span


@dataclass(frozen=True, slots=True)
class Invalid(Node):
    """Text that did not parse (its TP100 is reported): the checker gives it no type."""


@dataclass(frozen=True, slots=True)
class Number(Node):
    value: float


@dataclass(frozen=True, slots=True)
class Boolean(Node):
    value: bool


@dataclass(frozen=True, slots=True)
class Name(Node):
    name: str


@dataclass(frozen=True, slots=True)
class Attribute(Node):
    target: Node
    name: str


@dataclass(frozen=True, slots=True)
class Keyword(Node):
    name: str
    value: Node


@dataclass(frozen=True, slots=True)
class Call(Node):
    function: str
    function_span: Span
    args: tuple[Node, ...]
    keywords: tuple[Keyword, ...]


@dataclass(frozen=True, slots=True)
class Vector(Node):
    x: Node
    y: Node


@dataclass(frozen=True, slots=True)
class Unary(Node):
    op: str  # "-", "+", "not"
    operand: Node


@dataclass(frozen=True, slots=True)
class Binary(Node):
    op: str  # + - * / % ^ and or < <= > >= == !=
    left: Node
    right: Node


@dataclass(frozen=True, slots=True)
class IfElse(Node):
    condition: Node
    then: Node
    otherwise: Node


@dataclass(frozen=True, slots=True)
class Where(Node):
    """`robots where condition`: the robots of a set for which the condition holds (`it`)."""

    robots: Node
    condition: Node


@dataclass(frozen=True, slots=True)
class Bound(Node):
    """`body` with `name` standing for `value`, computed once: a let-function call, expanded
    by the checker (never written by hand; `name` is not a name a file can spell)."""

    name: str
    value: Node
    body: Node


_PRECEDENCE = {
    "or": 1,
    "and": 2,
    "not": 3,
    "<": 4,
    "<=": 4,
    ">": 4,
    ">=": 4,
    "==": 4,
    "!=": 4,
    "+": 5,
    "-": 5,
    "*": 6,
    "/": 6,
    "%": 6,
    "neg": 7,
    "^": 8,
}


def unparse(node: Node) -> str:
    """Source text for a node, fully parenthesised where precedence needs it."""
    return _unparse(node, 0)


def _unparse(node: Node, outer: int) -> str:
    if isinstance(node, Invalid):
        raise ValueError("an invalid formula has no source")
    if isinstance(node, Number):
        value = node.value
        whole = value == value and abs(value) < 1e15 and value == int(value)
        text = str(int(value)) if whole else repr(value)
        return text if value >= 0 else f"({text})"
    if isinstance(node, Boolean):
        return "true" if node.value else "false"
    if isinstance(node, Name):
        return node.name
    if isinstance(node, Attribute):
        target = _unparse(node.target, 9)
        if isinstance(node.target, Number):  # `0.x` would read as the number `0.`
            target = f"({target})"
        return f"{target}.{node.name}"
    if isinstance(node, Call):
        parts = [_unparse(a, 0) for a in node.args]
        parts += [f"{k.name}={_unparse(k.value, 0)}" for k in node.keywords]
        return f"{node.function}({', '.join(parts)})"
    if isinstance(node, Vector):
        return f"[{_unparse(node.x, 0)}, {_unparse(node.y, 0)}]"
    if isinstance(node, IfElse):
        text = (
            f"if {_unparse(node.condition, 0)} then {_unparse(node.then, 0)} "
            f"else {_unparse(node.otherwise, 0)}"
        )
        return f"({text})" if outer else text
    if isinstance(node, Where):
        text = f"{_unparse(node.robots, 1)} where {_unparse(node.condition, 0)}"
        return f"({text})" if outer else text
    if isinstance(node, Bound):
        raise ValueError("an expanded call has no source of its own")
    if isinstance(node, Unary):
        level = _PRECEDENCE["not" if node.op == "not" else "neg"]
        sep = " " if node.op == "not" else ""
        text = f"{node.op}{sep}{_unparse(node.operand, level)}"
        return f"({text})" if outer > level else text
    if isinstance(node, Binary):
        level = _PRECEDENCE[node.op]
        if node.op == "^":  # right-associative
            left, right = _unparse(node.left, level + 1), _unparse(node.right, level)
        elif level == 4:  # comparisons do not chain
            left, right = _unparse(node.left, level + 1), _unparse(node.right, level + 1)
        else:
            left, right = _unparse(node.left, level), _unparse(node.right, level + 1)
        text = f"{left} {node.op} {right}"
        return f"({text})" if outer > level else text
    raise TypeError(f"not an expression node: {node!r}")  # pragma: no cover


def children(node: Node) -> tuple[Node, ...]:
    """The nodes directly under `node`, in source order."""
    if isinstance(node, Attribute):
        return (node.target,)
    if isinstance(node, Call):
        return (*node.args, *(k.value for k in node.keywords))
    if isinstance(node, Vector):
        return (node.x, node.y)
    if isinstance(node, Unary):
        return (node.operand,)
    if isinstance(node, Binary):
        return (node.left, node.right)
    if isinstance(node, IfElse):
        return (node.condition, node.then, node.otherwise)
    if isinstance(node, Where):
        return (node.robots, node.condition)
    if isinstance(node, Bound):
        return (node.value, node.body)
    return ()


def walk(node: Node) -> Iterator[Node]:
    """Every node under `node`, itself first."""
    yield node
    for child in children(node):
        yield from walk(child)
