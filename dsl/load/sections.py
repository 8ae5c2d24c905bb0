"""Readers for the simple sections: params, let, broadcast and memory."""

from __future__ import annotations

import math
from typing import Any

from teamplay.util.errors import Place
from teamplay.util.yamlsource import YamlList, YamlMap

from ..nodes import Span
from ..strategy import Let, LetFunction, Param, Ref
from .fields import MEMORY, PARAM_KEYS, UNITS
from .reader import Reader, is_number


def read_params(read: Reader, data: YamlMap) -> dict[str, Param]:
    out = {}
    for name, value, place, vplace in read.entries(data, "params"):
        param = _param(read, name, value, place, vplace)
        if param is not None:
            out[name] = param
    return out


def _param(read: Reader, name: str, value: Any, place: Place, vplace: Place) -> Param | None:
    span = Span.at(place, len(name))
    if is_number(value):
        if not math.isfinite(value):
            read.report("TP113", f"param `{name}` must be a finite number", vplace)
            return None
        return Param(name, float(value), span)
    if not isinstance(value, YamlMap):
        read.report("TP002", f"param `{name}` must be a number or {{value, range, unit}}", vplace)
        return None
    read.unknown_keys(value, PARAM_KEYS, f"unknown field `{{}}` in param `{name}`", "a param")
    number = value.get("value")
    if not isinstance(number, int | float) or isinstance(number, bool):
        read.report("TP002", f"param `{name}` needs a numeric `value`", value.place)
        return None
    if not math.isfinite(number):
        read.report("TP113", f"param `{name}`: `value` must be a finite number", value.place)
        return None
    bounds = None
    if "range" in value:
        given = value["range"]
        ok = isinstance(given, YamlList) and len(given) == 2 and all(is_number(b) for b in given)
        if not ok or not given[0] <= given[1]:  # NaN is no bound; -.inf and .inf are
            read.report(
                "TP113", f"param `{name}`: `range` must be [low, high]", value.value_place("range")
            )
        elif not given[0] <= number <= given[1]:
            read.report(
                "TP113",
                f"param `{name}`: value {number:g} is outside its range "
                f"[{given[0]:g}, {given[1]:g}]",
                value.value_place("value"),
            )
        else:
            bounds = (float(given[0]), float(given[1]))
    unit = None
    if "unit" in value:
        if value["unit"] in UNITS:
            unit = value["unit"]
        else:
            read.report(
                "TP113",
                f"param `{name}`: unit must be one of {', '.join(UNITS)}",
                value.value_place("unit"),
            )
    return Param(name, float(number), span, bounds, unit, str(value.get("doc", "")))


def read_lets(read: Reader, data: YamlMap) -> list[Let | LetFunction]:
    """The lets, in order: plain ones, and let-functions `name(a, b): formula`."""
    out: list[Let | LetFunction] = []
    section = data["let"]
    for name, params, key, _value, place, _ in read.signed_entries(data, "let"):
        formula = read.formula(section, key, f"let `{name}`")
        if formula is None:
            continue
        span = Span.at(place, len(name))
        if params is None:
            out.append(Let(name, formula, span))
        else:
            out.append(LetFunction(name, params, formula, span))
    return out


def read_broadcast(read: Reader, data: YamlMap) -> tuple[Ref, ...] | None:
    value = data["broadcast"]
    if isinstance(value, YamlList) and all(isinstance(v, str) for v in value):
        return tuple(read.ref(v, value.item_place(i)) for i, v in enumerate(value))
    read.report("TP002", "`broadcast` takes a list of let names", data.value_place("broadcast"))
    return None


def read_memory(read: Reader, data: YamlMap) -> float | None:
    value = data["memory"]
    problem = MEMORY.problem(value)
    if problem is None:
        return float(value)
    read.report("TP113", f"`memory` {problem}", data.value_place("memory"))
    return None
