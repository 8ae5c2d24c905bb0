"""Small constructors of Python syntax trees for the code generator (the vocabulary's inline
templates build theirs with the same blocks, `dsl/vocabulary/inline.py`)."""

from __future__ import annotations

import ast as py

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


def assign(target: str, value: py.expr, line: int) -> py.Assign:
    node = py.Assign(targets=[store(target)], value=value)
    node.lineno = line
    return node


def compare(left: py.expr, op: py.cmpop, right: py.expr) -> py.Compare:
    return py.Compare(left=left, ops=[op], comparators=[right])


def tuple_of(elements: list[py.expr]) -> py.Tuple:
    return py.Tuple(elts=elements, ctx=py.Load())


def robot_loop(set_name: str, depth: int, body: list[py.stmt], numbered: bool = False) -> py.For:
    """`for it<depth>, it_pl<depth> in zip(T_<set>, P_<set>): body`: each robot of a set, with
    its player number (what `it` and `it.<let>` read at that depth); `for it<depth> in T_<set>`
    when the body never reads the number (and `numbered` is not asked for)."""
    number = f"it_pl{depth}"
    reads = any(isinstance(n, py.Name) and n.id == number for b in body for n in py.walk(b))
    if not numbered and not reads:
        return py.For(target=store(f"it{depth}"), iter=name(f"T_{set_name}"), body=body, orelse=[])
    return py.For(
        target=py.Tuple(elts=[store(f"it{depth}"), store(number)], ctx=py.Store()),
        iter=call("zip", name(f"T_{set_name}"), name(f"P_{set_name}")),
        body=body,
        orelse=[],
    )
