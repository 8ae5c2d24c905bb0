"""The reader of the `assign` section: one step per list item, `role: {how}`, or `optimal` and
`learn` steps."""

from __future__ import annotations

from typing import Any

from teamplay.util.errors import Place
from teamplay.util.yamlsource import YamlList, YamlMap

from ..kinds.base import KINDS, step_keys
from ..kinds.base import modes as step_modes
from ..nodes import Span
from ..strategy import AssignStep, Ref, step_roles
from .reader import Reader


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


def read_step(
    read: Reader, role: str, how: Any, place: Place, value_place: Place
) -> AssignStep | None:
    """One step, `role: {how}` (or a section step: `optimal: {...}`, `learn: {...}`)."""
    span = Span.at(place, len(role))
    for kind in KINDS.values():
        if kind.section == role:
            step: AssignStep | None = kind.read(read, how, span, value_place)
            return step
    return _greedy(read, read.ref(role, place), how, span, value_place)


def edit_assign(
    read: Reader, data: YamlMap, inherited: tuple[AssignStep, ...]
) -> tuple[AssignStep, ...]:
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
    """`role: {player|players|closest|lowest|rest|match: ..., and the kind's options}`."""
    modes = step_modes()
    if not isinstance(how, YamlMap):
        read.report(
            "TP002",
            f"assign step for `{role.name}` needs {{{'|'.join(modes)}: ...}}",
            value_place,
        )
        return None
    read.unknown_keys(how, step_keys(), "unknown field `{}` in assign step", "a step")
    given = [m for m in modes if m in how]
    if len(given) != 1:
        read.report(
            "TP002",
            f"assign step for `{role.name}` needs exactly one of {', '.join(modes)}",
            how.place,
        )
        return None
    kind = next(k for k in KINDS.values() if given[0] in k.modes)
    _options(read, how, kind.name)
    return kind.read(read, role, how, given[0], span)


def _options(read: Reader, how: YamlMap, name: str) -> None:
    """Report the options a step of this kind cannot take."""
    mine = {f.name for f in KINDS[name].fields}
    for key in how:
        if key in mine or key in step_modes() or key not in step_keys():
            continue
        kinds = [k.name for k in KINDS.values() if key in {f.name for f in k.fields}]
        read.report(
            "TP002",
            f"`{key}` only applies to {' and '.join(f'`{k}`' for k in kinds)} steps",
            how.key_place(key),
            len(key),
        )
