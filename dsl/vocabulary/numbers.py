"""Arithmetic: the operators' semantics at the edges, and the functions of numbers.

Every one is total: division by zero gives ±inf (nan for 0/0), `%` by zero (or of an infinite
number) nan, a power that overflows inf, a vector too long for a float the length inf, instead
of stopping a match.
"""

from __future__ import annotations

import math
from typing import Any

from teamplay.util.angles import wrap_angle

from ..native import total
from .registry import NUMBER, functions_of, p

INF = math.inf


def divide(a: Any, b: Any) -> Any:
    """IEEE division: x/0 is ±inf (nan for 0/0) instead of stopping the match."""
    try:
        return a / b
    except ZeroDivisionError:
        if isinstance(a, complex):
            return complex(math.nan, math.nan)
        return math.copysign(INF, a) * math.copysign(1.0, b) if a else math.nan


def modulo(a: float, b: float) -> float:
    """`a % b` with a's sign (C's fmod): nan for b = 0 and for an infinite or nan a; a itself
    for an infinite b."""
    return math.fmod(a, b) if b and a - a == 0 else math.nan


def _length(x: Any) -> float:
    try:
        size: float = abs(x)
        return size
    except OverflowError:  # |v| of finite parts past the largest float
        return INF


# abs() total on every float: the length of a vector too long for a float is inf, where
# Python's abs raises OverflowError; the generated code's `abs` is this one
length = total(_length)


def power(a: float, b: float) -> float:
    try:
        result = a**b
    except (OverflowError, ZeroDivisionError):
        return INF
    return result if isinstance(result, float) else math.nan


# the operators `/`, `%` and `^` as the compiled code calls them
OPERATORS = {"_divide": divide, "_modulo": modulo, "_power": power}

function = functions_of("Numbers")

N = NUMBER
function("abs", [p("x", N)], N, "same", "Absolute value.", abs)
function("min", [p("x", N)], N, "same", "Smallest of two or more numbers.", min, variadic=True)
function("max", [p("x", N)], N, "same", "Largest of two or more numbers.", max, variadic=True)
function(
    "clamp",
    [p("x", N), p("low", N), p("high", N)],
    N,
    "same",
    "x limited to [low, high].",
    lambda x, lo, hi: lo if x < lo else hi if x > hi else x,
)
function(
    "sqrt",
    [p("x", N)],
    N,
    None,
    "Square root (nan below 0).",
    lambda x: math.sqrt(x) if x >= 0 else math.nan,
)
function(
    "sin",
    [p("a", N)],
    N,
    None,
    "Sine (nan for an infinite angle).",
    lambda a: math.sin(a) if math.isfinite(a) else math.nan,
)
function(
    "cos",
    [p("a", N)],
    N,
    None,
    "Cosine (nan for an infinite angle).",
    lambda a: math.cos(a) if math.isfinite(a) else math.nan,
)
function("atan2", [p("y", N), p("x", N)], N, "rad", "Angle of (x, y).", math.atan2)
function(
    "wrap", [p("a", N)], N, "rad", "Angle wrapped to (-π, π] (nan for nan or inf).", wrap_angle
)
