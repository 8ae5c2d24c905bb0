"""Load a strategy file: YAML with places, `extends` merged in, formulas parsed, structure checked.

Every problem is collected as a diagnostic rather than raised, so the linter reports them all.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from teamplay.util.errors import Place, SourceError
from teamplay.util.names import did_you_mean
from teamplay.util.yamlsource import YamlList, YamlMap, load_yaml, read_text

from . import ast
from .ast import Span
from .diagnostics import Diagnostic, diagnostic
from .parser import FormulaSyntaxError, Origin, parse_formula

TOP_LEVEL = {
    "team": "the team's name (required)",
    "description": "one paragraph on what the team does",
    "extends": "a strategy file (or list of them) whose sections this file builds on",
    "params": "named constants, each a number or {value, range, unit, doc}",
    "let": "named per-robot formulas, computed every step",
    "broadcast": "lets sent to teammates every step",
    "memory": "seconds a teammate's broadcast is trusted after it stops arriving",
    "behaviours": "named behaviours that roles can `use`",
    "roles": "the roles; each is a behaviour",
    "assign": "the ordered steps that give each robot a role",
}
BEHAVIOUR_KEYS = {
    "doc": "what the behaviour does",
    "move": "a vector: heading along it, speed its length (at most 1)",
    "heading": "an absolute heading in radians (instead of `move`)",
    "speed": "a speed fraction 0..1 (default: |move|, or 1 with `heading`)",
    "kick": "a condition: kick when it holds and the ball is in the kick spot",
    "use": "the name of another behaviour to run",
    "select": "a list of cases {when, ...}; the first whose `when` holds runs",
    "table": "{state: formula, actions: [behaviour, ...]}: the action at index state",
}
ASSIGN_MODES = ("player", "players", "closest", "lowest", "rest")
ASSIGN_KEYS = {*ASSIGN_MODES, "count", "below", "hysteresis", "fallback"}
PARAM_KEYS = {"value", "range", "unit", "doc"}
LEARN_KEYS = {
    "actions": "the roles the learner chooses between (its actions)",
    "state": "the state vector: named formulas, each a number, in order",
    "reward": "{goal_for, goal_against, shaping}: what a decision earns",
    "every": "seconds between decisions (default 0.5); a goal or a return ends one early",
    "learner": "Q(λ) settings: alpha, gamma, lam, epsilon, traces, approximator, coding, "
    "tilings, table_size",
    "model": "the trained model file (.npz) that playing loads, relative to this file",
}
FEATURE_KEYS = {
    "value": "a formula, a number",
    "each": "a robot set: one value per robot, with `it` the robot (player order)",
    "range": "[low, high]: what the tile coder spans (values outside are clamped)",
    "tiles": "how many tiles span the range (default 8)",
}
REWARD_KEYS = {
    "goal_for": "reward when we score (default 1)",
    "goal_against": "reward when they score (default -1)",
    "shaping": "a formula added to the reward at every decision (default none)",
}
UNITS = ("m", "s", "rad")


@dataclass
class Formula:
    text: str
    origin: Origin
    node: ast.Node | None = None

    @property
    def span(self) -> Span:
        return Span(
            self.origin.path,
            self.origin.line,
            self.origin.column,
            self.origin.line,
            self.origin.column + max(1, len(self.text) if self.origin.exact else 1),
        )


@dataclass
class Named:
    name: str
    place: Place

    @property
    def span(self) -> Span:
        return Span.at(self.place, len(self.name))


@dataclass
class ParamDef:
    name: str
    value: float
    place: Place
    range: tuple[float, float] | None = None
    unit: str | None = None
    doc: str = ""


@dataclass
class LetDef:
    name: str
    formula: Formula
    place: Place


@dataclass
class Behaviour:
    name: str
    place: Place
    move: Formula | None = None
    heading: Formula | None = None
    speed: Formula | None = None
    kick: Formula | None = None
    use: Named | None = None
    select: list[tuple[Formula | None, Behaviour]] = field(default_factory=list)
    table_state: Formula | None = None
    table_actions: list[Named] = field(default_factory=list)
    doc: str = ""

    def formulas(self):
        for f in (self.move, self.heading, self.speed, self.kick, self.table_state):
            if f is not None:
                yield f
        for when, case in self.select:
            if when is not None:
                yield when
            yield from case.formulas()


@dataclass
class AssignStep:
    role: Named
    mode: str
    place: Place
    players: list[int] = field(default_factory=list)
    players_place: Place | None = None
    key: Formula | None = None
    lowest: Named | None = None
    count: int | None = None
    below: Formula | None = None
    hysteresis: Formula | None = None
    fallback: Formula | None = None  # `lowest`: decide by sensing when a cost is unheard
    optimal: list[tuple[Named, Named]] = field(default_factory=list)  # (role, cost let)
    learn: LearnDef | None = None


@dataclass
class StateFeature:
    """One entry of a `learn` step's state: a formula, or one per robot of a set (`each`)."""

    name: str
    place: Place
    formula: Formula
    each: Named | None = None
    range: tuple[float, float] | None = None
    tiles: int = 8


