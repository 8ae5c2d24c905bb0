"""The options several kinds of step share (`count`, `below`, `hysteresis`): each field once,
with its meaning and schema, how it is read, and what the compiled code makes of it."""

from __future__ import annotations

import ast

from teamplay.util.yamlsource import YamlMap

from ..compile import pyast as a
from ..load.fields import FORMULA_SCHEMA, NAME_SCHEMA
from ..load.reader import Reader, is_whole
from ..strategy import Formula
from .base import Field, Lowering

COUNT = Field("count", "how many robots win", {"type": "integer", "minimum": 1})
BELOW = Field("below", "only robots whose value is below this", dict(FORMULA_SCHEMA))
HYSTERESIS = Field(
    "hysteresis",
    "a margin the holder keeps: off the cost of the robot that claimed the role",
    {**FORMULA_SCHEMA, "minimum": 0},
)
NAME = NAME_SCHEMA
FORMULA = FORMULA_SCHEMA


def read_count(read: Reader, how: YamlMap) -> int | None:
    if "count" not in how:
        return None
    if is_whole(how["count"]) and how["count"] >= 1:
        return int(how["count"])
    read.report("TP113", "`count` must be a whole number, 1 or more", how.value_place("count"))
    return None


def read_optional(read: Reader, how: YamlMap, key: str) -> Formula | None:
    return read.formula(how, key, f"`{key}`") if key in how else None


def margin(c: Lowering, f: Formula | None, body: list[ast.stmt]) -> ast.expr:
    """A step's hysteresis margin this step (0 without one)."""
    return a.const(0.0) if f is None else c.captured(f.node, body)


def thousandths(value: int | None) -> str:
    return "-" if value is None else f"{value / 1000:.3f}"
