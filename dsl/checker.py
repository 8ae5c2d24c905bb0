"""The checker: names, types, units, cycles, roles and broadcasts. Its diagnostics are the linter's.

It also records the type of every expression node and the order in which lets are computed; the
compiler uses both, so a file that checks clean compiles.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from teamplay.learn.qlambda import Settings
from teamplay.util.names import did_you_mean

from . import ast
from .ast import Span
from .diagnostics import ERROR, Diagnostic, diagnostic
from .loader import Behaviour, Formula, Strategy
from .vocabulary import (
    BOOLEAN,
    FUNCTIONS,
    KEYWORDS,
    NUMBER,
    ROBOT,
    ROBOTS,
    VALUES,
    VECTOR,
)

ANY = "error"  # the type of an expression that already has a diagnostic: no cascades
WEIGHTED = "?"  # the unit of a param with no declared unit, and of anything it multiplies


def _real(unit) -> bool:
    return unit is not None and unit != WEIGHTED


def _product(ua, ub):
    """The unit of a product: a plain number keeps the other's unit; anything else is unknown."""
    if ua is None:
        return ub
    if ub is None:
        return ua
    return WEIGHTED


DEFAULT_TEAM_SIZE = 5


@dataclass
class Checked:
    """What the compiler needs: the strategy, node types, robot-set kinds and the let order."""

    strategy: Strategy
    diagnostics: list[Diagnostic]
    types: dict[int, str] = field(default_factory=dict)
    sets: dict[int, str] = field(default_factory=dict)  # id(node) -> "teammates" | "opponents"
    let_order: list[str] = field(default_factory=list)
    let_types: dict[str, str] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return not any(d.severity == ERROR for d in self.diagnostics)


@dataclass
class _Env:
    it: str | None = None  # the robot set `it` ranges over, inside an aggregate


def _vectorish(t: str) -> bool:
    return t in (VECTOR, ROBOT)