@dataclass
class LearnDef:
    """A `learn` assignment step: Q(λ) chooses a role for each robot the earlier steps left."""

    place: Place
    actions: list[Named] = field(default_factory=list)
    state: list[StateFeature] = field(default_factory=list)
    every: float = 0.5
    goal_for: float = 1.0
    goal_against: float = -1.0
    shaping: Formula | None = None
    learner: dict[str, object] = field(default_factory=dict)
    learner_places: dict[str, Place] = field(default_factory=dict)
    model: str | None = None
    model_place: Place | None = None


@dataclass
class Strategy:
    path: str
    team: str = ""
    description: str = ""
    params: dict[str, ParamDef] = field(default_factory=dict)
    lets: dict[str, LetDef] = field(default_factory=dict)
    broadcast: list[Named] = field(default_factory=list)
    memory: float = 0.5
    behaviours: dict[str, Behaviour] = field(default_factory=dict)
    roles: dict[str, Behaviour] = field(default_factory=dict)
    assign: list[AssignStep] = field(default_factory=list)
    sources: dict[str, str] = field(default_factory=dict)
    files: list[str] = field(default_factory=list)
    is_base: bool = False  # a file without `team:`: parts for other files to extend

    def formulas(self):
        for let in self.lets.values():
            yield let.formula
        for b in [*self.behaviours.values(), *self.roles.values()]:
            yield from b.formulas()
        for step in self.assign:
            if step.key is not None:
                yield step.key
            if step.below is not None:
                yield step.below
            if step.learn is not None:
                yield from (f.formula for f in step.learn.state)
                if step.learn.shaping is not None:
                    yield step.learn.shaping


_FLOW_HINT = (
    "inside `{...}` a comma ends the value: quote text or formulas that have commas "
    '(move: "min(a, b)"), or write the mapping as an indented block'
)


def _is_number(value: object) -> bool:
    """A YAML number: an int or a float, not a boolean (to Python, `true` is an int)."""
    return isinstance(value, int | float) and not isinstance(value, bool)


def _is_whole(value: object) -> bool:
    """A YAML whole number, not a boolean."""
    return isinstance(value, int) and not isinstance(value, bool)


def _split_formula(key: object) -> bool:
    """Whether an unknown key looks like the tail of a formula split at a comma by YAML."""
    return isinstance(key, str) and not key.isidentifier()


def _unknown_key_hint(key: object, allowed, kind: str) -> str:
    """What to say about a key that is not one of `allowed`: the likely cause first."""
    if _split_formula(key):
        return _FLOW_HINT
    close = did_you_mean(str(key), allowed)
    if close:
        return close
    return f"{kind} has {', '.join(sorted(allowed))}"


