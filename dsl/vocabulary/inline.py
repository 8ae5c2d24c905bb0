"""Building blocks of inline templates: Python expressions written out in place of a call.

A template does exactly the operations of its built-in's implementation, in the same order, so
the values are the same bit for bit (tests/dsl/test_vocabulary.py checks each on random inputs).
`HELPERS` are the names templates may call; the compiler puts them in the generated code's
namespace.
"""

from __future__ import annotations

import ast
import cmath
import math
from typing import Any

from teamplay.util.angles import wrap_angle

HELPERS = {"_phase": cmath.phase, "_sqrt": math.sqrt, "_wrap": wrap_angle}


def name(id_: str) -> ast.Name:
    return ast.Name(id=id_, ctx=ast.Load())


def store(id_: str) -> ast.Name:
    return ast.Name(id=id_, ctx=ast.Store())


def const(value: Any) -> ast.Constant:
    return ast.Constant(value=value)


def call(func: str, *args: ast.expr) -> ast.Call:
    return ast.Call(func=name(func), args=list(args), keywords=[])


def part(value: ast.expr, attribute: str) -> ast.Attribute:
    return ast.Attribute(value=value, attr=attribute, ctx=ast.Load())


def binop(left: ast.expr, op: ast.operator, right: ast.expr) -> ast.BinOp:
    return ast.BinOp(left=left, op=op, right=right)


def bind(temp: str, value: ast.expr) -> tuple[ast.expr, ast.expr]:
    """(the first use of a value, each later use): `(temp := value)`, then `temp`; a plain
    name or constant is used as it is."""
    if isinstance(value, ast.Name | ast.Constant):
        return value, value
    return ast.NamedExpr(target=store(temp), value=value), name(temp)