class _Checker:
    def __init__(self, strategy: Strategy, team_size: int):
        self.s = strategy
        self.team_size = team_size
        self.out: list[Diagnostic] = []
        self.checked = Checked(strategy, self.out)
        self.used: set[str] = set()
        self.let_types: dict[str, tuple[str, str | None]] = {}
        self.broadcast = {b.name for b in strategy.broadcast}

    def report(self, code, message, span: Span, hint=None):
        self.out.append(diagnostic(code, message, span, hint))

    # ------------------------------------------------------------------ the whole file

    def run(self) -> Checked:
        s = self.s
        for name, param in s.params.items():
            self._shadow(name, param.place, "param")
        for name, let in s.lets.items():
            self._shadow(name, let.place, "let")
            if name in s.params:
                self.report(
                    "TP002", f"`{name}` is both a param and a let", Span.at(let.place, len(name))
                )
        self._lets()
        for b in s.behaviours.values():
            self._behaviour(b)
        for b in s.roles.values():
            self._behaviour(b)
        self._uses()
        self._broadcasts()
        if s.is_base:
            self.out.sort(key=Diagnostic.sort_key)
            return self.checked  # a base file is a fragment: whole-team checks wait for a team
        self._assign()
        # unused: only what this file itself defines; a base's spare parts are not its fault
        for name, param in s.params.items():
            if name not in self.used and param.place.path == s.path:
                self.report(
                    "TP111", f"param `{name}` is never used", Span.at(param.place, len(name))
                )
        for name, let in s.lets.items():
            if name not in self.used and let.place.path == s.path:
                self.report("TP112", f"let `{name}` is never used", Span.at(let.place, len(name)))
        self.out.sort(key=Diagnostic.sort_key)
        return self.checked

    def _shadow(self, name, place, what):
        if name in VALUES or name in FUNCTIONS or name in KEYWORDS:
            kind = "keyword" if name in KEYWORDS else "built-in"
            code = "TP002" if name in KEYWORDS else "TP114"
            self.report(
                code,
                f"{what} `{name}` hides the {kind} `{name}`",
                Span.at(place, len(name)),
                "choose another name",
            )

    def _lets(self):
        lets = self.s.lets
        deps: dict[str, list[str]] = {}
        for name, let in lets.items():
            node = let.formula.node
            deps[name] = (
                [n.name for n in ast.walk(node) if isinstance(n, ast.Name) and n.name in lets]
                if node is not None
                else []
            )
        order: list[str] = []
        state: dict[str, int] = {}  # 1 visiting, 2 done

        def visit(name, path):
            if state.get(name) == 2:
                return
            if state.get(name) == 1:
                cycle = path[path.index(name) :] + [name]
                let = lets[cycle[0]]
                self.report(
                    "TP107",
                    "lets depend on each other in a cycle: " + " -> ".join(cycle),
                    Span.at(let.place, len(cycle[0])),
                )
                for member in cycle:
                    self.let_types[member] = (ANY, None)
                    self.used.update(deps[member])
                return
            state[name] = 1
            for dep in deps[name]:
                visit(dep, [*path, name])
            state[name] = 2
            order.append(name)

        for name in lets:
            visit(name, [])
        for name in order:
            if name in self.let_types:  # in a cycle
                continue
            self.let_types[name] = self.formula(lets[name].formula, None)
        self.checked.let_order = order
        self.checked.let_types = {n: t for n, (t, _) in self.let_types.items()}

    def formula(
        self, f: Formula | None, want: str | None, what: str = ""
    ) -> tuple[str, str | None]:
        if f is None or f.node is None:
            return ANY, None
        t, unit = self.expr(f.node, _Env())
        if want is not None and t != ANY and not (want == VECTOR and _vectorish(t)) and t != want:
            self.report("TP105", f"{what} must be a {want}, but this is a {t}", f.node.span)
        return t, unit

    def _behaviour(self, b: Behaviour):
        self.formula(b.move, VECTOR, "`move`")
        if b.heading is not None:
            _, unit = self.formula(b.heading, NUMBER, "`heading`")
            if _real(unit) and unit != "rad":
                self.report(
                    "TP106",
                    f"`heading` is an angle (rad) but this is in {unit}",
                    b.heading.node.span,
                )
        self.formula(b.speed, NUMBER, "`speed`")
        self.formula(b.kick, BOOLEAN, "`kick`")
        self.formula(b.table_state, NUMBER, "`state`")
        for when, case in b.select:
            self.formula(when, BOOLEAN, "`when`")
            self._behaviour(case)

    def _uses(self):
        known = {**self.s.behaviours, **self.s.roles}

        def refs(b: Behaviour):
            if b.use is not None:
                yield b.use
            yield from b.table_actions
            for _, case in b.select:
                yield from refs(case)

        for b in known.values():
            for ref in refs(b):
                if ref.name not in known:
                    self.report(
                        "TP108",
                        f"no behaviour or role named `{ref.name}`",
                        ref.span,
                        _did_you_mean(ref.name, known),
                    )
        # `use` chains must end
        for start in known:
            seen, current = [start], known[start]
            while current.use is not None and current.use.name in known:
                if current.use.name in seen:
                    self.report(
                        "TP108",
                        "`use` loops back: " + " -> ".join([*seen, current.use.name]),
                        current.use.span,
                    )
                    break
                seen.append(current.use.name)
                current = known[current.use.name]

    def _assign(self):
        s = self.s
        if not s.roles:
            self.report(
                "TP002", "no `roles`: a team needs at least one role", Span(s.path, 1, 1, 1, 2)
            )
        if not s.assign:
            self.report(
                "TP002",
                "no `assign` steps: say which robot takes which role, e.g. `- chase: {rest: true}`",
                Span(s.path, 1, 1, 1, 2),
            )
        assigned = set()
        for index, step in enumerate(s.assign):
            if step.mode == "learn":
                self._learn(step, index == len(s.assign) - 1)
                assigned.update(a.name for a in step.learn.actions)
                continue
            if step.mode == "optimal":
                for role, cost in step.optimal:
                    self._role(role)
                    assigned.add(role.name)
                    self._broadcast_let(cost, "optimal")
                continue
            self._role(step.role)
            assigned.add(step.role.name)
            for number in step.players:
                if not 0 <= number < self.team_size:
                    self.report(
                        "TP113",
                        f"player {number} does not exist: players are 0 to {self.team_size - 1}",
                        Span.at(step.players_place, len(str(number))),
                    )
            if step.key is not None:
                self.formula(step.key, VECTOR, "`closest`")
            if step.lowest is not None:
                self._broadcast_let(step.lowest, "lowest")
            if step.below is not None:
                self.formula(step.below, NUMBER, "`below`")
            if step.hysteresis is not None:
                self.formula(step.hysteresis, NUMBER, "`hysteresis`")
            if step.fallback is not None:
                self.formula(step.fallback, VECTOR, "`fallback`")
        for name, role in s.roles.items():
            if name not in assigned:
                self.report(
                    "TP109", f"role `{name}` is never assigned", Span.at(role.place, len(name))
                )

    def _learn(self, step, last: bool) -> None:
        """A `learn` step: the last step, roles as actions, number features, valid settings."""
        learn = step.learn
        span = Span.at(step.role.place, len("learn"))
        if not last:
            self.report(
                "TP116",
                "`learn` must be the last assign step: it takes every robot the steps before "
                "it leave",
                span,
            )
        for action in learn.actions:
            self._role(action)
        if 0 < len(learn.actions) < 2:
            self.report(
                "TP116",
                "`learn` needs at least two actions to choose between",
                learn.actions[0].span,
            )
        names = [a.name for a in learn.actions]
        for i, action in enumerate(learn.actions):
            if action.name in names[:i]:
                self.report("TP116", f"action `{action.name}` is listed twice", action.span)
        settings = Settings()
        known = set(Settings.__dataclass_fields__)
        values: dict[str, object] = {}
        for key, value in learn.learner.items():
            where = Span.at(learn.learner_places[key], len(key))
            if key not in known:
                self.report(
                    "TP002",
                    f"unknown learner setting `{key}`",
                    where,
                    _did_you_mean(key, sorted(known)) or f"settings: {', '.join(sorted(known))}",
                )
                continue
            expected = type(getattr(settings, key))
            if expected is float and isinstance(value, int) and not isinstance(value, bool):
                value = float(value)
            if not isinstance(value, expected) or isinstance(value, bool):
                kind = {float: "a number", int: "a whole number", str: "a word"}[expected]
                self.report("TP113", f"learner setting `{key}` must be {kind}", where)
                continue
            values[key] = value
            try:
                Settings(**{key: value})
            except ValueError as exc:
                self.report("TP113", f"learner setting {exc}", where)
                values.pop(key)
        cmac = values.get("approximator", settings.approximator) == "cmac"
        for feature in learn.state:
            env = _Env()
            if feature.each is not None:
                value = VALUES.get(feature.each.name)
                if value is None or value.type != ROBOTS:
                    self.report(
                        "TP105",
                        f"`each` takes a robot set, and `{feature.each.name}` is not one",
                        feature.each.span,
                        _did_you_mean(
                            feature.each.name, [n for n, v in VALUES.items() if v.type == ROBOTS]
                        ),
                    )
                    continue
                env = _Env(it=feature.each.name)
            if feature.formula.node is not None:
                t, _ = self.expr(feature.formula.node, env)
                if t not in (NUMBER, BOOLEAN, ANY):
                    self.report(
                        "TP105",
                        f"state `{feature.name}` must be a number, but this is a {t}",
                        feature.formula.node.span,
                    )
            if cmac and feature.range is None:
                self.report(
                    "TP116",
                    f"state `{feature.name}` needs a `range: [low, high]` for the tile coder",
                    Span.at(feature.place, len(feature.name)),
                    "or use `approximator: tabular` in `learner`",
                )
        self.formula(learn.shaping, NUMBER, "`shaping`")
        if learn.model is not None and learn.model_place is not None:
            path = Path(step.place.path).parent / learn.model
            if not path.is_file():
                self.report(
                    "TP117",
                    f"no trained model at `{learn.model}` yet: matches cannot play this team",
                    Span.at(learn.model_place, len(learn.model)),
                    f"train one: teamplay train {self.s.path} --against TEAM --out {path}",
                )

    def _role(self, ref) -> None:
        """TP108 when an assignment step names a role that is not defined."""
        if ref.name not in self.s.roles:
            self.report(
                "TP108",
                f"no role named `{ref.name}`",
                ref.span,
                _did_you_mean(ref.name, self.s.roles),
            )

    def _broadcast_let(self, ref, step: str) -> None:
        """A let that an assignment step compares across teammates: it must be broadcast."""
        name = ref.name
        if name not in self.s.lets:
            self.report(
                "TP101",
                f"`{step}` names `{name}`, which is not a let",
                ref.span,
                _did_you_mean(name, self.s.lets),
            )
            return
        self.used.add(name)
        if name not in self.broadcast:
            self.report(
                "TP110",
                f"`{step}: {name}` compares teammates' values, so `{name}` must be broadcast",
                ref.span,
                f"add `{name}` to `broadcast`",
            )

    def _broadcasts(self):
        for b in self.s.broadcast:
            if b.name not in self.s.lets:
                self.report(
                    "TP110",
                    f"`broadcast` names `{b.name}`, which is not a let",
                    b.span,
                    _did_you_mean(b.name, self.s.lets),
                )
                continue
            self.used.add(b.name)
            t = self.let_types.get(b.name, (ANY, None))[0]
            if t not in (NUMBER, BOOLEAN, ANY):
                self.report(
                    "TP105",
                    f"only numbers and booleans can be broadcast; `{b.name}` is a {t}",
                    b.span,
                )

    # ------------------------------------------------------------------ expressions

    def expr(self, node: ast.Node, env: _Env) -> tuple[str, str | None]:
        t, unit = self._expr(node, env)
        self.checked.types[id(node)] = t
        return t, unit

    def _expr(self, node, env):
        if isinstance(node, ast.Number):
            return NUMBER, None
        if isinstance(node, ast.Boolean):
            return BOOLEAN, None
        if isinstance(node, ast.Name):
            return self._name(node, env)
        if isinstance(node, ast.Attribute):
            return self._attribute(node, env)
        if isinstance(node, ast.Vector):
            tx, ux = self.expr(node.x, env)
            ty, uy = self.expr(node.y, env)
            for part, t in ((node.x, tx), (node.y, ty)):
                if t not in (NUMBER, ANY):
                    self.report("TP105", f"a vector's parts must be numbers, not a {t}", part.span)
                    return ANY, None
            return VECTOR, ux if ux == uy else (ux or uy)
        if isinstance(node, ast.Unary):
            t, unit = self.expr(node.operand, env)
            if t == ANY:
                return ANY, None
            if node.op == "not":
                if t != BOOLEAN:
                    self.report("TP105", f"`not` needs a boolean, not a {t}", node.operand.span)
                    return ANY, None
                return BOOLEAN, None
            if t not in (NUMBER, VECTOR, ROBOT):
                self.report("TP105", f"cannot negate a {t}", node.operand.span)
                return ANY, None
            return (VECTOR if t == ROBOT else t), unit
        if isinstance(node, ast.Binary):
            return self._binary(node, env)
        if isinstance(node, ast.IfElse):
            tc, _ = self.expr(node.condition, env)
            if tc not in (BOOLEAN, ANY):
                self.report(
                    "TP105",
                    f"the condition after `if` must be a boolean, not a {tc}",
                    node.condition.span,
                )
            ta, ua = self.expr(node.then, env)
            tb, ub = self.expr(node.otherwise, env)
            ta = VECTOR if ta == ROBOT else ta
            tb = VECTOR if tb == ROBOT else tb
            if ANY in (ta, tb):
                return ANY, None
            if ta != tb:
                self.report(
                    "TP105", f"`then` gives a {ta} but `else` gives a {tb}", node.otherwise.span
                )
                return ANY, None
            if _real(ua) and _real(ub) and ua != ub:
                self.report("TP106", f"`then` is in {ua} but `else` is in {ub}", node.span)
            return ta, ua if ua == ub else WEIGHTED
        if isinstance(node, ast.Call):
            return self._call(node, env)
        raise TypeError(node)  # pragma: no cover

    def _name(self, node: ast.Name, env: _Env):
        name = node.name
        if name == "it":
            if env.it is None:
                self.report(
                    "TP115",
                    "`it` is only defined inside the per-robot argument of "
                    "an aggregate, e.g. count(opponents, dist(it) < 0.5)",
                    node.span,
                )
                return ANY, None
            return ROBOT, "m"
        if name in self.s.params:
            self.used.add(name)
            return NUMBER, self.s.params[name].unit or WEIGHTED
        if name in self.s.lets:
            self.used.add(name)
            return self.let_types.get(name, (ANY, None))
        if name in VALUES:
            value = VALUES[name]
            if value.type == ROBOTS:
                self.checked.sets[id(node)] = name
            return value.type, value.unit
        if name in FUNCTIONS:
            self.report("TP101", f"`{name}` is a function: call it, as in {name}(...)", node.span)
            return ANY, None
        pool = [*self.s.params, *self.s.lets, *VALUES] + (["it"] if env.it else [])
        self.report("TP101", f"unknown name `{name}`", node.span, _did_you_mean(name, pool))
        return ANY, None

    def _attribute(self, node: ast.Attribute, env: _Env):
        t, unit = self.expr(node.target, env)
        if t == ANY:
            return ANY, None
        if _vectorish(t) and node.name in ("x", "y"):
            return NUMBER, unit
        if t == ROBOT and node.name == "player":
            return NUMBER, None
        if t == ROBOT:
            if env.it == "unknown":
                return ANY, None
            if env.it in ("opponents", "others"):
                self.report(
                    "TP105",
                    f"only teammates broadcast: `.{node.name}` is not known of {env.it}",
                    node.span,
                )
                return ANY, None
            if node.name in self.s.lets:
                self.used.add(node.name)
                if node.name not in self.broadcast:
                    self.report(
                        "TP110",
                        f"`{node.name}` is not broadcast, so teammates' values are unknown",
                        node.span,
                        f"add `{node.name}` to `broadcast`",
                    )
                    return ANY, None
                return self.let_types.get(node.name, (NUMBER, None))
            self.report(
                "TP101",
                f"a robot has no `{node.name}`",
                node.span,
                _did_you_mean(
                    node.name, ["x", "y", "player", *(self.broadcast & set(self.s.lets))]
                ),
            )
            return ANY, None
        self.report(
            "TP105",
            f"a {t} has no `.{node.name}`",
            node.span,
            "vectors have .x and .y" if t == NUMBER else None,
        )
        return ANY, None

    def _binary(self, node: ast.Binary, env: _Env):
        op = node.op
        ta, ua = self.expr(node.left, env)
        tb, ub = self.expr(node.right, env)
        if ANY in (ta, tb):
            return ANY, None
        ta = VECTOR if ta == ROBOT else ta
        tb = VECTOR if tb == ROBOT else tb

        def bad(message):
            self.report("TP105", message, node.span)
            return ANY, None

        def units_match(result):
            if WEIGHTED in (ua, ub):
                return result, WEIGHTED
            if _real(ua) and _real(ub) and ua != ub:
                self.report(
                    "TP106",
                    f"`{op}` of {ua} and {ub}",
                    node.span,
                    "weight one side to make the units agree",
                )
            return result, ua or ub

        if op in ("and", "or"):
            if ta != BOOLEAN or tb != BOOLEAN:
                return bad(f"`{op}` needs booleans on both sides, not a {ta} and a {tb}")
            return BOOLEAN, None
        if op in ("<", "<=", ">", ">="):
            if ta != NUMBER or tb != NUMBER:
                hint = " (compare lengths with dist(...))" if VECTOR in (ta, tb) else ""
                return bad(f"`{op}` compares numbers, not a {ta} and a {tb}{hint}")
            return units_match(BOOLEAN)[0], None
        if op in ("==", "!="):
            if ta != tb or ta not in (NUMBER, BOOLEAN):
                return bad(f"`{op}` compares two numbers or two booleans, not a {ta} and a {tb}")
            return units_match(BOOLEAN)[0], None
        if op in ("+", "-"):
            if ta != tb or ta not in (NUMBER, VECTOR):
                return bad(f"cannot `{op}` a {ta} and a {tb}")
            return units_match(ta)
        if op == "*":
            if ta == NUMBER and tb == NUMBER:
                return NUMBER, _product(ua, ub)
            if {ta, tb} == {NUMBER, VECTOR}:
                return VECTOR, _product(ua, ub)
            return bad(
                f"cannot multiply a {ta} by a {tb}"
                + (" (use dot(a, b))" if ta == tb == VECTOR else "")
            )
        if op == "/":
            if tb == NUMBER and ta in (NUMBER, VECTOR):
                return ta, ua if ub is None else WEIGHTED
            return bad(f"cannot divide a {ta} by a {tb}")
        if op in ("%", "^"):
            if ta != NUMBER or tb != NUMBER:
                return bad(f"`{op}` needs numbers, not a {ta} and a {tb}")
            if op == "%":
                return NUMBER, ua
            return NUMBER, None if ua is None else WEIGHTED
        raise AssertionError(op)  # pragma: no cover

    def _call(self, node: ast.Call, env: _Env):
        fn = FUNCTIONS.get(node.function)
        if fn is None:
            if (
                node.function in VALUES
                or node.function in self.s.lets
                or node.function in self.s.params
            ):
                self.report(
                    "TP102", f"`{node.function}` is a value, not a function", node.function_span
                )
            else:
                self.report(
                    "TP102",
                    f"unknown function `{node.function}`",
                    node.function_span,
                    _did_you_mean(node.function, FUNCTIONS),
                )
            quiet = _Env(it=env.it or "unknown")  # `it` may belong to the unknown aggregate
            for a in [*node.args, *(k.value for k in node.keywords)]:
                self.expr(a, quiet)
            return ANY, None
        if fn.variadic:
            if node.keywords:
                self.report(
                    "TP104", f"{fn.name}() takes no keyword arguments", node.keywords[0].span
                )
            if len(node.args) < 2:
                self.report(
                    "TP103",
                    f"{fn.name}() takes two or more numbers, got {len(node.args)}",
                    node.span,
                )
                return ANY, None
            units = set()
            for a in node.args:
                t, u = self.expr(a, env)
                if t not in (NUMBER, ANY):
                    self.report("TP105", f"{fn.name}() takes numbers, not a {t}", a.span)
                    return ANY, None
                units.add(u)
            known = units - {None, WEIGHTED}
            if len(known) > 1:
                self.report("TP106", f"{fn.name}() of {' and '.join(sorted(known))}", node.span)
            return NUMBER, known.pop() if len(known) == 1 else None
        bound: dict[str, ast.Node] = {}
        ok = True
        if len(node.args) > len(fn.params):
            self.report(
                "TP103",
                f"{fn.name}() takes at most {len(fn.params)} argument"
                f"{'s' if len(fn.params) != 1 else ''}, got {len(node.args)}",
                node.args[len(fn.params)].span,
                f"{fn.name}({_signature(fn)})",
            )
            ok = False
        for param, arg in zip(fn.params, node.args):
            bound[param.name] = arg
        for kw in node.keywords:
            names = [p.name for p in fn.params]
            if kw.name not in names:
                self.report(
                    "TP104",
                    f"{fn.name}() has no argument `{kw.name}`",
                    kw.span,
                    _did_you_mean(kw.name, names) or f"{fn.name}({_signature(fn)})",
                )
                ok = False
                self.expr(kw.value, env)
                continue
            if kw.name in bound:
                self.report("TP104", f"{fn.name}() got `{kw.name}` twice", kw.span)
                ok = False
                continue
            bound[kw.name] = kw.value
        missing = [p.name for p in fn.params if p.required and p.name not in bound]
        if missing:
            self.report(
                "TP103",
                f"{fn.name}() is missing {', '.join(f'`{m}`' for m in missing)}",
                node.span,
                f"{fn.name}({_signature(fn)})",
            )
            ok = False
        robot_set = None
        result_type, result_unit, first_unit = fn.returns, fn.unit, None
        for param in fn.params:
            arg = bound.get(param.name)
            if arg is None:
                continue
            inner = env
            if param.per_robot:
                if robot_set is None:
                    self.expr(arg, env)
                    continue
                inner = _Env(it=robot_set)
            t, unit = self.expr(arg, inner)
            if param is fn.params[0]:
                first_unit = unit
            if t == ANY:
                ok = False
                continue
            if param.type == ROBOTS:
                if t != ROBOTS:
                    self.report(
                        "TP105",
                        f"{fn.name}() needs a robot set (teammates or "
                        f"opponents) for `{param.name}`, not a {t}",
                        arg.span,
                    )
                    ok = False
                    continue
                robot_set = self.checked.sets.get(id(arg))
                continue
            allowed = param.type.split("|")
            if t == ROBOT and VECTOR in allowed:
                t = VECTOR
            if t not in allowed:
                self.report(
                    "TP105",
                    f"{fn.name}() needs a {' or a '.join(allowed)} for `{param.name}`, not a {t}",
                    arg.span,
                )
                ok = False
                continue
            if param.per_robot:
                if result_type == "same":
                    result_type = t
                if result_unit == "per_robot":
                    result_unit = unit
        if not ok:
            return ANY, None
        if result_unit == "same":
            result_unit = first_unit
        if result_unit == "per_robot":
            result_unit = None
        return result_type, result_unit


def _signature(fn) -> str:
    parts = []
    for p in fn.params:
        parts.append(p.name if p.required else f"{p.name}={p.default}")
    return ", ".join(parts)


_did_you_mean = did_you_mean


def check(strategy: Strategy, team_size: int = DEFAULT_TEAM_SIZE) -> Checked:
    """Check a loaded strategy; the result's diagnostics are sorted by position."""
    return _Checker(strategy, team_size).run()