class _Loader:
    def __init__(self) -> None:
        self.diagnostics: list[Diagnostic] = []
        self.sources: dict[str, str] = {}

    def report(self, code: str, message: str, place: Place, length: int = 1, hint=None) -> None:
        self.diagnostics.append(diagnostic(code, message, Span.at(place, length), hint))

    # -------------------------------------------------------------- files and extends

    def read(self, path: Path, chain: tuple[str, ...], at: Place | None) -> YamlMap | None:
        name = str(path)
        key = str(path.resolve())
        if key in chain:
            cycle = " -> ".join([*(Path(c).name for c in chain), path.name])
            self.report("TP003", f"`extends` cycle: {cycle}", at or Place(name))
            return None
        try:
            text = read_text(path)
            self.sources[name] = text
            data = load_yaml(text, name)
        except SourceError as exc:
            if at is not None and exc.message == "no such file":
                self.report(
                    "TP003",
                    f"`extends` names a file that does not exist: {name}",
                    at,
                    len(path.name),
                )
            else:
                self.report("TP001", exc.message, exc.place or Place(name))
            return None
        if data is None:
            self.report("TP001", "empty file: a strategy file needs at least `team:`", Place(name))
            return None
        if not isinstance(data, YamlMap):
            self.report(
                "TP001",
                "a strategy file must be a YAML mapping (`team: ...` and sections)",
                getattr(data, "place", Place(name, 1, 1)),
            )
            return None
        return data

    def load(
        self, path: Path, strategy: Strategy, chain: tuple[str, ...] = (), at: Place | None = None
    ) -> None:
        data = self.read(path, chain, at)
        if data is None:
            return
        strategy.files.append(str(path))
        chain = (*chain, str(path.resolve()))
        extends = data.get("extends")
        if extends is not None:
            bases = extends if isinstance(extends, YamlList) else [extends]
            for index, base in enumerate(bases):
                place = (
                    extends.item_place(index)
                    if isinstance(extends, YamlList)
                    else data.value_place("extends")
                )
                if not isinstance(base, str) or not base or "\x00" in base:
                    self.report("TP002", "`extends` takes a file name or a list of them", place)
                    continue
                self.load(path.parent / base, strategy, chain, place)
        self.merge(data, strategy, is_root=not chain[:-1])

    # -------------------------------------------------------------- sections

    def unknown_keys(self, mapping: YamlMap, allowed, message: str, kind: str) -> None:
        """TP002 for every key of `mapping` not in `allowed`; `message` names the key `{}`."""
        for key in mapping:
            if key not in allowed:
                self.report(
                    "TP002",
                    message.format(key),
                    mapping.key_place(key),
                    len(str(key)),
                    _unknown_key_hint(key, allowed, kind),
                )

    def merge(self, data: YamlMap, s: Strategy, is_root: bool) -> None:
        self.unknown_keys(data, TOP_LEVEL, "unknown section `{}`", "a strategy file")
        if "team" in data:
            if isinstance(data["team"], str) and data["team"].strip():
                s.team = data["team"].strip()
            else:
                self.report("TP002", "`team` must be the team's name", data.value_place("team"))
        elif is_root and not s.team:
            s.is_base = True
        if isinstance(data.get("description"), str):
            s.description = data["description"]
        if "params" in data:
            for name, value, place, vplace in self.entries(data, "params"):
                param = self.param(name, value, place, vplace)
                if param is not None:
                    s.params[name] = param
        if "let" in data:
            for name, _value, place, _ in self.entries(data, "let"):
                formula = self.formula(data["let"], name, f"let `{name}`")
                if formula is not None:
                    s.lets.pop(name, None)  # an override moves to the end: after its inputs
                    s.lets[name] = LetDef(name, formula, place)
        if "broadcast" in data:
            value = data["broadcast"]
            if isinstance(value, YamlList) and all(isinstance(v, str) for v in value):
                s.broadcast = [Named(v, value.item_place(i)) for i, v in enumerate(value)]
            else:
                self.report(
                    "TP002", "`broadcast` takes a list of let names", data.value_place("broadcast")
                )
        if "memory" in data:
            value = data["memory"]
            if _is_number(value) and value >= 0:
                s.memory = float(value)
            else:
                self.report(
                    "TP113",
                    "`memory` must be a number of seconds, 0 or more",
                    data.value_place("memory"),
                )
        for section, target in (("behaviours", s.behaviours), ("roles", s.roles)):
            if section in data:
                for name, value, place, _ in self.entries(data, section):
                    behaviour = self.behaviour(name, value, place, data[section], name)
                    if behaviour is not None:
                        target[name] = behaviour
        if "assign" in data:
            s.assign = self.assign(data)

    def entries(self, data: YamlMap, section: str):
        value = data[section]
        if not isinstance(value, YamlMap):
            self.report(
                "TP002",
                f"`{section}` must be a mapping of names to definitions",
                data.value_place(section),
            )
            return
        for name, item in value.items():
            place = value.key_place(name)
            if not isinstance(name, str) or not name.isidentifier() or name.startswith("__"):
                self.report(
                    "TP002",
                    f"{section} name {name!r} must be a plain name "
                    "(letters, digits, _; not starting with a digit)",
                    place,
                )
                continue
            yield name, item, place, value.value_place(name)

    def formula(self, container, key, what: str) -> Formula | None:
        value = container[key]
        place = (
            container.value_place(key)
            if isinstance(container, YamlMap)
            else container.item_place(key)
        )
        if isinstance(value, bool):
            value = "true" if value else "false"
        elif isinstance(value, int | float):
            value = repr(float(value)) if math.isfinite(value) else "nan"
            origin = Origin(place.path, place.line, place.column, exact=False)
            return self._parse(value, origin)
        if not isinstance(value, str):
            self.report("TP002", f"{what} must be a formula", place)
            return None
        origin_place, exact = container.text_origins.get(key, (place, False))
        origin = Origin(origin_place.path, origin_place.line, origin_place.column, exact)
        return self._parse(value, origin)

    def _parse(self, text: str, origin: Origin) -> Formula:
        formula = Formula(text, origin)
        try:
            formula.node = parse_formula(text, origin)
        except FormulaSyntaxError as exc:
            self.diagnostics.append(diagnostic("TP100", exc.message, exc.span, exc.hint))
        return formula

    def param(self, name, value, place, vplace) -> ParamDef | None:
        if _is_number(value):
            return ParamDef(name, float(value), place)
        if not isinstance(value, YamlMap):
            self.report(
                "TP002", f"param `{name}` must be a number or {{value, range, unit}}", vplace
            )
            return None
        self.unknown_keys(value, PARAM_KEYS, f"unknown field `{{}}` in param `{name}`", "a param")
        number = value.get("value")
        if not _is_number(number):
            self.report("TP002", f"param `{name}` needs a numeric `value`", value.place)
            return None
        param = ParamDef(name, float(number), place, doc=str(value.get("doc", "")))
        if "range" in value:
            bounds = value["range"]
            ok = (
                isinstance(bounds, YamlList)
                and len(bounds) == 2
                and all(_is_number(b) for b in bounds)
            )
            if not ok or bounds[0] > bounds[1]:
                self.report(
                    "TP113",
                    f"param `{name}`: `range` must be [low, high]",
                    value.value_place("range"),
                )
            elif not bounds[0] <= number <= bounds[1]:
                self.report(
                    "TP113",
                    f"param `{name}`: value {number:g} is outside its range "
                    f"[{bounds[0]:g}, {bounds[1]:g}]",
                    value.value_place("value"),
                )
            else:
                param.range = (float(bounds[0]), float(bounds[1]))
        if "unit" in value:
            if value["unit"] in UNITS:
                param.unit = value["unit"]
            else:
                self.report(
                    "TP113",
                    f"param `{name}`: unit must be one of {', '.join(UNITS)}",
                    value.value_place("unit"),
                )
        return param

    def behaviour(self, name, value, place, container, key) -> Behaviour | None:
        b = Behaviour(name, place)
        if isinstance(value, str):  # shorthand: `chase: toward(ball)` is `chase: {move: ...}`
            b.move = self.formula(container, key, f"`{name}`")
            return b
        if not isinstance(value, YamlMap):
            where = (
                container.value_place(key)
                if isinstance(container, YamlMap)
                else container.item_place(key)
            )
            self.report(
                "TP002",
                f"behaviour `{name}` must be a mapping such as {{move: toward(ball)}}",
                where,
            )
            return None
        self.unknown_keys(
            value,
            {*BEHAVIOUR_KEYS, "when"},
            f"unknown field `{{}}` in behaviour `{name}`",
            "a behaviour",
        )
        for k in ("move", "heading", "speed", "kick"):
            if k in value:
                setattr(b, k, self.formula(value, k, f"`{k}` of `{name}`"))
        if isinstance(value.get("doc"), str):
            b.doc = value["doc"]
        kinds = [k for k in ("use", "select", "table") if k in value]
        motor = [k for k in ("move", "heading") if k in value]
        if len(kinds) > 1 or (kinds and motor):
            self.report(
                "TP002",
                f"behaviour `{name}` mixes {', '.join(kinds + motor)}: give one "
                "of move/heading, use, select or table",
                value.place,
            )
        if "move" in value and "heading" in value:
            self.report(
                "TP002",
                f"behaviour `{name}` gives both `move` and `heading`",
                value.key_place("heading"),
            )
        if not kinds and not motor:
            self.report(
                "TP002",
                f"behaviour `{name}` does nothing: give `move`, `heading`, "
                "`use`, `select` or `table`",
                value.place,
            )
        if "use" in value:
            if isinstance(value["use"], str):
                b.use = Named(value["use"], value.value_place("use"))
            else:
                self.report("TP002", "`use` takes a behaviour name", value.value_place("use"))
        if "select" in value:
            cases = value["select"]
            if not isinstance(cases, YamlList) or not cases:
                self.report(
                    "TP002",
                    "`select` takes a list of cases {when: ..., move: ...}",
                    value.value_place("select"),
                )
            else:
                for index, case in enumerate(cases):
                    label = f"{name}[{index}]"
                    if not isinstance(case, YamlMap):
                        self.report(
                            "TP002",
                            "each `select` case is a mapping {when, ...}",
                            cases.item_place(index),
                        )
                        continue
                    when = self.formula(case, "when", "`when`") if "when" in case else None
                    if when is None and index < len(cases) - 1 and "when" not in case:
                        self.report(
                            "TP002", "only the last `select` case may omit `when`", case.place
                        )
                    body = YamlMap({k: v for k, v in case.items() if k != "when"})
                    body.place, body.key_places = case.place, case.key_places
                    body.value_places, body.text_origins = case.value_places, case.text_origins
                    inner = self.behaviour(label, body, case.place, cases, index)
                    if inner is not None:
                        b.select.append((when, inner))
        if "table" in value:
            table = value["table"]
            if not isinstance(table, YamlMap) or "state" not in table or "actions" not in table:
                self.report(
                    "TP002",
                    "`table` takes {state: formula, actions: [name, ...]}",
                    value.value_place("table"),
                )
            else:
                b.table_state = self.formula(table, "state", "`state`")
                actions = table["actions"]
                if (
                    isinstance(actions, YamlList)
                    and actions
                    and all(isinstance(a, str) for a in actions)
                ):
                    b.table_actions = [
                        Named(a, actions.item_place(i)) for i, a in enumerate(actions)
                    ]
                else:
                    self.report(
                        "TP002",
                        "`actions` takes a list of behaviour names",
                        table.value_place("actions"),
                    )
        return b

    def assign(self, data: YamlMap) -> list[AssignStep]:
        steps = data["assign"]
        out: list[AssignStep] = []
        if not isinstance(steps, YamlList):
            self.report(
                "TP002",
                "`assign` takes a list of steps such as `- attacker: {closest: ball}`",
                data.value_place("assign"),
            )
            return out
        for index, item in enumerate(steps):
            place = steps.item_place(index)
            if not isinstance(item, YamlMap) or len(item) != 1:
                self.report("TP002", "each assign step is one `role: {how}` pair", place)
                continue
            ((role, how),) = item.items()
            role_named = Named(str(role), item.key_place(role))
            if role in ("optimal", "learn"):
                read = self.optimal if role == "optimal" else self.learn
                step = read(how, role_named, place, item.value_place(role))
                if step is not None:
                    out.append(step)
                continue
            if not isinstance(how, YamlMap):
                self.report(
                    "TP002",
                    f"assign step for `{role}` needs {{player|players|closest|lowest|rest: ...}}",
                    item.value_place(role),
                )
                continue
            self.unknown_keys(how, ASSIGN_KEYS, "unknown field `{}` in assign step", "a step")
            modes = [m for m in ASSIGN_MODES if m in how]
            if len(modes) != 1:
                self.report(
                    "TP002",
                    f"assign step for `{role}` needs exactly one of {', '.join(ASSIGN_MODES)}",
                    how.place,
                )
                continue
            mode = modes[0]
            step = AssignStep(role_named, "player" if mode == "players" else mode, place)
            if mode in ("player", "players"):
                raw = how[mode]
                numbers = raw if isinstance(raw, YamlList) else [raw]
                if not all(_is_whole(n) for n in numbers):
                    self.report(
                        "TP113",
                        "`player` takes a player number (or `players`, a list)",
                        how.value_place(mode),
                    )
                    continue
                step.players = list(numbers)
                step.players_place = how.value_place(mode)
            elif mode == "closest":
                step.key = self.formula(how, "closest", "`closest`")
            elif mode == "lowest":
                if isinstance(how["lowest"], str) and how["lowest"].isidentifier():
                    step.lowest = Named(how["lowest"], how.value_place("lowest"))
                else:
                    self.report(
                        "TP002",
                        "`lowest` takes the name of a broadcast let",
                        how.value_place("lowest"),
                    )
                    continue
            elif how["rest"] is not True:
                self.report("TP002", "write `rest: true`", how.value_place("rest"))
                continue
            if "count" in how:
                count = how["count"]
                if not _is_whole(count) or count < 1:
                    self.report(
                        "TP113",
                        "`count` must be a whole number, 1 or more",
                        how.value_place("count"),
                    )
                else:
                    step.count = count
            if "below" in how:
                step.below = self.formula(how, "below", "`below`")
            if "hysteresis" in how:
                if mode not in ("closest", "lowest"):
                    self.report(
                        "TP002",
                        "`hysteresis` only applies to `closest` and `lowest` steps",
                        how.key_place("hysteresis"),
                        len("hysteresis"),
                    )
                else:
                    step.hysteresis = self.formula(how, "hysteresis", "`hysteresis`")
            if "fallback" in how:
                if mode != "lowest":
                    self.report(
                        "TP002",
                        "`fallback` only applies to `lowest` steps",
                        how.key_place("fallback"),
                        len("fallback"),
                    )
                else:
                    step.fallback = self.formula(how, "fallback", "`fallback`")
            out.append(step)
        return out

    def optimal(self, how, role_named: Named, place: Place, value_place: Place):
        """`- optimal: {role: cost_let, ...}`: the roles go to the robots that cost least in all."""
        if not isinstance(how, YamlMap) or not how:
            self.report(
                "TP002",
                "`optimal` takes a mapping of roles to broadcast cost lets, e.g. "
                "{attacker: c_score, defender: c_defend}",
                value_place,
            )
            return None
        step = AssignStep(role_named, "optimal", place)
        for role, cost in how.items():
            if not isinstance(cost, str) or not cost.isidentifier():
                self.report(
                    "TP002",
                    f"the cost of `{role}` must be the name of a broadcast let",
                    how.value_place(role),
                )
                continue
            step.optimal.append(
                (Named(str(role), how.key_place(role)), Named(cost, how.value_place(role)))
            )
        return step

    def learn(self, how, role_named: Named, place: Place, value_place: Place):
        """`- learn: {actions, state, reward, every, learner, model}`: Q(λ) picks the roles."""
        if not isinstance(how, YamlMap):
            self.report(
                "TP002",
                "`learn` takes a mapping: {actions: [roles], state: {...}, learner: {...}}",
                value_place,
            )
            return None
        self.unknown_keys(how, LEARN_KEYS, "unknown field `{}` in a learn step", "a learn step")
        learn = LearnDef(place)
        step = AssignStep(role_named, "learn", place, learn=learn)
        actions = how.get("actions")
        if isinstance(actions, YamlList) and all(isinstance(a, str) for a in actions):
            learn.actions = [Named(a, actions.item_place(i)) for i, a in enumerate(actions)]
        else:
            where = how.value_place("actions") if "actions" in how else how.place
            self.report("TP002", "`learn` needs `actions`: a list of role names", where)
        state = how.get("state")
        if isinstance(state, YamlMap) and state:
            for name, item, fplace, _ in self.entries(how, "state"):
                feature = self.feature(state, name, item, fplace)
                if feature is not None:
                    learn.state.append(feature)
        else:
            where = how.value_place("state") if "state" in how else how.place
            self.report(
                "TP002", "`learn` needs `state`: a mapping of names to number formulas", where
            )
        if "every" in how:
            every = how["every"]
            if _is_number(every) and every > 0:
                learn.every = float(every)
            else:
                self.report(
                    "TP113",
                    "`every` must be a number of seconds, more than 0",
                    how.value_place("every"),
                )
        if "reward" in how:
            reward = how["reward"]
            if isinstance(reward, YamlMap):
                self.unknown_keys(reward, REWARD_KEYS, "unknown field `{}` in `reward`", "reward")
                for key in ("goal_for", "goal_against"):
                    if key in reward:
                        value = reward[key]
                        if _is_number(value):
                            setattr(learn, key, float(value))
                        else:
                            self.report(
                                "TP002", f"`{key}` must be a number", reward.value_place(key)
                            )
                if "shaping" in reward:
                    learn.shaping = self.formula(reward, "shaping", "`shaping`")
            else:
                self.report(
                    "TP002",
                    "`reward` takes {goal_for: 1, goal_against: -1, shaping: formula}",
                    how.value_place("reward"),
                )
        if "learner" in how:
            settings = how["learner"]
            if isinstance(settings, YamlMap):
                for key, value in settings.items():
                    learn.learner[str(key)] = value
                    learn.learner_places[str(key)] = settings.key_place(key)
            else:
                self.report(
                    "TP002",
                    "`learner` takes a mapping of settings such as {alpha: 0.1, lam: 0.8}",
                    how.value_place("learner"),
                )
        if "model" in how:
            if isinstance(how["model"], str) and how["model"].strip():
                learn.model = how["model"]
                learn.model_place = how.value_place("model")
            else:
                self.report(
                    "TP002", "`model` takes the path of a .npz model file", how.value_place("model")
                )
        return step

    def feature(self, state: YamlMap, name: str, item, place: Place) -> StateFeature | None:
        if not isinstance(item, YamlMap):
            formula = self.formula(state, name, f"state `{name}`")
            return None if formula is None else StateFeature(name, place, formula)
        self.unknown_keys(item, FEATURE_KEYS, "unknown field `{}` in a state entry", "an entry")
        if "value" not in item:
            self.report("TP002", f"state `{name}` needs a `value` formula", item.place)
            return None
        formula = self.formula(item, "value", f"state `{name}`")
        if formula is None:
            return None
        feature = StateFeature(name, place, formula)
        if "each" in item:
            if isinstance(item["each"], str) and item["each"].isidentifier():
                feature.each = Named(item["each"], item.value_place("each"))
            else:
                self.report(
                    "TP002",
                    "`each` takes a robot set such as `opponents`",
                    item.value_place("each"),
                )
        if "range" in item:
            low_high = item["range"]
            if (
                isinstance(low_high, YamlList)
                and len(low_high) == 2
                and all(_is_number(v) for v in low_high)
                and math.isfinite(low_high[0])
                and math.isfinite(low_high[1])
                and low_high[0] < low_high[1]
            ):
                feature.range = (float(low_high[0]), float(low_high[1]))
            else:
                self.report(
                    "TP113",
                    "`range` takes [low, high] with low < high",
                    item.value_place("range"),
                )
        if "tiles" in item:
            tiles = item["tiles"]
            if _is_whole(tiles) and 1 <= tiles <= 1000:
                feature.tiles = tiles
            else:
                self.report(
                    "TP113", "`tiles` must be a whole number, 1 to 1000", item.value_place("tiles")
                )
        return feature


def load_strategy(path: str | Path) -> tuple[Strategy, list[Diagnostic]]:
    """Read a strategy file and its bases; return the model and the diagnostics found so far."""
    path = Path(path)
    loader = _Loader()
    strategy = Strategy(path=str(path))
    loader.load(path, strategy)
    strategy.sources = loader.sources
    return strategy, loader.diagnostics
