"""Building blocks of inline templates: Python expressions written out in place of a call.

A template does exactly the operations of its built-in's implementation, in the same order, so
the values are the same bit for bit (tests/dsl/test_vocabulary.py checks each on random inputs).
`HELPERS` are the names templates may call; the compiler puts them in the generated code's
namespace.
"""

from __future__ import annotations

import ast as py
import cmath
import math
from typing import Any

from teamplay.util.angles import wrap_angle

HELPERS = {"_phase": cmath.phase, "_sqrt": math.sqrt, "_wrap": wrap_angle}


def name(id_: str) -> py.Name:
    return py.Name(id=id_, ctx=py.Load())


def store(id_: str) -> py.Name:
    return py.Name(id=id_, ctx=py.Store())


def const(value: Any) -> py.Constant:
    return py.Constant(value=value)


def call(func: str, *args: py.expr) -> py.Call:
    return py.Call(func=name(func), args=list(args), keywords=[])


def part(value: py.expr, attribute: str) -> py.Attribute:
    return py.Attribute(value=value, attr=attribute, ctx=py.Load())


def binop(left: py.expr, op: py.operator, right: py.expr) -> py.BinOp:
    return py.BinOp(left=left, op=op, right=right)


def bind(temp: str, value: py.expr) -> tuple[py.expr, py.expr]:
    """(the first use of a value, each later use): `(temp := value)`, then `temp`; a plain
    name or constant is used as it is."""
    if isinstance(value, py.Name | py.Constant):
        return value, value
    return py.NamedExpr(target=store(temp), value=value), name(temp)
