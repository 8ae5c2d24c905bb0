"""Formulas to Python expressions: names, operators, calls lowered as the vocabulary says, and
aggregates written out as plain loops before the statement that needs them.

Names in the generated code are the compiler's own: `L_<let>` for lets, `V_<value>` for
percept values, `T_<set>`/`P_<set>` for robot sets and their player numbers, `F_<function>`
for built-ins, `it<depth>` inside aggregates. User names appear only after the checker has
resolved them, numbers only as constants.
"""

from __future__ import annotations

import ast

from teamplay.engine.rules import Rules

from .. import nodes as tp
from ..check.kinds import Checked
from ..nodes import Span
from ..runtime.auction import CLAIM
from ..vocabulary import FUNCTIONS, INF, NUMBER, ROBOT, ROBOTS, VALUES, VECTOR, Function
from . import pyast as a
from .optimise import fold, is_one, nonzero_constant

_COMPARE = {"<": ast.Lt, "<=": ast.LtE, ">": ast.Gt, ">=": ast.GtE, "==": ast.Eq, "!=": ast.NotEq}
_ARITHMETIC = {"+": ast.Add, "-": ast.Sub, "*": ast.Mult}


class ExpressionCompiler:
    def __init__(self, checked: Checked, rules: Rules):
        self.checked = checked
        self.s = checked.strategy
        self.rules = rules
        self.used_values: set[str] = set()
        self.used_sets: set[str] = set()
        self.loop_depth = 0
        self.pending: list[ast.stmt] = []  # where hoisted aggregate loops go
        self.loops = 0
        self.inlined = 0  # small functions written out in place, each with its own temporaries
        self.listens = False  # whether the code reads teammates' broadcasts
        # names bound where they are compiled: a let-function's arguments and a behaviour's
        # parameters -> the local that holds the value (a robot set: the suffix of T_/P_)
        self.bound: list[dict[str, str]] = [{}]
        self.temps = 0
        self.sets = 0  # filtered robot sets (`where`) so far
        # memory formulas (prev, held_for, since): (slot, kind, statements, value, prev's
        # first value), inner ones first
        self.memory: list[tuple[int, str, list[ast.stmt], ast.expr, ast.expr]] = []
        self.roles = list(self.s.roles)
        # generated line numbers index this table of (file, line) of the formula, so a failure
        # at run time names the file the formula came from, base files included
        self.lines: list[tuple[str, int]] = [("", 0)]
        self._line_index: dict[tuple[str, int], int] = {}

    def line(self, span: Span) -> int:
        """The generated line number that stands for `span`'s file and line."""
        key = (span.path, span.line)
        index = self._line_index.get(key)
        if index is None:
            index = self._line_index[key] = len(self.lines)
            self.lines.append(key)
        return index

    # -------------------------------------------------------------- statements around formulas

    def capture(self, node: tp.Node) -> tuple[list[ast.stmt], ast.expr]:
        """An expression, and the statements that must run before it (hoisted aggregates)."""
        saved, self.pending = self.pending, []
        try:
            value = self.expr(node)
            return self.pending, value
        finally:
            self.pending = saved

    def assign_to(self, target: str, node: tp.Node) -> list[ast.stmt]:
        pre, value = self.capture(node)
        return [*pre, a.assign(target, value, self.line(node.span))]

    # -------------------------------------------------------------- expressions

    def expr(self, node: tp.Node) -> ast.expr:
        out = self._expr(node)
        out.lineno = self.line(node.span)
        out.col_offset = max(0, node.span.column - 1)
        return out

    def _expr(self, node: tp.Node) -> ast.expr:
        if isinstance(node, tp.Number):
            return a.const(float(node.value))
        if isinstance(node, tp.Boolean):
            return a.const(bool(node.value))
        if isinstance(node, tp.Name):
            return self._name(node)
        if isinstance(node, tp.Attribute):
            return self._attribute(node)
        if isinstance(node, tp.Vector):
            return a.call("complex", self.expr(node.x), self.expr(node.y))
        if isinstance(node, tp.Unary):
            op = ast.Not() if node.op == "not" else ast.USub()
            return ast.UnaryOp(op=op, operand=self.expr(node.operand))
        if isinstance(node, tp.Binary):
            return self._binary(node)
        if isinstance(node, tp.IfElse):
            return ast.IfExp(
                test=self.expr(node.condition),
                body=self.expr(node.then),
                orelse=self.expr(node.otherwise),
            )
        if isinstance(node, tp.Call):
            return self._call(node)
        if isinstance(node, tp.Bound):
            return self._bound(node)
        if isinstance(node, tp.Where):  # a set used where a value is (only inside calls)
            raise TypeError(node)  # pragma: no cover - aggregates take sets by robot_set
        raise TypeError(node)  # pragma: no cover - the checker let nothing else through

    def temp(self, prefix: str = "_t") -> str:
        self.temps += 1
        return f"{prefix}{self.temps}"

    def lookup(self, name: str) -> str | None:
        for scope in reversed(self.bound):
            if name in scope:
                return scope[name]
        return None

    def _bound(self, node: tp.Bound) -> ast.expr:
        """A let-function's argument, computed once into a local, then its body. A robot (`it`,
        or a parameter holding one) is bound with its player number, which `.player`, `.role`
        and its broadcasts read."""
        scope: dict[str, str] = {}
        if self.checked.types.get(id(node.value)) == ROBOTS:
            holder = self.robot_set(node.value)
        elif self._robot(node.value) is not None:
            holder, player = self._robot(node.value)  # type: ignore[misc]
            scope[f"{node.name}#player"] = player
        else:
            holder = self.temp()
            self.pending.append(a.assign(holder, self.expr(node.value), self.line(node.span)))
        scope[node.name] = holder
        self.bound.append(scope)
        try:
            return self.expr(node.body)
        finally:
            self.bound.pop()

    def _robot(self, node: tp.Node) -> tuple[str, str] | None:
        """(vector, player number) locals of a robot: the `it` of the innermost loop, or a
        parameter bound to one."""
        if not isinstance(node, tp.Name):
            return None
        if node.name == "it":
            depth = self.loop_depth - 1
            return f"it{depth}", f"it_pl{depth}"
        player = self.lookup(f"{node.name}#player")
        holder = self.lookup(node.name)
        return None if player is None or holder is None else (holder, player)

    def robot_set(self, node: tp.Node) -> str:
        """The suffix of the `T_`/`P_` locals holding a robot set: a built-in set, a bound
        one, a let-function giving one, or `set where condition` filtered into new locals."""
        if isinstance(node, tp.Name):
            held = self.lookup(node.name)
            if held is not None:
                return held
            self.used_sets.add(node.name)
            return node.name
        if isinstance(node, tp.Call):  # a let-function that gives a set
            expanded = self.checked.expanded[id(node)]
            return self.robot_set(expanded)
        if isinstance(node, tp.Bound):
            holder = (
                self.robot_set(node.value)
                if self.checked.types.get(id(node.value)) == ROBOTS
                else None
            )
            if holder is None:
                holder = self.temp()
                self.pending.append(a.assign(holder, self.expr(node.value), self.line(node.span)))
            self.bound.append({node.name: holder})
            try:
                return self.robot_set(node.body)
            finally:
                self.bound.pop()
        assert isinstance(node, tp.Where)
        base = self.robot_set(node.robots)
        self.sets += 1
        suffix = f"w{self.sets}"
        depth = self.loop_depth
        pre, test = self.per_robot(node.condition)
        keep = [
            ast.Expr(
                value=ast.Call(
                    func=a.part(a.name(f"T_{suffix}"), "append"),
                    args=[a.name(f"it{depth}")],
                    keywords=[],
                )
            ),
            ast.Expr(
                value=ast.Call(
                    func=a.part(a.name(f"P_{suffix}"), "append"),
                    args=[a.name(f"it_pl{depth}")],
                    keywords=[],
                )
            ),
        ]
        body: list[ast.stmt] = [*pre, ast.If(test=test, body=list(keep), orelse=[])]
        line = self.line(node.span)
        empty = ast.List(elts=[], ctx=ast.Load())
        self.pending.extend(
            [
                a.assign(f"T_{suffix}", empty, line),
                a.assign(f"P_{suffix}", ast.List(elts=[], ctx=ast.Load()), line),
                a.robot_loop(base, depth, body, numbered=True),
            ]
        )
        return suffix

    def _name(self, node: tp.Name) -> ast.expr:
        name = node.name
        held = self.lookup(name)
        if held is not None:
            return a.name(held)
        if name == "it":
            return a.name(f"it{self.loop_depth - 1}")
        if name in self.s.params:
            return a.const(self.s.params[name].value)
        if name in self.s.lets:
            return a.name(f"L_{name}")
        if name not in VALUES and name in self.s.roles:
            return a.const(self.roles.index(name))
        return self.value(name)

    def value(self, name: str) -> ast.expr:
        """A built-in value, from where its vocabulary entry says it comes."""
        source = VALUES[name].source
        if source.kind == "const":
            return a.const(complex(source.detail) if "j" in source.detail else float(source.detail))
        if source.kind == "rule":
            return a.const(float(getattr(self.rules, source.detail)))
        if source.kind == "context":
            return a.name(f"C_{source.detail}")
        if source.kind == "set":
            self.used_sets.add(name)
            return a.name(f"T_{name}")
        if source.kind == "state":
            return self._state_value(source.detail)
        self.used_values.add(name)
        return a.name(f"V_{name}")

    def _state_value(self, detail: str) -> ast.expr:
        """A value from the robot's memory (`dsl/runtime/state.py`)."""
        state = a.name("S")
        if detail == "current":
            return a.part(state, "current")
        if detail == "role_time":
            held = a.binop(a.part(a.name("p"), "step"), ast.Sub(), a.part(state, "since"))
            return a.binop(a.call("float", held), ast.Mult(), a.const(float(self.rules.step)))
        self.used_sets.add("opponents")
        if detail == "marked":
            return a.call("_marked", state, a.name("T_opponents"))
        assert detail == "marked_player"
        return a.call("float", a.part(state, "marked"))

    def _attribute(self, node: tp.Attribute) -> ast.expr:
        target = self.expr(node.target)
        if node.name == "x":
            return a.part(target, "real")
        if node.name == "y":
            return a.part(target, "imag")
        robot = self._robot(node.target)
        player = a.name(robot[1] if robot is not None else f"it_pl{self.loop_depth - 1}")
        if node.name == "player":
            return a.call("float", player)
        self.listens = True
        key = CLAIM if node.name == "role" else node.name
        return a.call("_heard", a.name("S"), player, a.const(key))

    def _binary(self, node: tp.Binary) -> ast.expr:
        left, right = self.expr(node.left), self.expr(node.right)
        op = node.op
        if op in ("and", "or"):
            return ast.BoolOp(op=ast.And() if op == "and" else ast.Or(), values=[left, right])
        if op in _COMPARE:
            return a.compare(left, _COMPARE[op](), right)
        if op == "/":
            if nonzero_constant(right):  # a literal, a param or a rule: no zero to guard
                return a.binop(left, ast.Div(), right)
            return a.call("_divide", left, right)
        if op == "%":
            return a.call("_modulo", left, right)
        if op == "^":
            if isinstance(node.right, tp.Number) and node.right.value == 2:
                return a.binop(left, ast.Mult(), self.expr(node.left))
            return a.call("_power", left, right)
        if op == "*" and self.checked.types.get(id(node)) == NUMBER:
            # a weight of 1 (a param at its default): x * 1.0 is x exactly for every float
            if is_one(left):
                return right
            if is_one(right):
                return left
        return a.binop(left, _ARITHMETIC[op](), right)

    # -------------------------------------------------------------- calls

    def _call(self, node: tp.Call) -> ast.expr:
        expanded = self.checked.expanded.get(id(node))
        if expanded is not None:  # a let-function: its formula, arguments bound
            return self.expr(expanded)
        fn = FUNCTIONS[node.function]
        if fn.memory is not None:
            return self._memory(fn, node)
        if fn.variadic:
            return a.call(f"F_{fn.name}", *[self.expr(arg) for arg in node.args])
        bound: dict[str, tp.Node] = dict(zip((p.name for p in fn.params), node.args))
        bound.update({k.name: k.value for k in node.keywords})
        if fn.aggregate:
            return self._aggregate(fn, bound)
        return self.lower(fn, bound)

    def lower(self, fn: Function, bound: dict[str, tp.Node]) -> ast.expr:
        """A call as the function's entry says: arguments (field points made absolute), then
        the inputs it needs; folded when constant, written out when it has a template."""
        args: list[ast.expr] = []
        for param in fn.params:
            if param.name in bound:
                arg = self.expr(bound[param.name])
            else:
                arg = self._default(param.default)
            if param.frame == "field":
                arg = a.binop(self.value("position"), ast.Add(), arg)
            args.append(arg)
        for need in fn.needs:
            kind, _, detail = need.partition(":")
            args.append(
                self.value(detail)
                if kind == "value"
                else a.const(float(getattr(self.rules, detail)))
            )
        result: ast.expr | None = None
        if fn.foldable and all(isinstance(arg, ast.Constant) for arg in args):
            assert fn.impl is not None
            result = fold(fn.impl, [arg.value for arg in args if isinstance(arg, ast.Constant)])
        if result is None and fn.inline is not None:
            self.inlined += 1
            result = fn.inline(f"_i{self.inlined}", *args)
        if result is None:
            result = a.call(f"F_{fn.name}", *args)
        if fn.frame == "field":
            result = a.binop(result, ast.Sub(), self.value("position"))
        return result

    def _memory(self, fn: Function, node: tp.Call) -> ast.expr:
        """prev / held_for / since: a slot of the robot's memory. `held_for` and `since` are
        worked out at the top of every step (`memory_reads`); `prev` reads its slot there and
        the step's value is kept at the end (`memory_writes`), whatever branch ran."""
        saved_pending, saved_depth = self.pending, self.loop_depth
        self.pending, self.loop_depth = [], 0
        try:
            value = self.expr(node.args[0])
            pre = self.pending
        finally:
            self.pending, self.loop_depth = saved_pending, saved_depth
        slot = len(self.memory)
        self.memory.append((slot, fn.memory or "", pre, value, self._zero(node.args[0])))
        return a.name(f"M{slot}")

    def _zero(self, node: tp.Node) -> ast.expr:
        """What `prev` gives at the first step: 0, the zero vector, or false."""
        kind = self.checked.types.get(id(node))
        if kind == "boolean":
            return a.const(False)
        return a.const(0j if kind in (VECTOR, ROBOT) else 0.0)

    def memory_reads(self) -> list[ast.stmt]:
        """The top of the step: each memory formula's value (`M<k>`), inner ones first."""
        out: list[ast.stmt] = []
        step, dt = a.part(a.name("p"), "step"), a.const(float(self.rules.step))
        for slot, kind, pre, value, zero in self.memory:
            if kind == "prev":
                read = a.call("_recall", a.name("S"), a.const(slot), zero)
                out.append(a.assign(f"M{slot}", read, 1))
            else:
                call = a.call(f"_{kind}", a.name("S"), a.const(slot), value, step, dt)
                out += [*pre, a.assign(f"M{slot}", call, 1)]
        return out

    def memory_writes(self) -> list[ast.stmt]:
        """The end of the step: what each `prev` keeps for the next."""
        out: list[ast.stmt] = []
        for slot, kind, pre, value, _ in self.memory:
            if kind == "prev":
                keep = a.call("_keep", a.name("S"), a.const(slot), value)
                out += [*pre, ast.Expr(value=keep)]
        return out

    def _default(self, default: object) -> ast.expr:
        if default == "me":
            return a.const(0j)
        if default == "none":
            return a.const(None)
        if default == "true":
            return a.const(True)
        assert isinstance(default, int | float)
        return a.const(float(default))

    # -------------------------------------------------------------- aggregates

    def _aggregate(self, fn: Function, bound: dict[str, tp.Node]) -> ast.expr:
        """An aggregate, hoisted into a plain loop before the statement that needs it.

        A loop costs a third of a generator expression. The loops reproduce the built-ins
        exactly: `min`/`max`/argmin keep the first extreme, `any`/`all` stop early, sums add
        left to right. Aggregates are pure, so computing one that a short-circuit would have
        skipped changes only the time taken.
        """
        set_name = self.robot_set(bound["robots"])
        per_robot = next(p for p in fn.params if p.per_robot)
        depth = self.loop_depth
        if per_robot.name in bound:
            inner_pre, inner = self.per_robot(bound[per_robot.name])
        else:
            inner_pre, inner = [], self._default(per_robot.default)
        self.loops += 1
        acc, value, best = f"_a{self.loops}", f"_v{self.loops}", f"_b{self.loops}"
        kind = fn.aggregate
        before: list[ast.stmt] = []
        body: list[ast.stmt] = list(inner_pre)
        after: list[ast.stmt] = []

        def set_to(target: str, expr: ast.expr) -> ast.Assign:
            return ast.Assign(targets=[a.store(target)], value=expr)

        def is_none(target: str) -> ast.Compare:
            return a.compare(a.name(target), ast.Is(), a.const(None))

        if kind == "count":
            before.append(set_to(acc, a.const(0.0)))
            add = ast.AugAssign(target=a.store(acc), op=ast.Add(), value=a.const(1.0))
            body.append(ast.If(test=inner, body=[add], orelse=[]))
        elif kind in ("any", "all"):
            found = kind == "any"
            before.append(set_to(acc, a.const(not found)))
            test = inner if found else ast.UnaryOp(op=ast.Not(), operand=inner)
            body.append(
                ast.If(test=test, body=[set_to(acc, a.const(found)), ast.Break()], orelse=[])
            )
        elif kind in ("min", "max", "argmin", "argmax"):
            better = ast.Lt() if kind in ("min", "argmin") else ast.Gt()
            arg = kind.startswith("arg")
            keep = best if arg else acc
            before.append(set_to(keep, a.const(None)))
            if arg:
                before.append(set_to(acc, a.const(0j)))
            body.append(set_to(value, inner))
            update: list[ast.stmt] = [set_to(keep, a.name(value))]
            if arg:
                update.append(set_to(acc, a.name(f"it{depth}")))
            test = ast.BoolOp(
                op=ast.Or(), values=[is_none(keep), a.compare(a.name(value), better, a.name(keep))]
            )
            body.append(ast.If(test=test, body=update, orelse=[]))
            if not arg:
                empty = a.const(INF if kind == "min" else -INF)
                after.append(ast.If(test=is_none(acc), body=[set_to(acc, empty)], orelse=[]))
        else:  # sum
            vector = self.checked.types.get(id(bound[per_robot.name])) in (VECTOR, ROBOT)
            before.append(set_to(acc, a.const(0j if vector else 0.0)))
            body.append(ast.AugAssign(target=a.store(acc), op=ast.Add(), value=inner))
        self.pending.extend([*before, a.robot_loop(set_name, depth, body), *after])
        return a.name(acc)

    def per_robot(self, node: tp.Node) -> tuple[list[ast.stmt], ast.expr]:
        """`node` with `it` bound to the robot of a loop one level deeper (see robot_loop)."""
        self.loop_depth += 1
        try:
            return self.capture(node)
        finally:
            self.loop_depth -= 1
