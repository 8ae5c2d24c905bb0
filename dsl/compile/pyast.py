"""Small constructors of Python syntax trees for the code generator (the vocabulary's inline
templates build theirs with the same blocks, `dsl/vocabulary/inline.py`)."""

from __future__ import annotations

import ast

from ..vocabulary.inline import bind, binop, call, const, name, part, store

__all__ = [
    "assign",
    "bind",
    "binop",
    "call",
    "compare",
    "const",
    "name",
    "part",
    "robot_loop",
    "store",
    "tuple_of",
]


def assign(target: str, value: ast.expr, line: int) -> ast.Assign:
    node = ast.Assign(targets=[store(target)], value=value)
    node.lineno = line
    return node


def compare(left: ast.expr, op: ast.cmpop, right: ast.expr) -> ast.Compare:
    return ast.Compare(left=left, ops=[op], comparators=[right])


def tuple_of(elements: list[ast.expr]) -> ast.Tuple:
    return ast.Tuple(elts=elements, ctx=ast.Load())


def robot_loop(set_name: str, depth: int, body: list[ast.stmt], numbered: bool = False) -> ast.For:
    """`for it<depth>, it_pl<depth> in zip(T_<set>, P_<set>): body`: each robot of a set, with
    its player number (what `it` and `it.<let>` read at that depth); `for it<depth> in T_<set>`
    when the body never reads the number (and `numbered` is not asked for)."""
    number = f"it_pl{depth}"
    reads = any(isinstance(n, ast.Name) and n.id == number for b in body for n in ast.walk(b))
    if not numbered and not reads:
        return ast.For(target=store(f"it{depth}"), iter=name(f"T_{set_name}"), body=body, orelse=[])
    return ast.For(
        target=ast.Tuple(elts=[store(f"it{depth}"), store(number)], ctx=ast.Store()),
        iter=call("zip", name(f"T_{set_name}"), name(f"P_{set_name}")),
        body=body,
        orelse=[],
    )
