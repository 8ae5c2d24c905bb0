"""The reader of the `assign` section: one step per list item, `role: {how}`, or `optimal` and
`learn` steps."""

from __future__ import annotations

from typing import Any

from teamplay.util.errors import Place
from teamplay.util.yamlsource import YamlList, YamlMap

from ..ast import Span
from ..strategy import (
    AssignStep,
    ClosestStep,
    Formula,
    LowestStep,
    MatchStep,
    OptimalStep,
    PlayerStep,
    Ref,
    RestStep,
    step_roles,
)
from .fields import ASSIGN_KEYS, ASSIGN_MODES
from .learn import read_learn
from .reader import Reader, is_whole


def read_assign(read: Reader, data: YamlMap) -> list[AssignStep]:
    steps = data["assign"]
    out: list[AssignStep] = []
    if not isinstance(steps, YamlList):
        read.report(
            "TP002",
            "`assign` takes a list of steps such as `- attacker: {closest: ball}`",
            data.value_place("assign"),
        )
        return out
    for index, item in enumerate(steps):
        place = steps.item_place(index)
        if not isinstance(item, YamlMap) or len(item) != 1:
            read.report("TP002", "each assign step is one `role: {how}` pair", place)
            continue
        ((role, how),) = item.items()
        step = read_step(read, str(role), how, item.key_place(role), item.value_place(role))
        if step is not None:
            out.append(step)
    return out


def read_step(read: Reader, role: str, how: Any, place: Place, value_place: Place):
    """One step, `role: {how}` (or `optimal: {...}`, `learn: {...}`)."""
    span = Span.at(place, len(role))
    if role == "optimal":
        return _optimal(read, how, span, value_place)
    if role == "learn":
        return read_learn(read, how, span, value_place)
    return _greedy(read, read.ref(role, place), how, span, value_place)


def edit_assign(read: Reader, data: YamlMap, inherited: tuple[AssignStep, ...]):
    """`assign` as a mapping, in a file that extends another: each inherited step that gives
    the role named is replaced by the step given, or taken out (`role: remove`)."""
    edits = data["assign"]
    assert isinstance(edits, YamlMap)
    steps = list(inherited)
    for role, how in edits.items():
        place = edits.key_place(role)
        found = [i for i, s in enumerate(steps) if role in [r.name for r in step_roles(s)]]
        if not found:
            read.report(
                "TP121",
                f"no inherited assign step gives `{role}`: there is nothing to replace",
                place,
                len(str(role)),
                "write the whole `assign` list instead, or name a role a base file assigns",
            )
            continue
        if how == "remove":
            steps = [s for i, s in enumerate(steps) if i not in found]
            continue
        step = read_step(read, str(role), how, place, edits.value_place(role))
        if step is not None:
            steps[found[0]] = step
            steps = [s for i, s in enumerate(steps) if i not in found[1:]]
    return tuple(steps)


def _greedy(read: Reader, role: Ref, how: Any, span: Span, value_place: Place) -> AssignStep | None:
    """`role: {player|players|closest|lowest|rest: ..., count, below, hysteresis, fallback}`."""
    if not isinstance(how, YamlMap):
        read.report(
            "TP002",
            f"assign step for `{role.name}` needs "
            "{player|players|closest|lowest|match|rest: ...}",
            value_place,
        )
        return None
    read.unknown_keys(how, ASSIGN_KEYS, "unknown field `{}` in assign step", "a step")
    modes = [m for m in ASSIGN_MODES if m in how]
    if len(modes) != 1:
        read.report(
            "TP002",
            f"assign step for `{role.name}` needs exactly one of {', '.join(ASSIGN_MODES)}",
            how.place,
        )
        return None
    mode = modes[0]
    if mode in ("player", "players"):
        raw = how[mode]
        numbers = raw if isinstance(raw, YamlList) else [raw]
        if not all(is_whole(n) for n in numbers):
            read.report(
                "TP113",
                "`player` takes a player number (or `players`, a list)",
                how.value_place(mode),
            )
            return None
        players_span = Span.at(how.value_place(mode))
        step: AssignStep = PlayerStep(role, tuple(numbers), players_span, span)
    elif mode == "rest":
        if how["rest"] is not True:
            read.report("TP002", "write `rest: true`", how.value_place("rest"))
            return None
        step = RestStep(role, span)
    elif mode == "match":
        targets = read.formula(how, "match", "`match`")
        if targets is None:
            return None
        at = read.formula(how, "at", "`at`") if "at" in how else None
        step = MatchStep(role, targets, span, at)
    elif mode == "lowest":
        if not (isinstance(how["lowest"], str) and how["lowest"].isidentifier()):
            read.report(
                "TP002", "`lowest` takes the name of a broadcast let", how.value_place("lowest")
            )
            return None
        cost = read.ref(how["lowest"], how.value_place("lowest"))
        step = LowestStep(role, cost, span)
    else:
        point = read.formula(how, "closest", "`closest`")
        if point is None:
            return None
        step = ClosestStep(role, point, span)
    _options(read, how, mode, step)
    return _with_options(read, how, mode, step)


def _options(read: Reader, how: YamlMap, mode: str, step: AssignStep) -> None:
    """Report the options a step of this kind cannot take."""
    ranked = ("closest", "lowest")
    for key, kinds in (
        ("count", (*ranked, "match")),
        ("below", ranked),
        ("hysteresis", (*ranked, "match")),
        ("fallback", ("lowest",)),
        ("at", ("match",)),
    ):
        if key in how and mode not in kinds:
            read.report(
                "TP002",
                f"`{key}` only applies to {' and '.join(f'`{k}`' for k in kinds)} steps",
                how.key_place(key),
                len(key),
            )


def _with_options(read: Reader, how: YamlMap, mode: str, step: AssignStep) -> AssignStep:
    if not isinstance(step, ClosestStep | LowestStep | MatchStep):
        return step
    count = None
    if "count" in how:
        if is_whole(how["count"]) and how["count"] >= 1:
            count = how["count"]
        else:
            read.report(
                "TP113", "`count` must be a whole number, 1 or more", how.value_place("count")
            )
    below = read.formula(how, "below", "`below`") if "below" in how else None
    hysteresis: Formula | None = None
    if "hysteresis" in how:
        hysteresis = read.formula(how, "hysteresis", "`hysteresis`")
    if isinstance(step, MatchStep):
        return MatchStep(step.role, step.targets, step.span, step.at, count, hysteresis)
    if isinstance(step, ClosestStep):
        return ClosestStep(step.role, step.point, step.span, count, below, hysteresis)
    fallback = read.formula(how, "fallback", "`fallback`") if "fallback" in how else None
    return LowestStep(step.role, step.cost, step.span, count, below, hysteresis, fallback)


def _optimal(read: Reader, how: Any, span: Span, value_place: Place) -> OptimalStep | None:
    """`- optimal: {role: cost_let, ...}`: the roles go to the robots that cost least in all."""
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
