"""`role: {match: robots, at: point}`: one-to-one marking. Up to `count` robots take the role,
each matched to a distinct robot of the set, for the least total distance to the points `at`
gives (`it` the target; default the target itself)."""

from __future__ import annotations

import ast
from typing import Any

from teamplay.engine.rules import Rules
from teamplay.util.yamlsource import YamlMap

from ..check.kinds import ANY, Checks, Env
from ..compile import pyast as a
from ..load.reader import Reader
from ..nodes import Span
from ..runtime.auction import MARK, PlanStep
from ..runtime.records import MatchRecord
from ..strategy import MatchStep, Ref
from ..vocabulary import INF, ROBOTS, VECTOR
from .base import Field, Kind, Lowering, StepInfo, register
from .options import COUNT, FORMULA, HYSTERESIS, margin, read_count, read_optional, thousandths


def rows_key(index: int) -> str:
    """The broadcast key of a `match` step's distances, one per target (inf: not a target)."""
    return f"@m{index}"


def _read(read: Reader, role: Ref, how: YamlMap, mode: str, span: Span) -> MatchStep | None:
    targets = read.formula(how, "match", "`match`")
    if targets is None:
        return None
    at = read.formula(how, "at", "`at`") if "at" in how else None
    count = read_count(read, how)
    read_optional(read, how, "below")  # (reported by the loader: not a `match` field)
    return MatchStep(role, targets, span, at, count, read_optional(read, how, "hysteresis"))


def _check(checker: Checks, step: MatchStep, index: int, last: bool) -> None:
    checker.role(step.role)
    t, _ = checker.formula(step.targets, None)
    if t not in (ROBOTS, ANY):
        checker.report(
            "TP105",
            f"`match` takes a robot set to match to (opponents, ... where ...), not a {t}",
            step.targets.node.span,
        )
    else:
        kind = checker.checked.sets.get(id(step.targets.node), "unknown")
        if step.at is not None:
            checker.formula(step.at, VECTOR, "`at`", Env(it=kind))
        if kind != "opponents" and kind != "unknown":
            checker.report(
                "TP105",
                "`match` matches robots to opponents (filtered with `where` as needed)",
                step.targets.node.span,
            )
    checker.hysteresis(step.hysteresis)


def _plan(index: int, step: MatchStep, roles: tuple[str, ...], team_size: int) -> PlanStep:
    count = team_size if step.count is None else step.count
    return PlanStep("match", roles.index(step.role.name), winners=count, heard=rows_key(index))


def _values(c: Lowering, index: int, step: MatchStep, body: list[ast.stmt]) -> list[ast.expr]:
    """My distance to each target's point, by player number (inf: not a target), which I
    broadcast, and the points, to sense an unheard teammate's."""
    held = margin(c, step.hysteresis, body)
    c.listen()
    n = c.rules.team_size
    rows, points = f"R{index}", f"Q{index}"
    line = c.line(step.targets.span)
    for name, empty in ((rows, INF), (points, None)):
        filled = a.binop(ast.List(elts=[a.const(empty)], ctx=ast.Load()), ast.Mult(), a.const(n))
        body.append(a.assign(name, filled, line))
    saved, c.pending = c.pending, []
    try:
        suffix = c.robot_set(step.targets.node)
        depth = c.loop_depth
        if step.at is not None:
            at_pre, at = c.per_robot(step.at.node)
        else:
            at_pre, at = [], a.name(f"it{depth}")
        target = a.name(f"it_pl{depth}")
        point = a.name(f"_pt{index}")
        loop = [
            *at_pre,
            a.assign(f"_pt{index}", at, line),
            ast.Assign(
                targets=[ast.Subscript(value=a.name(points), slice=target, ctx=ast.Store())],
                value=point,
            ),
            ast.Assign(
                targets=[ast.Subscript(value=a.name(rows), slice=target, ctx=ast.Store())],
                value=a.call("abs", point),
            ),
        ]
        body += [*c.pending, a.robot_loop(suffix, depth, loop, numbered=True)]
    finally:
        c.pending = saved
    body.append(a.assign(rows, a.call("tuple", a.name(rows)), line))
    c.broadcasts(rows_key(index), a.name(rows))
    c.broadcasts(MARK, a.part(a.name("S"), "marked"))
    return [c.as_sent(rows_key(index), a.name(rows)), a.const(INF), held, a.name(points)]


def _describe(step: MatchStep, rules: Rules) -> dict[str, Any]:
    return {
        "count": step.count or rules.team_size,
        "by": f"dist({step.at.text if step.at else 'it'})",
        "to": step.targets.text,
    }


def _text(record: MatchRecord, step: StepInfo, roles: tuple[str, ...], player: int) -> str:
    role = "/".join(step.roles)
    if not record.pairs:
        return f"{role}: nobody matched"
    pairs = ", ".join(f"#{q}→#{t}" for q, t in record.pairs)
    mine = dict(record.pairs).get(player)
    if mine is None:
        return f"{role}: {pairs}"
    far = record.distances[mine] if 0 <= mine < len(record.distances) else None
    return f"{role}: marks #{mine} at {thousandths(far)} ({pairs})"


MATCH = register(
    Kind(
        name="match",
        doc="up to `count` robots, each matched to a distinct robot of the set, for the least "
        "total distance to the points `at` gives (`it` the target; default: the target itself)",
        step=MatchStep,
        written="`role: {match: SET, at: point}`",
        modes=("match",),
        fields=(
            Field(
                "match",
                "a robot set: each winner matched to a distinct one, least total distance",
                dict(FORMULA),
            ),
            Field("at", "`match`: the point of each target `it` (default: it)", dict(FORMULA)),
            COUNT,
            HYSTERESIS,
        ),
        read=_read,
        check=_check,
        plan=_plan,
        values=_values,
        describe=_describe,
        record=MatchRecord,
        text=_text,
        ranked=True,
        claim="match",
    )
)
