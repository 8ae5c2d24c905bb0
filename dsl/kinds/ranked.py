"""`role: {closest: point}` and `role: {lowest: let}`: the robot(s) with the lowest key, each
key a robot's distance to a point as it sensed and broadcast it, or its broadcast let. Both
run as the auction's "keys" step and write a `RankedRecord`."""

from __future__ import annotations

import ast
from typing import Any

from teamplay.engine.rules import Rules
from teamplay.util.yamlsource import YamlMap

from ..check.kinds import Checks
from ..compile import pyast as a
from ..load.reader import Reader
from ..nodes import Span
from ..runtime.auction import PlanStep
from ..runtime.records import RankedRecord
from ..strategy import ClosestStep, LowestStep, Ref
from ..vocabulary import INF, NUMBER, VECTOR
from .base import Field, Kind, Lowering, StepInfo, register
from .options import (
    BELOW,
    COUNT,
    FORMULA,
    HYSTERESIS,
    NAME,
    margin,
    read_count,
    read_optional,
    thousandths,
)


def distance_key(index: int) -> str:
    """The broadcast key of a `closest` step's distance (each robot's own, as it sensed it)."""
    return f"@d{index}"


def _read_closest(
    read: Reader, role: Ref, how: YamlMap, mode: str, span: Span
) -> ClosestStep | None:
    point = read.formula(how, "closest", "`closest`")
    if point is None:
        return None
    count, below = read_count(read, how), read_optional(read, how, "below")
    return ClosestStep(role, point, span, count, below, read_optional(read, how, "hysteresis"))


def _read_lowest(read: Reader, role: Ref, how: YamlMap, mode: str, span: Span) -> LowestStep | None:
    if not (isinstance(how["lowest"], str) and how["lowest"].isidentifier()):
        read.report(
            "TP002", "`lowest` takes the name of a broadcast let", how.value_place("lowest")
        )
        return None
    cost = read.ref(how["lowest"], how.value_place("lowest"))
    count, below = read_count(read, how), read_optional(read, how, "below")
    hysteresis = read_optional(read, how, "hysteresis")
    fallback = read_optional(read, how, "fallback")
    return LowestStep(role, cost, span, count, below, hysteresis, fallback)


def _check(checker: Checks, step: ClosestStep | LowestStep, index: int, last: bool) -> None:
    checker.role(step.role)
    if isinstance(step, ClosestStep):
        checker.formula(step.point, VECTOR, "`closest`")
    else:
        checker.broadcast_let(step.cost, "lowest")
        checker.formula(step.fallback, VECTOR, "`fallback`")
    checker.formula(step.below, NUMBER, "`below`")
    checker.hysteresis(step.hysteresis)


def _plan(
    index: int, step: ClosestStep | LowestStep, roles: tuple[str, ...], team_size: int
) -> PlanStep:
    # a closest step ranks the distances each robot sensed and broadcast (its own, as it sent
    # them), and falls back on sensing when no teammate is heard
    closest = isinstance(step, ClosestStep)
    heard = distance_key(index) if isinstance(step, ClosestStep) else step.cost.name
    fallback = closest or (isinstance(step, LowestStep) and step.fallback is not None)
    count = 1 if step.count is None else step.count
    return PlanStep(
        "keys", roles.index(step.role.name), winners=count, heard=heard, fallback=fallback
    )


def _values(
    c: Lowering, index: int, step: ClosestStep | LowestStep, body: list[ast.stmt]
) -> list[ast.expr]:
    """(key, below, margin, fallback point): my key as I broadcast it at my last step."""
    held = margin(c, step.hysteresis, body)
    c.listen()
    fallback: ast.expr = a.const(None)
    if isinstance(step, LowestStep):
        key: ast.expr = c.as_sent(step.cost.name, a.name(f"L_{step.cost.name}"))
        if step.fallback is not None:
            fallback = c.captured(step.fallback.node, body)
    else:
        point = c.captured(step.point.node, body)
        body.append(a.assign(f"PT{index}", point, c.line(step.point.span)))
        body.append(a.assign(f"D{index}", a.call("abs", a.name(f"PT{index}")), 1))
        c.broadcasts(distance_key(index), a.name(f"D{index}"))
        key = c.as_sent(distance_key(index), a.name(f"D{index}"))
        fallback = a.name(f"PT{index}")
    below = c.captured(step.below.node, body) if step.below else a.const(INF)
    return [key, below, held, fallback]


def _describe_closest(step: ClosestStep, rules: Rules) -> dict[str, Any]:
    return {"count": step.count or 1, "by": f"dist({step.point.text})"}


def _describe_lowest(step: LowestStep, rules: Rules) -> dict[str, Any]:
    return {"count": step.count or 1, "by": step.cost.name}


def text(record: RankedRecord, step: StepInfo, roles: tuple[str, ...], player: int) -> str:
    """`attacker: won c_es 1.234 v #3 1.500`, or who won and my own key; the hysteresis."""
    role = "/".join(step.roles)
    by = "sensed" if record.sensed else step.by or ""
    key = thousandths(record.keys[0]) if record.keys else "-"
    if player in record.winners:
        against = f" v #{record.rival} {thousandths(record.rival_key)}" if record.rival >= 0 else ""
        phrase = f"{role}: won {by} {key}{against}"
    elif record.winners:
        phrase = f"{role}: #{record.winners[0]} {key}, mine {thousandths(record.mine)}"
    else:
        phrase = f"{role}: nobody won, mine {thousandths(record.mine)}"
    if record.margin and record.held:
        phrase += f" (hyst {thousandths(record.margin)} #{','.join(map(str, record.held))})"
    return phrase


FALLBACK = Field(
    "fallback", "`lowest`: when no teammate's cost is heard, closest to this", dict(FORMULA)
)
CLOSEST = register(
    Kind(
        name="closest",
        doc="the robot closest to a point: each robot's distance to it as that robot sensed "
        "it and broadcast it",
        step=ClosestStep,
        written="`role: {closest: point}`",
        modes=("closest",),
        fields=(
            Field("closest", "the robot(s) closest to this point (by sensing)", dict(FORMULA)),
            COUNT,
            BELOW,
            HYSTERESIS,
        ),
        read=_read_closest,
        check=_check,
        plan=_plan,
        values=_values,
        describe=_describe_closest,
        record=RankedRecord,
        text=text,
        ranked=True,
    )
)
LOWEST = register(
    Kind(
        name="lowest",
        doc="the robot with the lowest value of a broadcast let",
        step=LowestStep,
        written="`role: {lowest: let}`",
        modes=("lowest",),
        fields=(
            Field("lowest", "the robot(s) with the lowest broadcast value", dict(NAME)),
            COUNT,
            BELOW,
            HYSTERESIS,
            FALLBACK,
        ),
        read=_read_lowest,
        check=_check,
        plan=_plan,
        values=_values,
        describe=_describe_lowest,
        record=RankedRecord,
        text=text,
        ranked=True,
    )
)
