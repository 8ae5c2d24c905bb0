"""Expectations' formulas: the strategy language's expressions over the true state of the field.

A scenario's formula sees the whole field as the team under test sees it attacking east (turned
180° when it plays from the east end), exactly, not one robot's noisy view: `ball`, `robot(n)`,
`role(n)`, the score and the events so far (`vocabulary.py`). A formula means what the same
formula in a strategy means: the checker is the language's own (types, units, did-you-mean)
with these names in place of a robot's percept, and the compiler is the language's own too
(its operators, the built-ins as their entries say, the same totality: `inf % 2` is nan, `x/0`
±inf), lowering a formula to a Python syntax tree (never text) that is compiled once and then
called at each step.
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Callable
from typing import Any, cast

from teamplay.dsl import nodes
from teamplay.dsl.check.expressions import ExpressionChecker
from teamplay.dsl.check.kinds import ANY, Checked, Env, Typed
from teamplay.dsl.compile import namespace
from teamplay.dsl.compile.expressions import ExpressionCompiler
from teamplay.dsl.strategy import Strategy
from teamplay.dsl.vocabulary import FUNCTIONS, NUMBER, ROLE, VALUES, VECTOR
from teamplay.engine.rules import Rules
from teamplay.util.names import did_you_mean

from .vocabulary import FIELD, FieldState
from .vocabulary import FUNCTIONS as SCENARIO_FUNCTIONS
from .vocabulary import VALUES as SCENARIO_VALUES

__all__ = ["Evaluator", "FieldState", "ScenarioChecker"]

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


def _strategy(path: str, roles: tuple[str, ...]) -> Strategy:
    """The strategy a scenario's formulas are typed and compiled in: the team's role names."""
    return Strategy(path=path, roles=cast(Any, {r: None for r in roles}))


class ScenarioChecker(ExpressionChecker):
    """Types an expectation's formula; role names are the team under test's."""

    def __init__(self, path: str, roles: tuple[str, ...]):
        super().__init__(_strategy(path, roles))

    def _name(self, node: nodes.Name, env: Env) -> Typed:
        name = node.name
        if name in SCENARIO_VALUES:
            known = SCENARIO_VALUES[name]
            return known.type, known.unit
        if name in self.s.roles:
            return ROLE, None
        value = VALUES.get(name)
        if value is not None and (name in _KEPT or value.source.kind == "rule"):
            return value.type, value.unit
        if name in SCENARIO_FUNCTIONS or _pure(name):
            self.report("TP101", f"`{name}` is a function: call it, as in {name}(...)", node.span)
            return ANY, None
        hint = did_you_mean(name, [*SCENARIO_VALUES, *self.s.roles, *_KEPT])
        if value is not None and hint is None:
            hint = "scenario formulas see the whole field: ball, robot(n), role(n), time, ..."
        self.report("TP101", f"unknown name `{name}` in a scenario's formula", node.span, hint)
        return ANY, None

    def _call(self, node: nodes.Call, env: Env) -> Typed:
        if node.function in SCENARIO_FUNCTIONS:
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
            hint = did_you_mean(
                node.function, [*SCENARIO_FUNCTIONS, *(f for f in FUNCTIONS if _pure(f))]
            )
        self.report("TP102", message, node.function_span, hint)
        return ANY, None

    def _scenario_call(self, node: nodes.Call, env: Env) -> Typed:
        fn = SCENARIO_FUNCTIONS[node.function]
        params = [p.type for p in fn.params]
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
        return fn.returns, fn.unit


# ------------------------------------------------------------------ compiling and evaluating


class _Compiler(ExpressionCompiler):
    """The language's expression compiler, with the scenario's names read from the field's
    state (`p`, the generated function's one argument) and the rules' values as given; with
    `noting`, each name and call's value also goes through `_note` (for a failure's message)."""

    def __init__(
        self, checked: Checked, rules_values: dict[str, float], noting: bool = False
    ) -> None:
        super().__init__(checked, Rules())
        self.rules_values = rules_values
        self.noting = noting

    def expr(self, node: nodes.Node) -> ast.expr:
        out = super().expr(node)
        if self.noting and isinstance(node, nodes.Name | nodes.Call):
            out = ast.Call(
                func=ast.Name(id="_note", ctx=ast.Load()),
                args=[ast.Constant(value=nodes.unparse(node)), out],
                keywords=[],
            )
        return out

    def _name(self, node: nodes.Name) -> ast.expr:
        if node.name in SCENARIO_VALUES:
            return self.value(node.name)
        if node.name in self.s.roles:  # (the checker's order: a role's name before a built-in)
            return ast.Constant(value=self.roles.index(node.name))
        return super()._name(node)

    def value(self, name: str) -> ast.expr:
        state = ast.Name(id="p", ctx=ast.Load())
        if name == FIELD:  # what a scenario function needs
            return state
        known = SCENARIO_VALUES.get(name)
        if known is not None and known.source.kind == "count":
            counts = ast.Attribute(value=state, attr="counts", ctx=ast.Load())
            return ast.Subscript(value=counts, slice=ast.Constant(value=name), ctx=ast.Load())
        if known is not None:
            return ast.Attribute(value=state, attr=known.source.detail, ctx=ast.Load())
        if VALUES[name].source.kind == "rule":
            return ast.Constant(value=self.rules_values[name])
        return super().value(name)

    def _call(self, node: nodes.Call) -> ast.expr:
        fn = SCENARIO_FUNCTIONS.get(node.function)
        if fn is None:
            return super()._call(node)
        return self.lower(fn, dict(zip((p.name for p in fn.params), node.args)))


Compiled = Callable[[FieldState], Any]


class Evaluator:
    """Values of formulas at a state; `seen` collects (text, value) of the names and calls a
    formula read, for a failure's message. Each formula is compiled the first time it is asked
    for (again, with its names and calls noted, the first time `seen` is set)."""

    def __init__(self, roles: tuple[str, ...], rules_values: dict[str, float]):
        self.roles = roles
        self.rules_values = rules_values
        self.seen: list[tuple[str, Any]] | None = None
        self._checked = Checked(_strategy("", roles), [])
        self._compiled: dict[tuple[int, bool], tuple[nodes.Node, Compiled]] = {}
        self._names: dict[str, Any] = {
            **namespace(),
            **{f"F_{name}": fn.impl for name, fn in SCENARIO_FUNCTIONS.items()},
            "_note": self._note,
        }

    def value(self, node: nodes.Node, s: FieldState) -> Any:
        noting = self.seen is not None
        kept = self._compiled.get((id(node), noting))
        if kept is None or kept[0] is not node:
            kept = self._compiled[id(node), noting] = (node, self._compile(node, noting))
        return kept[1](s)

    def _note(self, text: str, value: Any) -> Any:
        if self.seen is not None:
            self.seen.append((text, value))
        return value

    def _compile(self, node: nodes.Node, noting: bool) -> Compiled:
        compiler = _Compiler(self._checked, self.rules_values, noting)
        before, value = compiler.capture(node)
        since_312: dict[str, Any] = {"type_params": []} if sys.version_info >= (3, 12) else {}
        function = ast.FunctionDef(
            name="formula",
            args=ast.arguments(
                posonlyargs=[],
                args=[ast.arg(arg="p")],
                kwonlyargs=[],
                kw_defaults=[],
                defaults=[],
            ),
            body=[*before, ast.Return(value=value)],
            decorator_list=[],
            returns=None,
            **since_312,
        )
        module = ast.Module(body=[function], type_ignores=[])
        for part in ast.walk(module):  # one line: the formula's own place is in the scenario
            if isinstance(part, ast.stmt | ast.expr):
                part.lineno = part.end_lineno = 1
                part.col_offset = part.end_col_offset = 0
        ast.fix_missing_locations(module)
        code = compile(module, filename=node.span.path or "<scenario>", mode="exec")
        names = dict(self._names)
        exec(code, names)  # the code object was built from the language's AST, never from text
        return cast(Compiled, names["formula"])

    def margin(self, node: nodes.Node, s: FieldState) -> float:
        """How far a condition is from holding (> 0: it holds by that much; < 0: it fails by
        that much), for the "closest it came" of a failure."""
        if isinstance(node, nodes.Binary) and node.op in ("<", "<=", ">", ">="):
            a, b = self.value(node.left, s), self.value(node.right, s)
            d = (b - a) if node.op in ("<", "<=") else (a - b)
            return float(d) if d == d else -float("inf")
        if isinstance(node, nodes.Binary) and node.op in ("and", "or"):
            left, right = self.margin(node.left, s), self.margin(node.right, s)
            return min(left, right) if node.op == "and" else max(left, right)
        if isinstance(node, nodes.Unary) and node.op == "not":
            return -self.margin(node.operand, s)
        return 1.0 if self.value(node, s) else -1.0
