"""Expectations' formulas: the strategy language's expressions over the true state of the field.

A scenario's formula sees the whole field as the team under test sees it attacking east (turned
180° when it plays from the east end), exactly, not one robot's noisy view: `ball`, `robot(n)`,
`role(n)`, the score and the events so far. The checker is the language's own (types, units,
did-you-mean) with these names in place of a robot's percept; the evaluator walks the AST (no
code is generated, nothing reaches eval).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, cast

from teamplay.dsl import ast
from teamplay.dsl.check.expressions import ExpressionChecker
from teamplay.dsl.check.kinds import ANY, Env, Typed
from teamplay.dsl.strategy import Strategy
from teamplay.dsl.vocabulary import BOOLEAN, FUNCTIONS, NUMBER, ROLE, VALUES, VECTOR
from teamplay.util.names import did_you_mean

# name -> (type, unit, what it is)
NAMES: dict[str, tuple[str, str | None, str]] = {
    "time": (NUMBER, "s", "seconds since the start"),
    "ball": (VECTOR, "m", "where the ball is"),
    "ball_velocity": (VECTOR, "m", "the ball's velocity (m/s)"),
    "ball_speed": (NUMBER, "m/s", "the ball's speed"),
    "own_goal": (VECTOR, "m", "the centre of the goal the team under test defends"),
    "opp_goal": (VECTOR, "m", "the centre of the goal it attacks"),
    "goals_for": (NUMBER, None, "goals the team under test has scored"),
    "goals_against": (NUMBER, None, "goals scored against it"),
    "kicks": (NUMBER, None, "kicks by the team under test so far"),
    "passes": (NUMBER, None, "passes by the team under test so far"),
    "opponent_kicks": (NUMBER, None, "kicks by the opponent so far"),
    "opponent_passes": (NUMBER, None, "passes by the opponent so far"),
    "free_balls": (NUMBER, None, "free balls so far"),
}
# name -> (parameter types, result type, unit, what it is)
CALLS: dict[str, tuple[tuple[str, ...], str, str | None, str]] = {
    "robot": ((NUMBER,), VECTOR, "m", "where robot n of the team under test is"),
    "opponent": ((NUMBER,), VECTOR, "m", "where the opponent's robot n is"),
    "heading": ((NUMBER,), NUMBER, "rad", "robot n's heading (0: toward the opponents' goal)"),
    "speed": ((NUMBER,), NUMBER, "m/s", "robot n's speed over the last step"),
    "role": ((NUMBER,), ROLE, None, "robot n's role, from its decision trace (none: stopped)"),
    "holders": ((ROLE,), NUMBER, None, "how many robots of the team under test hold a role"),
    "stopped": ((NUMBER,), BOOLEAN, None, "whether robot n has stopped (a fault)"),
    "closest_robot": ((VECTOR,), NUMBER, None, "the player of the team under test nearest a point"),
    "closest_opponent": ((VECTOR,), NUMBER, None, "the opponent's player nearest a point"),
}
_KEPT = {"inf", "pi"}  # built-in values a scenario formula may use as they are


def _pure(name: str) -> bool:
    """A built-in a scenario formula can call: a function of its arguments alone."""
    fn = FUNCTIONS.get(name)
    return (
        fn is not None
        and fn.impl is not None
        and not fn.needs
        and fn.frame == "ego"
        and all(p.frame == "ego" and p.type in (NUMBER, VECTOR, "number|vector") for p in fn.params)
    )


class ScenarioChecker(ExpressionChecker):
    """Types an expectation's formula; role names are the team under test's."""

    def __init__(self, path: str, roles: tuple[str, ...]):
        super().__init__(Strategy(path=path, roles=cast(Any, {r: None for r in roles})))

    def _name(self, node: ast.Name, env: Env) -> Typed:
        name = node.name
        if name in NAMES:
            kind, unit, _ = NAMES[name]
            return kind, unit
        if name in self.s.roles:
            return ROLE, None
        value = VALUES.get(name)
        if value is not None and (name in _KEPT or value.source.kind == "rule"):
            return value.type, value.unit
        if name in CALLS or _pure(name):
            self.report("TP101", f"`{name}` is a function: call it, as in {name}(...)", node.span)
            return ANY, None
        hint = did_you_mean(name, [*NAMES, *self.s.roles, *_KEPT])
        if value is not None and hint is None:
            hint = "scenario formulas see the whole field: ball, robot(n), role(n), time, ..."
        self.report("TP101", f"unknown name `{name}` in a scenario's formula", node.span, hint)
        return ANY, None

    def _call(self, node: ast.Call, env: Env) -> Typed:
        if node.function in CALLS:
            return self._scenario_call(node, env)
        if _pure(node.function):
            return super()._call(node, env)
        hint: str | None
        if node.function in FUNCTIONS:  # (its arguments are not looked at: one mistake)
            message = f"{node.function}() reads one robot's view; a scenario sees the whole field"
            hint = "measure with robot(n), ball, dist(...): e.g. dist(robot(0) - ball)"
        else:
            for arg in [*node.args, *(k.value for k in node.keywords)]:
                self.expr(arg, env)
            message = f"unknown function `{node.function}` in a scenario's formula"
            hint = did_you_mean(node.function, [*CALLS, *(f for f in FUNCTIONS if _pure(f))])
        self.report("TP102", message, node.function_span, hint)
        return ANY, None

    def _scenario_call(self, node: ast.Call, env: Env) -> Typed:
        params, result, unit, _ = CALLS[node.function]
        if node.keywords or len(node.args) != len(params):
            self.report(
                "TP103",
                f"{node.function}() takes {len(params)} argument, by position",
                node.span,
            )
            return ANY, None
        for arg, want in zip(node.args, params):
            t, _ = self.expr(arg, env)
            if t not in (want, ANY) and not (want == VECTOR and t == "robot"):
                self.report("TP105", f"{node.function}() takes a {want}, not a {t}", arg.span)
                return ANY, None
        return result, unit


# ------------------------------------------------------------------ the state and its values


@dataclass
class FieldState:
    """The field at one step, as the team under test sees it attacking east."""

    time: float
    ball: complex
    ball_velocity: complex
    robots: list[complex]
    opponents: list[complex]
    headings: list[float]
    speeds: list[float]
    roles: list[int | None]  # role index of each of the team under test's robots
    stopped: list[bool]
    counts: dict[str, float] = field(default_factory=dict)
    own_goal: complex = 0j
    opp_goal: complex = 0j


class Evaluator:
    """Values of formulas at a state; `seen` collects (text, value) of the names and calls a
    formula read, for a failure's message."""

    def __init__(self, roles: tuple[str, ...], rules_values: dict[str, float]):
        self.roles = roles
        self.rules_values = rules_values
        self.seen: list[tuple[str, Any]] | None = None

    def value(self, node: ast.Node, s: FieldState) -> Any:
        out = self._value(node, s)
        if self.seen is not None and isinstance(node, ast.Name | ast.Call):
            self.seen.append((ast.unparse(node), out))
        return out

    def _value(self, node: ast.Node, s: FieldState) -> Any:
        if isinstance(node, ast.Number | ast.Boolean):
            return node.value
        if isinstance(node, ast.Name):
            return self._name(node.name, s)
        if isinstance(node, ast.Attribute):
            target = self.value(node.target, s)
            return target.real if node.name == "x" else target.imag
        if isinstance(node, ast.Vector):
            return complex(self.value(node.x, s), self.value(node.y, s))
        if isinstance(node, ast.Unary):
            operand = self.value(node.operand, s)
            return (not operand) if node.op == "not" else -operand
        if isinstance(node, ast.IfElse):
            branch = node.then if self.value(node.condition, s) else node.otherwise
            return self.value(branch, s)
        if isinstance(node, ast.Binary):
            return self._binary(node, s)
        if isinstance(node, ast.Call):
            return self._call(node, s)
        raise TypeError(node)  # pragma: no cover - the checker let nothing else through

    def _name(self, name: str, s: FieldState) -> Any:
        if name in NAMES:
            if name in s.counts:
                return s.counts[name]
            if name == "ball_speed":
                return abs(s.ball_velocity)
            return getattr(s, name)
        if name in self.roles:
            return self.roles.index(name)
        if name == "inf":
            return math.inf
        if name == "pi":
            return math.pi
        return self.rules_values[name]

    def _binary(self, node: ast.Binary, s: FieldState) -> Any:
        op = node.op
        if op == "and":
            return bool(self.value(node.left, s)) and bool(self.value(node.right, s))
        if op == "or":
            return bool(self.value(node.left, s)) or bool(self.value(node.right, s))
        a, b = self.value(node.left, s), self.value(node.right, s)
        return _OPERATORS[op](a, b)

    def _call(self, node: ast.Call, s: FieldState) -> Any:
        args = [self.value(a, s) for a in node.args]
        if node.function in CALLS:
            return _scenario_call(node.function, args, s)
        fn = FUNCTIONS[node.function]
        bound = dict(zip((p.name for p in fn.params), args))
        bound |= {k.name: self.value(k.value, s) for k in node.keywords}
        values = []
        for p in fn.params:
            if p.name in bound:
                values.append(bound[p.name])
            elif p.default == "me":
                values.append(0j)
            elif p.default == "true":
                values.append(True)
            else:
                values.append(float(p.default))  # type: ignore[arg-type]
        try:
            return fn.impl(*values)  # type: ignore[misc]
        except (ArithmeticError, ValueError):
            return math.nan

    def margin(self, node: ast.Node, s: FieldState) -> float:
        """How far a condition is from holding (> 0: it holds by that much; < 0: it fails by
        that much), for the "closest it came" of a failure."""
        if isinstance(node, ast.Binary) and node.op in ("<", "<=", ">", ">="):
            a, b = self.value(node.left, s), self.value(node.right, s)
            d = (b - a) if node.op in ("<", "<=") else (a - b)
            return d if d == d else -math.inf
        if isinstance(node, ast.Binary) and node.op in ("and", "or"):
            left, right = self.margin(node.left, s), self.margin(node.right, s)
            return min(left, right) if node.op == "and" else max(left, right)
        if isinstance(node, ast.Unary) and node.op == "not":
            return -self.margin(node.operand, s)
        return 1.0 if self.value(node, s) else -1.0


