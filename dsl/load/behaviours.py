"""The reader of behaviours and roles: a formula (shorthand for `move`), or a mapping of
move/heading, use, select or table, with speed, kick and doc."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from teamplay.util.errors import Place
from teamplay.util.yamlsource import YamlList, YamlMap

from .. import nodes
from ..nodes import Span
from ..strategy import Action, Behaviour, Case, Formula, Idle, Move, Ref, Select, Steer, Table, Use
from .fields import BEHAVIOUR_KEYS
from .reader import Reader, place_in


def read_behaviours(read: Reader, data: YamlMap, section: str) -> dict[str, Behaviour]:
    """A section of behaviours (or of roles); a behaviour may take parameters, `hold(zone)`,
    that each `use` gives (`use: hold(north_zone)`); a role may not."""
    out = {}
    container = data[section]
    for name, params, key, value, place, _ in read.signed_entries(
        data, section, section != "roles"
    ):
        behaviour = read_behaviour(read, name, value, place, container, key)
        if behaviour is not None:
            if params:
                behaviour = replace(behaviour, params=params)
            out[name] = behaviour
    return out


def read_behaviour(
    read: Reader, name: str, value: Any, place: Place, container: YamlMap | YamlList, key: Any
) -> Behaviour | None:
    span = Span.at(place, len(str(name)))
    if isinstance(value, str):  # shorthand: `chase: toward(ball)` is `chase: {move: ...}`
        vector = read.formula(container, key, f"`{name}`")
        return Behaviour(name, span, Move(vector) if vector is not None else Idle())
    if not isinstance(value, YamlMap):
        read.report(
            "TP002",
            f"behaviour `{name}` must be a mapping such as {{move: toward(ball)}}",
            place_in(container, key),
        )
        return None
    read.unknown_keys(
        value,
        {*BEHAVIOUR_KEYS, "when"},
        f"unknown field `{{}}` in behaviour `{name}`",
        "a behaviour",
    )
    formulas: dict[str, Formula | None] = {
        k: read.formula(value, k, f"`{k}` of `{name}`")
        for k in ("move", "heading", "speed", "kick")
        if k in value
    }
    kinds = [k for k in ("use", "select", "table") if k in value]
    motor = [k for k in ("move", "heading") if k in value]
    if len(kinds) > 1 or (kinds and motor):
        read.report(
            "TP002",
            f"behaviour `{name}` mixes {', '.join(kinds + motor)}: give one "
            "of move/heading, use, select or table",
            value.place,
        )
    if "move" in value and "heading" in value:
        read.report(
            "TP002",
            f"behaviour `{name}` gives both `move` and `heading`",
            value.key_place("heading"),
        )
    if not kinds and not motor:
        read.report(
            "TP002",
            f"behaviour `{name}` does nothing: give `move`, `heading`, `use`, `select` or `table`",
            value.place,
        )
    actions: list[Action | None] = [_use(read, value), _select(read, name, value)]
    actions.append(_table(read, value))
    vector, heading = formulas.get("move"), formulas.get("heading")
    actions += [Move(vector) if vector else None, Steer(heading) if heading else None]
    action: Action = next((a for a in actions if a is not None), Idle())
    doc = value["doc"] if isinstance(value.get("doc"), str) else ""
    return Behaviour(name, span, action, formulas.get("speed"), formulas.get("kick"), doc)


def _use(read: Reader, value: YamlMap) -> Use | None:
    if "use" not in value:
        return None
    if isinstance(value["use"], str):
        return _used(read, value, "use")
    read.report(
        "TP002",
        "`use` takes a behaviour name, or a call such as hold(zone)",
        value.value_place("use"),
    )
    return None


def _used(read: Reader, container: YamlMap | YamlList, key: Any) -> Use | None:
    """`name` or `name(arguments)`: the behaviour to run and its arguments."""
    text = container[key]
    place = place_in(container, key)
    if text.isidentifier():
        return Use(read.ref(text, place))
    formula = read.formula(container, key, "`use`")
    if formula is None or isinstance(formula.node, nodes.Invalid):
        return None
    node = formula.node
    if isinstance(node, nodes.Name):
        return Use(Ref(node.name, node.span))
    if isinstance(node, nodes.Call) and not node.keywords:
        args = tuple(Formula(nodes.unparse(a), a, a.span) for a in node.args)
        return Use(Ref(node.function, node.function_span), args)
    read.report(
        "TP002",
        "`use` takes a behaviour name, or a call such as hold(zone) with positional arguments",
        place,
    )
    return None


def _select(read: Reader, name: str, value: YamlMap) -> Select | None:
    if "select" not in value:
        return None
    cases = value["select"]
    if not isinstance(cases, YamlList) or not cases:
        read.report(
            "TP002",
            "`select` takes a list of cases {when: ..., move: ...}",
            value.value_place("select"),
        )
        return None
    out = []
    for index, case in enumerate(cases):
        if not isinstance(case, YamlMap):
            read.report(
                "TP002", "each `select` case is a mapping {when, ...}", cases.item_place(index)
            )
            continue
        when = read.formula(case, "when", "`when`") if "when" in case else None
        if "when" not in case and index < len(cases) - 1:
            read.report("TP002", "only the last `select` case may omit `when`", case.place)
        body = YamlMap({k: v for k, v in case.items() if k != "when"})
        body.place, body.key_places = case.place, case.key_places
        body.value_places, body.text_origins = case.value_places, case.text_origins
        inner = read_behaviour(read, f"{name}[{index}]", body, case.place, cases, index)
        if inner is not None:
            out.append(Case(when, inner))
    return Select(tuple(out))


def _table(read: Reader, value: YamlMap) -> Table | None:
    if "table" not in value:
        return None
    table = value["table"]
    if not isinstance(table, YamlMap) or "state" not in table or "actions" not in table:
        read.report(
            "TP002",
            "`table` takes {state: formula, actions: [name, ...]}",
            value.value_place("table"),
        )
        return None
    state = read.formula(table, "state", "`state`")
    actions = table["actions"]
    if not (isinstance(actions, YamlList) and actions and all(isinstance(a, str) for a in actions)):
        read.report(
            "TP002", "`actions` takes a list of behaviour names", table.value_place("actions")
        )
        return None
    used = [_used(read, actions, i) for i in range(len(actions))]
    if state is None or any(u is None for u in used):
        return None
    return Table(state, tuple(u for u in used if u is not None))
