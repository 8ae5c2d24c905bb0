"""`- optimal: {role: cost_let, ...}`: several roles at once, to the robots whose costs add up
to the least (the paper's team profit)."""

from __future__ import annotations

import ast
from typing import Any

from teamplay.engine.rules import Rules
from teamplay.util.errors import Place
from teamplay.util.yamlsource import YamlMap

from ..check.kinds import Checks
from ..compile import pyast as a
from ..load.reader import Reader
from ..nodes import Span
from ..runtime.auction import PlanStep
from ..runtime.records import OptimalRecord
from ..strategy import OptimalStep
from ..vocabulary import INF
from .base import Kind, Lowering, StepInfo, register
from .options import FORMULA, NAME, margin, thousandths


def _read(read: Reader, how: Any, span: Span, value_place: Place) -> OptimalStep | None:
    if not isinstance(how, YamlMap) or not how:
        read.report(
            "TP002",
            "`optimal` takes a mapping of roles to broadcast cost lets, e.g. "
            "{attacker: c_score, defender: c_defend}",
            value_place,
        )
        return None
    pairs = []
    hysteresis = read.formula(how, "hysteresis", "`hysteresis`") if "hysteresis" in how else None
    for role, cost in how.items():
        if role == "hysteresis":
            continue
        if not isinstance(cost, str) or not cost.isidentifier():
            read.report(
                "TP002",
                f"the cost of `{role}` must be the name of a broadcast let",
                how.value_place(role),
            )
            continue
        pairs.append(
            (read.ref(str(role), how.key_place(role)), read.ref(cost, how.value_place(role)))
        )
    return OptimalStep(tuple(pairs), span, hysteresis)


def _check(checker: Checks, step: OptimalStep, index: int, last: bool) -> None:
    for role, cost in step.roles:
        checker.role(role)
        checker.broadcast_let(cost, "optimal")
    checker.hysteresis(step.hysteresis)


def _plan(index: int, step: OptimalStep, roles: tuple[str, ...], team_size: int) -> PlanStep:
    indexes = tuple(roles.index(role.name) for role, _ in step.roles)
    costs = tuple(cost.name for _, cost in step.roles)
    return PlanStep("optimal", roles=indexes, costs=costs)


def _values(c: Lowering, index: int, step: OptimalStep, body: list[ast.stmt]) -> list[ast.expr]:
    """(my costs as I broadcast them, -, margin, -)."""
    held = margin(c, step.hysteresis, body)
    c.listen()
    mine = a.tuple_of([c.as_sent(cost.name, a.name(f"L_{cost.name}")) for _, cost in step.roles])
    return [mine, a.const(INF), held, a.const(None)]


def _describe(step: OptimalStep, rules: Rules) -> dict[str, Any]:
    return {"by": [cost.name for _, cost in step.roles]}


def _text(record: OptimalRecord, step: StepInfo, roles: tuple[str, ...], player: int) -> str:
    given = ", ".join(f"{roles[r]} #{q}" for r, q in record.given)
    mine = ", ".join(thousandths(c) for c in record.costs)
    return f"optimal: {given} (mine {mine})"


OPTIMAL = register(
    Kind(
        name="optimal",
        doc="several roles together, each to a robot, for the least total of their broadcast "
        "costs (the team profit)",
        step=OptimalStep,
        written="`optimal: {role: cost_let, ...}`",
        modes=(),
        fields=(),
        read=_read,
        check=_check,
        plan=_plan,
        values=_values,
        describe=_describe,
        record=OptimalRecord,
        text=_text,
        ranked=True,
        claim="optimal",
        section="optimal",
        schema={
            "type": "object",
            "description": "roles to broadcast cost lets: least total cost wins",
            "propertyNames": NAME,
            "properties": {"hysteresis": FORMULA},
            "additionalProperties": NAME,
        },
    )
)
