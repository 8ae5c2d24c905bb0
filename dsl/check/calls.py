"""Calls in formulas: built-ins (their arguments against their parameters), let-functions
(expanded where they are called), memory functions, and calls of names that are not
functions. A part of `ExpressionChecker` (`expressions.py`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from teamplay.util.names import did_you_mean

from .. import nodes
from ..vocabulary import FUNCTIONS, NUMBER, ROBOT, ROBOTS, VALUES, VECTOR, Function
from .expand import free_nodes, substitute
from .kinds import ANY, Env, Typed, signature

if TYPE_CHECKING:
    from ..nodes import Span
    from ..strategy import Strategy
    from .kinds import Checked
from .units import WEIGHTED


class CallChecker:
    """The call-typing part of the expression checker."""

    if TYPE_CHECKING:  # what it uses of ExpressionChecker
        s: Strategy
        checked: Checked
        used: set[str]
        expanding: list[str]
        calls: int
        call_site: Span | None

        def expr(self, node: nodes.Node, env: Env) -> Typed: ...

        def report(self, code: str, message: str, span: Span, hint: str | None = None) -> None: ...

    def _call(self, node: nodes.Call, env: Env) -> Typed:
        if node.function in self.s.functions and not env.lookup(node.function):
            return self._let_call(node, env)
        fn = FUNCTIONS.get(node.function)
        if fn is None:
            return self._unknown_call(node, env)
        if fn.variadic:
            return self._variadic(fn, node, env)
        bound = self._bind(fn, node, env)
        if bound is None:
            return ANY, None
        if fn.memory is not None:
            self._memory(fn, bound, env)
        return self._arguments(fn, bound, env)

    def _let_call(self, node: nodes.Call, env: Env) -> Typed:
        """A let-function's call: its formula with each parameter bound to its argument (the
        expansion the compiler compiles), typed where it is called."""
        fn = self.s.functions[node.function]
        self.used.add(fn.name)
        if node.keywords:
            self.report(
                "TP104", f"{fn.name}() takes its arguments by position", node.keywords[0].span
            )
        if len(node.args) != len(fn.params):
            self.report(
                "TP103",
                f"{fn.name}() takes {len(fn.params)} argument{'s' * (len(fn.params) != 1)} "
                f"({', '.join(fn.params)}), got {len(node.args)}",
                node.span,
            )
        if node.keywords or len(node.args) != len(fn.params):
            for arg in [*node.args, *(k.value for k in node.keywords)]:
                self.expr(arg, env)
            return ANY, None
        if fn.name in self.expanding:
            cycle = [*self.expanding[self.expanding.index(fn.name) :], fn.name]
            self.report(
                "TP107",
                "let-functions call each other in a cycle: " + " -> ".join(cycle),
                node.span,
            )
            return ANY, None
        self.calls += 1
        names = {param: f"${fn.name}.{param}.{self.calls}" for param in fn.params}
        body = substitute(fn.formula.node, names)
        inner = Env()  # the formula sees its parameters, not the caller's names or `it`
        for param, arg in zip(fn.params, node.args):
            typed = self.expr(arg, env)
            inner = inner.binding(names[param], typed, self.checked.sets.get(id(arg)))
        if not self.expanding:
            self.call_site = node.span
        self.expanding.append(fn.name)
        try:
            typed = self.expr(body, inner)
        finally:
            self.expanding.pop()
        expanded = body
        for param, arg in reversed(list(zip(fn.params, node.args))):
            expanded = nodes.Bound(node.span, names[param], arg, expanded)
            self.checked.types[id(expanded)] = typed[0]
        self.checked.expanded[id(node)] = expanded
        if typed[0] == ROBOTS and id(body) in self.checked.sets:  # a set: what kind of robots
            kind = self.checked.sets[id(body)]
            self.checked.sets[id(node)] = self.checked.sets[id(expanded)] = kind
        return typed

    def _memory(self, fn: Function, bound: dict[str, nodes.Node], env: Env) -> None:
        """TP122: a memory formula must have one value per robot and step."""
        arg = next(iter(bound.values()))
        for node in free_nodes(arg):
            name = node.name if isinstance(node, nodes.Name) else None
            if name == "it" or (name is not None and env.lookup(name) is not None):
                what = "`it`" if name == "it" else "a parameter"
                self.report(
                    "TP122",
                    f"{fn.name}() of a formula that reads {what}: it has no one value to "
                    "remember from step to step",
                    node.span,
                    "give it a formula of this robot's view alone, such as a let",
                )
                return

    def _unknown_call(self, node: nodes.Call, env: Env) -> Typed:
        s = self.s
        if (
            node.function in VALUES
            or node.function in s.lets
            or node.function in s.params
            or env.lookup(node.function)
        ):
            self.report(
                "TP102", f"`{node.function}` is a value, not a function", node.function_span
            )
        else:
            self.report(
                "TP102",
                f"unknown function `{node.function}`",
                node.function_span,
                did_you_mean(node.function, [*FUNCTIONS, *s.functions]),
            )
        quiet = env.inside(env.it or "unknown")  # `it` may belong to the unknown aggregate
        for a in [*node.args, *(k.value for k in node.keywords)]:
            self.expr(a, quiet)
        return ANY, None

    def _variadic(self, fn: Function, node: nodes.Call, env: Env) -> Typed:
        if node.keywords:
            self.report("TP104", f"{fn.name}() takes no keyword arguments", node.keywords[0].span)
        if len(node.args) < 2:
            self.report(
                "TP103", f"{fn.name}() takes two or more numbers, got {len(node.args)}", node.span
            )
            return ANY, None
        units = set()
        for a in node.args:
            t, u = self.expr(a, env)
            if t not in (NUMBER, ANY):
                self.report("TP105", f"{fn.name}() takes numbers, not a {t}", a.span)
                return ANY, None
            units.add(u)
        known = {u for u in units if u is not None and u != WEIGHTED}
        if len(known) > 1:
            self.report("TP106", f"{fn.name}() of {' and '.join(sorted(known))}", node.span)
        return NUMBER, known.pop() if len(known) == 1 else None

    def _bind(self, fn: Function, node: nodes.Call, env: Env) -> dict[str, nodes.Node] | None:
        """The arguments by parameter name; None (reported) when they do not fit."""
        ok = True
        if len(node.args) > len(fn.params):
            plural = "s" if len(fn.params) != 1 else ""
            self.report(
                "TP103",
                f"{fn.name}() takes at most {len(fn.params)} argument{plural}, "
                f"got {len(node.args)}",
                node.args[len(fn.params)].span,
                f"{fn.name}({signature(fn)})",
            )
            ok = False
        bound: dict[str, nodes.Node] = dict(zip((p.name for p in fn.params), node.args))
        names = [p.name for p in fn.params]
        for kw in node.keywords:
            if kw.name not in names:
                self.report(
                    "TP104",
                    f"{fn.name}() has no argument `{kw.name}`",
                    kw.span,
                    did_you_mean(kw.name, names) or f"{fn.name}({signature(fn)})",
                )
                ok = False
                self.expr(kw.value, env)
            elif kw.name in bound:
                self.report("TP104", f"{fn.name}() got `{kw.name}` twice", kw.span)
                ok = False
            else:
                bound[kw.name] = kw.value
        missing = [p.name for p in fn.params if p.required and p.name not in bound]
        if missing:
            self.report(
                "TP103",
                f"{fn.name}() is missing {', '.join(f'`{m}`' for m in missing)}",
                node.span,
                f"{fn.name}({signature(fn)})",
            )
            ok = False
        return bound if ok else None

    def _arguments(self, fn: Function, bound: dict[str, nodes.Node], env: Env) -> Typed:
        """Each argument against its parameter's type; the call's type and unit."""
        ok = True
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
                inner = env.inside(robot_set)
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
        if result_type == "same":  # (a function of one value, such as prev: its type)
            first = bound.get(fn.params[0].name)
            result_type = self.checked.types.get(id(first), ANY) if first is not None else ANY
            result_type = VECTOR if result_type == ROBOT else result_type
        if result_unit == "same":
            result_unit = first_unit
        if result_unit == "per_robot":
            result_unit = None
        return result_type, result_unit