def _divide(a, b):
    if b == 0:
        return math.copysign(math.inf, a) if a else math.nan
    return a / b


_OPERATORS: dict[str, Callable[[Any, Any], Any]] = {
    "<": lambda a, b: a < b,
    "<=": lambda a, b: a <= b,
    ">": lambda a, b: a > b,
    ">=": lambda a, b: a >= b,
    "==": lambda a, b: a == b,
    "!=": lambda a, b: a != b,
    "+": lambda a, b: a + b,
    "-": lambda a, b: a - b,
    "*": lambda a, b: a * b,
    "/": _divide,
    "%": lambda a, b: math.fmod(a, b) if b else math.nan,
    "^": lambda a, b: _power(a, b),
}


def _power(a: float, b: float) -> float:
    try:
        return float(a**b) if not (a < 0 and b != int(b)) else math.nan
    except (OverflowError, ZeroDivisionError):
        return math.inf


def _index(value: float, size: int) -> int | None:
    if value != value or not 0 <= value < size or value != int(value):
        return None
    return int(value)


def _scenario_call(name: str, args: list[Any], s: FieldState) -> Any:
    if name in ("closest_robot", "closest_opponent"):
        robots = s.robots if name == "closest_robot" else s.opponents
        return float(min(range(len(robots)), key=lambda i: abs(robots[i] - args[0])))
    if name == "holders":
        return float(sum(1 for r in s.roles if r == args[0]))
    size = len(s.opponents) if name == "opponent" else len(s.robots)
    n = _index(args[0], size)
    if n is None:  # no such robot: nothing holds of it
        nowhere = complex(math.nan, math.nan)
        return {"role": None, "stopped": False, "robot": nowhere, "opponent": nowhere}.get(
            name, math.nan
        )
    if name == "robot":
        return s.robots[n]
    if name == "opponent":
        return s.opponents[n]
    if name == "heading":
        return s.headings[n]
    if name == "speed":
        return s.speeds[n]
    if name == "role":
        return s.roles[n]
    return s.stopped[n]
