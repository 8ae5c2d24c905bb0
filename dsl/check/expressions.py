"""Types and units of formulas: every expression node gets a type (number, vector, boolean,
robots, robot) and a unit (m, s, rad, or none), or a diagnostic.

A node that already has a diagnostic is typed `ANY`, which matches everything, so one mistake
is reported once, not again by every expression around it.
"""

from __future__ import annotations

from teamplay.util.names import did_you_mean

from .. import nodes
from ..diagnostics import Diagnostic, diagnostic
from ..nodes import Span
from ..strategy import Formula, Strategy
from ..vocabulary import BOOLEAN, FUNCTIONS, NUMBER, ROBOT, ROBOTS, ROLE, VALUES, VECTOR
from .calls import CallChecker
from .kinds import ANY, Checked, Env, Typed, vectorish
from .units import WEIGHTED, product_unit, real_unit

# The compiler writes each let-function out where it is called: these bound what that makes
MAX_EXPANDED_DEPTH = 200
MAX_EXPANDED_NODES = 200_000


class ExpressionChecker(CallChecker):
    """Types formulas against the vocabulary and the strategy's own params and lets."""

    def __init__(self, strategy: Strategy):
        self.s = strategy
        self.out: list[Diagnostic] = []
        self.checked = Checked(strategy, self.out)
        self.used: set[str] = set()
        self.let_types: dict[str, Typed] = {}
        self.broadcast = {b.name for b in strategy.broadcast}
        self.expanding: list[str] = []  # let-functions being expanded, outermost first
        self.calls = 0  # expansions so far: each binds names of its own
        self.depth = 0  # how deep the formula being typed is, let-functions written out
        self.nodes = 0  # how many nodes all formulas have, let-functions written out
        self.call_site: Span | None = None  # the outermost let-function call being expanded
        self.too_big = False  # TP125 was reported: the rest is not typed

    def report(self, code: str, message: str, span: Span, hint: str | None = None) -> None:
        self.out.append(diagnostic(code, message, span, hint))

    def formula(
        self, f: Formula | None, want: str | None, what: str = "", env: Env | None = None
    ) -> Typed:
        """The type of a formula; TP105 when it is not `want`."""
        if f is None:
            return ANY, None
        t, unit = self.expr(f.node, env or Env())
        if want is not None and t != ANY and not (want == VECTOR and vectorish(t)) and t != want:
            self.report("TP105", f"{what} must be a {want}, but this is a {t}", f.node.span)
        return t, unit

    def expr(self, node: nodes.Node, env: Env) -> Typed:
        self.nodes += 1
        if self.depth >= MAX_EXPANDED_DEPTH or self.nodes > MAX_EXPANDED_NODES:
            self._too_big(node)
            return ANY, None
        self.depth += 1
        try:
            t, unit = self._expr(node, env)
        finally:
            self.depth -= 1
        self.checked.types[id(node)] = t
        return t, unit

    def _too_big(self, node: nodes.Node) -> None:
        """TP125, once: the formulas, with let-functions written out where they are called, nest
        too deep or are too many for the compiler (and for the checker's time)."""
        if self.too_big:
            return
        self.too_big = True
        deep = self.depth >= MAX_EXPANDED_DEPTH
        what = (
            f"nests operations more than {MAX_EXPANDED_DEPTH} deep"
            if deep
            else f"makes the team's formulas more than {MAX_EXPANDED_NODES:,} operations"
        )
        self.report(
            "TP125",
            f"this formula, with the let-functions it calls written out, {what}",
            self.call_site if self.expanding and self.call_site is not None else node.span,
            "compute a part once in a plain let (lets are not written out where they are used)",
        )

    def _expr(self, node: nodes.Node, env: Env) -> Typed:
        if isinstance(node, nodes.Invalid):
            return ANY, None
        if isinstance(node, nodes.Number):
            return NUMBER, None
        if isinstance(node, nodes.Boolean):
            return BOOLEAN, None
        if isinstance(node, nodes.Name):
            return self._name(node, env)
        if isinstance(node, nodes.Attribute):
            return self._attribute(node, env)
        if isinstance(node, nodes.Vector):
            return self._vector(node, env)
        if isinstance(node, nodes.Unary):
            return self._unary(node, env)
        if isinstance(node, nodes.Binary):
            return self._binary(node, env)
        if isinstance(node, nodes.IfElse):
            return self._if(node, env)
        if isinstance(node, nodes.Call):
            return self._call(node, env)
        if isinstance(node, nodes.Where):
            return self._where(node, env)
        if isinstance(node, nodes.Bound):
            return self._bound(node, env)
        raise TypeError(node)  # pragma: no cover

    def _where(self, node: nodes.Where, env: Env) -> Typed:
        """`robots where condition`: a robot set, `it` each robot in the condition."""
        t, unit = self.expr(node.robots, env)
        if t == ANY:
            self.expr(node.condition, env.inside("unknown"))
            return ANY, None
        if t != ROBOTS:
            self.report(
                "TP105",
                f"`where` filters a robot set (teammates, opponents, others), not a {t}",
                node.robots.span,
            )
            return ANY, None
        kind = self.checked.sets.get(id(node.robots), "unknown")
        tc, _ = self.expr(node.condition, env.inside(kind))
        if tc not in (BOOLEAN, ANY):
            self.report(
                "TP105",
                f"the condition after `where` must be a boolean, not a {tc}",
                node.condition.span,
            )
        self.checked.sets[id(node)] = kind
        return ROBOTS, unit

    def _bound(self, node: nodes.Bound, env: Env) -> Typed:
        typed = self.expr(node.value, env)
        kind = self.checked.sets.get(id(node.value))
        return self.expr(node.body, env.binding(node.name, typed, kind))

    def _vector(self, node: nodes.Vector, env: Env) -> Typed:
        tx, ux = self.expr(node.x, env)
        ty, uy = self.expr(node.y, env)
        for part, t in ((node.x, tx), (node.y, ty)):
            if t not in (NUMBER, ANY):
                self.report("TP105", f"a vector's parts must be numbers, not a {t}", part.span)
                return ANY, None
        return VECTOR, ux if ux == uy else (ux or uy)

    def _unary(self, node: nodes.Unary, env: Env) -> Typed:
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

    def _if(self, node: nodes.IfElse, env: Env) -> Typed:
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
        if real_unit(ua) and real_unit(ub) and ua != ub:
            self.report("TP106", f"`then` is in {ua} but `else` is in {ub}", node.span)
        return ta, ua if ua == ub else WEIGHTED

    # ------------------------------------------------------------------ names

    def _name(self, node: nodes.Name, env: Env) -> Typed:
        name = node.name
        bound = env.lookup(name)
        if bound is not None:
            typed, kind = bound
            if kind is not None:
                self.checked.sets[id(node)] = kind
            return typed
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
        if name in self.s.roles:
            return ROLE, None
        if name in FUNCTIONS or name in self.s.functions:
            self.report("TP101", f"`{name}` is a function: call it, as in {name}(...)", node.span)
            return ANY, None
        if any(name in self.s.misspelt.get(k, ()) for k in ("let", "params")):
            return ANY, None  # (written under a misspelt section: reported there)
        pool = [*self.s.params, *self.s.lets, *VALUES, *self.s.roles]
        pool += [b[0] for b in env.bound if not b[0].startswith("$")] + (["it"] if env.it else [])
        self.report("TP101", f"unknown name `{name}`", node.span, did_you_mean(name, pool))
        return ANY, None

    def _attribute(self, node: nodes.Attribute, env: Env) -> Typed:
        t, unit = self.expr(node.target, env)
        if t == ANY:
            return ANY, None
        if vectorish(t) and node.name in ("x", "y"):
            return NUMBER, unit
        if t == ROBOT and node.name == "player":
            return NUMBER, None
        if t == ROBOT and node.name == "role":
            if env.it in ("opponents", "others"):
                self.report(
                    "TP105",
                    f"only teammates claim roles: `.role` is not known of {env.it}",
                    node.span,
                )
                return ANY, None
            return ROLE, None
        if t == ROBOT:
            return self._broadcast_value(node, env)
        self.report(
            "TP105",
            f"a {t} has no `.{node.name}`",
            node.span,
            "vectors have .x and .y" if t == NUMBER else None,
        )
        return ANY, None

    def _broadcast_value(self, node: nodes.Attribute, env: Env) -> Typed:
        """`it.<let>`: a teammate's last broadcast of a let."""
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
            did_you_mean(node.name, ["x", "y", "player", *(self.broadcast & set(self.s.lets))]),
        )
        return ANY, None

    # ------------------------------------------------------------------ operators

    def _binary(self, node: nodes.Binary, env: Env) -> Typed:
        op = node.op
        ta, ua = self.expr(node.left, env)
        tb, ub = self.expr(node.right, env)
        if ANY in (ta, tb):
            return ANY, None
        ta = VECTOR if ta == ROBOT else ta
        tb = VECTOR if tb == ROBOT else tb
        if op in ("and", "or"):
            if ta != BOOLEAN or tb != BOOLEAN:
                return self._bad(
                    node, f"`{op}` needs booleans on both sides, not a {ta} and a {tb}"
                )
            return BOOLEAN, None
        if op in ("<", "<=", ">", ">="):
            if ta != NUMBER or tb != NUMBER:
                hint = " (compare lengths with dist(...))" if VECTOR in (ta, tb) else ""
                return self._bad(node, f"`{op}` compares numbers, not a {ta} and a {tb}{hint}")
            self._same_units(node, ua, ub)
            return BOOLEAN, None
        if op in ("==", "!="):
            if ta != tb or ta not in (NUMBER, BOOLEAN, ROLE):
                return self._bad(
                    node,
                    f"`{op}` compares two numbers, two booleans or two roles, "
                    f"not a {ta} and a {tb}",
                )
            self._same_units(node, ua, ub)
            return BOOLEAN, None
        if op in ("+", "-"):
            if ta != tb or ta not in (NUMBER, VECTOR):
                return self._bad(node, f"cannot `{op}` a {ta} and a {tb}")
            return ta, self._same_units(node, ua, ub)
        if op == "*":
            if ta == NUMBER and tb == NUMBER:
                return NUMBER, product_unit(ua, ub)
            if {ta, tb} == {NUMBER, VECTOR}:
                return VECTOR, product_unit(ua, ub)
            dot = " (use dot(a, b))" if ta == tb == VECTOR else ""
            return self._bad(node, f"cannot multiply a {ta} by a {tb}{dot}")
        if op == "/":
            if tb == NUMBER and ta in (NUMBER, VECTOR):
                return ta, product_unit(ua, ub, divide=True)
            return self._bad(node, f"cannot divide a {ta} by a {tb}")
        if ta != NUMBER or tb != NUMBER:  # % and ^
            return self._bad(node, f"`{op}` needs numbers, not a {ta} and a {tb}")
        if op == "%":
            return NUMBER, ua
        return NUMBER, None if ua is None else WEIGHTED

    def _bad(self, node: nodes.Node, message: str) -> Typed:
        self.report("TP105", message, node.span)
        return ANY, None

    def _same_units(self, node: nodes.Binary, ua: str | None, ub: str | None) -> str | None:
        """The unit of a sum or comparison of two units; TP106 when they are different."""
        if WEIGHTED in (ua, ub):
            return WEIGHTED
        if real_unit(ua) and real_unit(ub) and ua != ub:
            self.report(
                "TP106",
                f"`{node.op}` of {ua} and {ub}",
                node.span,
                "weight one side to make the units agree",
            )
        return ua or ub
