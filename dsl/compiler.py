"""Compile a checked strategy into controllers for the engine.

The checked AST is translated into a Python *AST* (never text) for one function
`step(percept, inbox, state)`, compiled once per strategy and rules. No user text reaches `eval`
or `exec`: names in the generated code are the compiler's own (`L_<let>`, `V_<value>`, runtime
helpers); user names appear only after the checker has resolved them, numbers only as constants.
Generated statements carry the strategy file's line numbers, so a failure at run time names the
file and line of the formula.
"""

from __future__ import annotations

import ast as py
import cmath
import copy
import itertools
import math
import traceback
from functools import lru_cache
from pathlib import Path

import numpy as np

from teamplay.engine.rules import Rules
from teamplay.learn.qlambda import Feature, QLambda, RobotLearner, Settings
from teamplay.util.errors import CompileError, ModelError, Place, StrategyRuntimeError

from . import ast as tp
from .checker import Checked
from .loader import AssignStep, Behaviour, Formula
from .native import native
from .vocabulary import FUNCTIONS, INF, NUMBER, ROBOTS, RUNTIME, VALUES, VECTOR, wrap

# ------------------------------------------------------------------ runtime helpers


def _heard(state, player, name):
    """A teammate's last broadcast value, or inf when it is unknown or older than `memory`."""
    entry = state.heard.get(player)
    if entry is None or state.step - entry[0] > state.memory_steps:
        return INF
    return entry[1].get(name, INF)


_BIG = 1e12  # an unknown (inf) cost in a team-profit sum: never chosen over a known one


def _keys(data, mates, state, robots):
    """A key list aligned with [me, *mates]: given as a list, or described by a tuple and worked
    out here, only when a step needs it: ("heard", name, mine) is my value of a broadcast let and
    each teammate's as last heard; ("dist", point) is each robot's sensed distance to a point."""
    if type(data) is not tuple:
        return data
    if data[0] == "dist":
        point = data[1]
        keys = [abs(point)]
        for m in robots:
            keys.append(abs(point - m))
        return keys
    name = data[1]
    keys = [data[2]]
    for q in mates:
        keys.append(_heard(state, q, name))
    return keys


def _cheapest(keys, everyone, free, below, previous, margin, me):
    """(the free robot with the lowest key below `below`, or none; whether some free teammate's
    key is known). Last step's winners get `margin` off; ties go to the lower player number."""
    best_q, best_k, known = None, 0.0, False
    for k, q in zip(keys, everyone):
        if q in free:
            if not known and k != INF and q != me:
                known = True
            if k < below:
                if q in previous:
                    k -= margin
                if best_q is None or k < best_k or (k == best_k and q < best_q):
                    best_q, best_k = q, k
    return (() if best_q is None else (best_q,)), known


def _assign(me, mates, steps, memory=None, state=None, robots=()):
    """Ordered assignment over this robot's view of the team; returns the index of my role.

    Each step is (kind, role, data, count, below, margin, fallback) over the robots not yet
    assigned: kind "players" gives `role` to the player numbers in `data`; "rest" to everyone
    left; "keys" to the `count` robots with the lowest keys (`data`, see `_keys`; `state` and the
    sensed teammates `robots` resolve it) below `below`, last step's winners of this step getting
    `margin` off (hysteresis); a robot whose key is unknown (inf: unheard, perhaps failed) cannot
    win, and when no free teammate's key is known the step ranks by the `fallback` keys (sensing)
    instead; "optimal" gives the roles in `role` to the robots whose costs (`data`, one key list
    per role) add up to the least. Ties go to the lower player number. `memory` keeps each
    step's winners. A robot that no step assigns takes the last step's role (a final "rest"
    step with role -1 hands the robots left to a `learn` step).
    """
    everyone = (me, *mates)
    free = set(everyone)
    mine = None
    last = 0
    for index, (kind, role, data, count, below, margin, fallback) in enumerate(steps):
        if not free:
            break
        if kind == "optimal":
            costs = [_keys(d, mates, state, robots) for d in data]
            chosen = _optimal(role, costs, everyone, free)
            if me in chosen and mine is None:
                mine = chosen[me]
            free.difference_update(chosen)
            last = role[-1]
            continue
        last = role
        if kind == "rest":  # everyone left
            if mine is None and me in free:
                mine = role
            free.clear()
            continue
        if kind == "players":
            winners = tuple(filter(free.__contains__, data))
        else:
            previous = memory.get(index, ()) if memory is not None and margin else ()
            if count == 1:  # the common case: the one cheapest, ties to the lower number
                data = _keys(data, mates, state, robots)
                winners, known = _cheapest(data, everyone, free, below, previous, margin, me)
                if not known and fallback is not None:  # I hear no free teammate: my radio is
                    data = _keys(fallback, mates, state, robots)  # out, decide by what I sense
                    winners, _ = _cheapest(data, everyone, free, below, previous, margin, me)
            else:
                data = _keys(data, mates, state, robots)
                if fallback is not None:
                    for k, q in zip(data, everyone):
                        if k != INF and q != me and q in free:
                            break
                    else:  # as above
                        data = _keys(fallback, mates, state, robots)
                ranked = sorted(
                    (k - margin if q in previous else k, q)
                    for k, q in zip(data, everyone)
                    if q in free and k < below
                )
                winners = tuple(q for _, q in ranked[:count])
            if memory is not None:
                memory[index] = winners
        if me in winners and mine is None:
            mine = role
        free.difference_update(winners)
    return last if mine is None else mine


def _optimal(roles, costs, everyone, free):
    """The injective roles-to-robots assignment of least total cost (the paper's team profit)."""
    position = {q: i for i, q in enumerate(everyone)}
    robots = sorted(free)
    size = min(len(roles), len(robots))
    best, best_cost = (), INF
    for chosen in itertools.permutations(robots, size):
        total = 0.0
        for r, q in enumerate(chosen):
            cost = costs[r][position[q]]
            total += cost if cost < _BIG else _BIG
        if total < best_cost:
            best, best_cost = chosen, total
    return {q: roles[r] for r, q in enumerate(best)}


def _t_align(v, then, heading, turn_rate):
    """|the turn| / turn_rate: from my heading to v, or from the direction of v to v→then."""
    if then is None:
        return abs(wrap(cmath.phase(v) - heading)) / turn_rate
    return abs(wrap(cmath.phase(then - v) - cmath.phase(v))) / turn_rate


class _State:
    __slots__ = ("heard", "step", "memory_steps", "role", "winners", "current", "learn")

    def __init__(self, memory_steps: int, role: int = 0):
        self.heard: dict[int, tuple[int, dict]] = {}
        self.step = 0
        self.memory_steps = memory_steps
        self.role = role  # the role, when the assignment is fixed by player number
        self.winners: dict[int, tuple[int, ...]] = {}  # each assign step's last winners
        self.current = role  # the role chosen at the last step
        self.learn = None  # a `learn` step: this robot's RobotLearner


# ------------------------------------------------------------------ code generation


def _name(id_: str) -> py.Name:
    return py.Name(id=id_, ctx=py.Load())


def _store(id_: str) -> py.Name:
    return py.Name(id=id_, ctx=py.Store())


def _call(func: str, *args: py.expr, **keywords: py.expr) -> py.Call:
    return py.Call(
        func=_name(func),
        args=list(args),
        keywords=[py.keyword(arg=k, value=v) for k, v in keywords.items()],
    )


def _const(value) -> py.Constant:
    return py.Constant(value=value)


def _robot_loop(set_name: str, depth: int, body: list[py.stmt]) -> py.For:
    """`for it<depth>, it_pl<depth> in zip(T_<set>, P_<set>): body`: each robot of a set, with
    its player number (what `it` and `it.<let>` read at that depth); `for it<depth> in T_<set>`
    when the body never reads the number."""
    number = f"it_pl{depth}"
    if not any(isinstance(n, py.Name) and n.id == number for b in body for n in py.walk(b)):
        return py.For(
            target=_store(f"it{depth}"), iter=_name(f"T_{set_name}"), body=body, orelse=[]
        )
    return py.For(
        target=py.Tuple(elts=[_store(f"it{depth}"), _store(number)], ctx=py.Store()),
        iter=_call("zip", _name(f"T_{set_name}"), _name(f"P_{set_name}")),
        body=body,
        orelse=[],
    )


def _assign_stmt(target: str, value: py.expr, line: int) -> py.Assign:
    node = py.Assign(targets=[_store(target)], value=value)
    node.lineno = line
    return node


class _Generator:
    def __init__(self, checked: Checked, rules: Rules):
        self.checked = checked
        self.s = checked.strategy
        self.rules = rules
        self.used_values: set[str] = set()
        self.used_sets: set[str] = set()
        self.loop_depth = 0
        self.tables = 0
        self.pending: list[py.stmt] | None = None  # where hoisted aggregate loops go
        self.loops = 0
        self.inlined = 0  # small functions written out in place, each with its own temporaries
        self.listens = False  # whether the code reads teammates' broadcasts
        self.player_used = False  # whether a formula reads `player`
        self.known = {**self.s.behaviours, **self.s.roles}

    # -------------------------------------------------------------- expressions

    def capture(self, node: tp.Node) -> tuple[list[py.stmt], py.expr]:
        """An expression, and the statements that must run before it (hoisted aggregates)."""
        saved, self.pending = self.pending, []
        try:
            value = self.expr(node)
            return self.pending, value
        finally:
            self.pending = saved

    def assign_to(self, target: str, node: tp.Node, line: int) -> list[py.stmt]:
        pre, value = self.capture(node)
        return [*pre, _assign_stmt(target, value, line)]

    def expr(self, node: tp.Node) -> py.expr:
        out = self._expr(node)
        out.lineno = node.span.line
        out.col_offset = max(0, node.span.column - 1)
        return out

    def _expr(self, node):
        if isinstance(node, tp.Number):
            return _const(float(node.value))
        if isinstance(node, tp.Boolean):
            return _const(bool(node.value))
        if isinstance(node, tp.Name):
            return self._name(node)
        if isinstance(node, tp.Attribute):
            target = self.expr(node.target)
            if node.name == "x":
                return py.Attribute(value=target, attr="real", ctx=py.Load())
            if node.name == "y":
                return py.Attribute(value=target, attr="imag", ctx=py.Load())
            player = _name(f"it_pl{self.loop_depth - 1}")
            if node.name == "player":
                return _call("float", player)
            self.listens = True
            return _call("_heard", _name("S"), player, _const(node.name))
        if isinstance(node, tp.Vector):
            return _call("complex", self.expr(node.x), self.expr(node.y))
        if isinstance(node, tp.Unary):
            op = py.Not() if node.op == "not" else py.USub()
            return py.UnaryOp(op=op, operand=self.expr(node.operand))
        if isinstance(node, tp.Binary):
            return self._binary(node)
        if isinstance(node, tp.IfElse):
            return py.IfExp(
                test=self.expr(node.condition),
                body=self.expr(node.then),
                orelse=self.expr(node.otherwise),
            )
        if isinstance(node, tp.Call):
            return self._call(node)
        raise TypeError(node)  # pragma: no cover

    def _name(self, node: tp.Name):
        name = node.name
        if name == "it":
            return _name(f"it{self.loop_depth - 1}")
        if name in self.s.params:
            return _const(self.s.params[name].value)
        if name in self.s.lets:
            return _name(f"L_{name}")
        value = VALUES[name]
        if name == "player":
            self.player_used = True
        kind, _, detail = value.source.partition(":")
        if kind == "const":
            return _const(complex(detail) if "j" in detail else float(detail))
        if kind == "rule":
            return _const(float(getattr(self.rules, detail)))
        if value.type == ROBOTS:
            self.used_sets.add(name)
            return _name(f"T_{name}")
        self.used_values.add(name)
        return _name(f"V_{name}")

    def _binary(self, node: tp.Binary):
        left, right = self.expr(node.left), self.expr(node.right)
        op = node.op
        if op in ("and", "or"):
            return py.BoolOp(op=py.And() if op == "and" else py.Or(), values=[left, right])
        compare = {"<": py.Lt, "<=": py.LtE, ">": py.Gt, ">=": py.GtE, "==": py.Eq, "!=": py.NotEq}
        if op in compare:
            return py.Compare(left=left, ops=[compare[op]()], comparators=[right])
        if op == "/":
            if _nonzero_constant(right):  # a literal, a param or a rule: no zero to guard
                return py.BinOp(left=left, op=py.Div(), right=right)
            return _call("_divide", left, right)
        if op == "%":
            return _call("_modulo", left, right)
        if op == "^":
            if isinstance(node.right, tp.Number) and node.right.value == 2:
                return py.BinOp(left=left, op=py.Mult(), right=self.expr(node.left))
            return _call("_power", left, right)
        if op == "*" and self.checked.types.get(id(node)) == NUMBER:
            # a weight of 1 (a param at its default): x * 1.0 is x exactly for every float
            if _is_one(left):
                return right
            if _is_one(right):
                return left
        ops = {"+": py.Add, "-": py.Sub, "*": py.Mult}
        return py.BinOp(left=left, op=ops[op](), right=right)

    def _call(self, node: tp.Call):
        fn = FUNCTIONS[node.function]
        if fn.variadic:
            return _call(fn.name, *[self.expr(a) for a in node.args])
        bound: dict[str, tp.Node] = dict(zip((p.name for p in fn.params), node.args))
        bound.update({k.name: k.value for k in node.keywords})
        if fn.aggregate:
            return self._aggregate(fn, bound)
        args: dict[str, py.expr] = {}
        for param in fn.params:
            if param.name in bound:
                args[param.name] = self.expr(bound[param.name])
            else:
                args[param.name] = self._default(param.default)
        r = self.rules
        a = list(args.values())
        name = fn.name
        if name == "spot":
            self.used_values.add("position")
            return py.BinOp(
                left=_call(
                    "complex", py.BinOp(left=_name("C_attack"), op=py.Mult(), right=a[0]), a[1]
                ),
                op=py.Sub(),
                right=_name("V_position"),
            )
        if name == "at":
            self.used_values.add("position")
            return py.BinOp(
                left=_call("complex", a[0], a[1]), op=py.Sub(), right=_name("V_position")
            )
        if name == "field_point":
            self.used_values.add("position")
            return py.BinOp(left=_name("V_position"), op=py.Add(), right=a[0])
        if name == "t_dist":
            return py.BinOp(left=_call("abs", a[0]), op=py.Div(), right=_const(r.robot_speed))
        if name == "t_align":
            self.used_values.add("heading")
            return _call("_t_align", a[0], a[1], _name("V_heading"), _const(r.robot_turn_rate))
        if name == "clearance":
            return _call(
                "_clearance", a[0], a[1], a[2], _const(r.robot_radius), _const(r.field_length)
            )
        if name == "closest":
            return _call("_closest", a[0], a[1])
        if name == "cell":
            self.used_values.add("position")
            where = py.BinOp(left=_name("V_position"), op=py.Add(), right=a[0])
            return _call(
                "_cell", where, _name("C_attack"), _const(r.half_length), _const(r.half_width)
            )
        if name == "free_direction":
            return _call("_free_direction", *a, _const(r.robot_radius))
        if name == "avoid":
            return _call("_avoid", *a, _const(r.robot_radius))
        if name == "walls":
            self.used_values.add("position")
            return _call(
                "_walls", _name("V_position"), a[0], _const(r.half_length), _const(r.half_width)
            )
        if name == "dist":
            return _call("abs", a[0])
        if all(isinstance(arg, py.Constant) for arg in a):
            folded = _fold(fn.impl, [arg.value for arg in a])
            if folded is not None:
                return folded
        if name in _INLINE:
            self.inlined += 1
            return _INLINE[name](f"_i{self.inlined}", *a)
        return _call(f"F_{name}", *a)

    def _default(self, default):
        if default == "me":
            return _const(0j)
        if default == "none":
            return _const(None)
        if default == "true":
            return _const(True)
        return _const(float(default))

    def _aggregate(self, fn, bound):
        """An aggregate, hoisted into a plain loop before the statement that needs it.

        A loop costs a third of a generator expression. The loops reproduce the built-ins
        exactly: `min`/`max`/argmin keep the first extreme, `any`/`all` stop early, sums add
        left to right. Aggregates are pure, so computing one that a short-circuit would have
        skipped changes only the time taken.
        """
        robots = bound["robots"]
        set_name = self.checked.sets[id(robots)]
        self.used_sets.add(set_name)
        per_robot = next(p for p in fn.params if p.per_robot)
        depth = self.loop_depth
        if per_robot.name in bound:
            inner_pre, inner = self._per_robot(bound[per_robot.name])
        else:
            inner_pre, inner = [], self._default(per_robot.default)
        self.loops += 1
        acc, value, best = f"_a{self.loops}", f"_v{self.loops}", f"_b{self.loops}"
        kind = fn.aggregate
        before: list[py.stmt] = []
        body: list[py.stmt] = list(inner_pre)
        after: list[py.stmt] = []

        def assign(name, expr):
            return py.Assign(targets=[_store(name)], value=expr)

        def is_none(name):
            return py.Compare(left=_name(name), ops=[py.Is()], comparators=[_const(None)])

        if kind == "count":
            before.append(assign(acc, _const(0.0)))
            body.append(
                py.If(
                    test=inner,
                    body=[py.AugAssign(target=_store(acc), op=py.Add(), value=_const(1.0))],
                    orelse=[],
                )
            )
        elif kind in ("any", "all"):
            found = kind == "any"
            before.append(assign(acc, _const(not found)))
            test = inner if found else py.UnaryOp(op=py.Not(), operand=inner)
            body.append(py.If(test=test, body=[assign(acc, _const(found)), py.Break()], orelse=[]))
        elif kind in ("min", "max", "argmin", "argmax"):
            better = py.Lt() if kind in ("min", "argmin") else py.Gt()
            keep = best if kind.startswith("arg") else acc
            before.append(assign(keep, _const(None)))
            if kind.startswith("arg"):
                before.append(assign(acc, _const(0j)))
            body.append(assign(value, inner))
            update = [assign(keep, _name(value))]
            if kind.startswith("arg"):
                update.append(assign(acc, _name(f"it{depth}")))
            test = py.BoolOp(
                op=py.Or(),
                values=[
                    is_none(keep),
                    py.Compare(left=_name(value), ops=[better], comparators=[_name(keep)]),
                ],
            )
            body.append(py.If(test=test, body=update, orelse=[]))
            if not kind.startswith("arg"):
                empty = _const(INF if kind == "min" else -INF)
                after.append(py.If(test=is_none(acc), body=[assign(acc, empty)], orelse=[]))
        else:  # sum
            vector = self.checked.types.get(id(bound[per_robot.name])) in (VECTOR, "robot")
            before.append(assign(acc, _const(0j if vector else 0.0)))
            body.append(py.AugAssign(target=_store(acc), op=py.Add(), value=inner))
        self.pending.extend([*before, _robot_loop(set_name, depth, body), *after])
        return _name(acc)

    def _per_robot(self, node: tp.Node) -> tuple[list[py.stmt], py.expr]:
        """`node` with `it` bound to the robot of a loop one level deeper (see _robot_loop)."""
        self.loop_depth += 1
        try:
            return self.capture(node)
        finally:
            self.loop_depth -= 1

    # -------------------------------------------------------------- behaviours

    def behaviour(self, b: Behaviour) -> list[py.stmt]:
        if b.use is None and not b.select and b.table_state is None:
            return self._motor(b)
        body = self._composite(b)
        # `speed` and `kick` beside use/select/table override what the chosen behaviour says
        if b.speed is not None:
            body += self.assign_to("SP", b.speed.node, b.speed.origin.line)
        if b.kick is not None:
            body += self.assign_to("K", b.kick.node, b.kick.origin.line)
        return body

    def _composite(self, b: Behaviour) -> list[py.stmt]:
        if b.use is not None:
            return self.behaviour(self.known[b.use.name])
        if b.select:
            return self._select(b.select)
        index_name = f"IDX{self.tables}"
        self.tables += 1
        line = b.table_state.origin.line
        pre, state = self.capture(b.table_state.node)
        index = _call("_clamp_index", state, _const(len(b.table_actions) - 1))
        chain: list[py.stmt] = self.behaviour(self.known[b.table_actions[-1].name])
        for i in range(len(b.table_actions) - 2, -1, -1):
            test = py.Compare(left=_name(index_name), ops=[py.Eq()], comparators=[_const(i)])
            chain = [
                py.If(
                    test=test,
                    body=self.behaviour(self.known[b.table_actions[i].name]),
                    orelse=chain,
                )
            ]
        return [*pre, _assign_stmt(index_name, index, line), *chain]

    def _select(self, cases) -> list[py.stmt]:
        (when, case), rest = cases[0], cases[1:]
        body = self.behaviour(case)
        if when is None:
            return body
        orelse = self._select(rest) if rest else self._idle()
        pre, test = self.capture(when.node)
        node = py.If(test=test, body=body, orelse=orelse)
        node.lineno = when.origin.line
        return [*pre, node]

    def _idle(self) -> list[py.stmt]:
        self.used_values.add("heading")
        return [
            _assign_stmt("H", _name("V_heading"), 1),
            _assign_stmt("SP", _const(0.0), 1),
            _assign_stmt("K", _const(False), 1),
        ]

    def _motor(self, b: Behaviour) -> list[py.stmt]:
        out: list[py.stmt] = []
        self.used_values.add("heading")
        if b.move is not None:
            line = b.move.origin.line
            out += self.assign_to("M", b.move.node, line)
            heading = py.IfExp(
                test=_name("M"), body=_call("_phase", _name("M")), orelse=_name("V_heading")
            )
            out.append(_assign_stmt("H", heading, line))
            if b.speed is not None:
                out += self.assign_to("SP", b.speed.node, b.speed.origin.line)
            else:
                speed = _call("min", _const(1.0), _call("abs", _name("M")))
                out.append(_assign_stmt("SP", speed, line))
        else:
            assert b.heading is not None
            out += self.assign_to("H", b.heading.node, b.heading.origin.line)
            if b.speed is not None:
                out += self.assign_to("SP", b.speed.node, b.speed.origin.line)
            else:
                out.append(_assign_stmt("SP", _const(1.0), b.heading.origin.line))
        if b.kick is not None:
            out += self.assign_to("K", b.kick.node, b.kick.origin.line)
        else:
            out.append(_assign_stmt("K", _const(False), b.place.line))
        return out

    # -------------------------------------------------------------- assignment

    def static_steps(self) -> tuple | None:
        """The assignment as data when it depends on player numbers alone, else None."""
        roles = list(self.s.roles)
        if any(step.mode not in ("player", "rest") for step in self.s.assign):
            return None
        return tuple(
            (
                "players" if step.mode == "player" else "rest",
                roles.index(step.role.name),
                tuple(step.players),
                step.count or 10**6,
                INF,
                0.0,
                None,
            )
            for step in self.s.assign
        )

    def assignment(self) -> list[py.stmt]:
        roles = list(self.s.roles)
        if len(roles) == 1:
            return []  # one role: nothing to decide
        if self.static_steps() is not None:  # fixed by player number: decided once, at start
            node = py.Attribute(value=_name("S"), attr="role", ctx=py.Load())
            return [_assign_stmt("ROLE", node, self.s.assign[0].place.line)]
        self.used_values.add("player")
        body: list[py.stmt] = []
        ordered = self.s.assign
        learn = ordered[-1] if ordered[-1].mode == "learn" else None
        if learn is not None:
            ordered = ordered[:-1]
        steps = [self._step(k, step, roles, body) for k, step in enumerate(ordered)]
        if learn is not None:  # the robots left go to the learner: role -1
            steps.append(
                py.Tuple(
                    elts=[_const(v) for v in ("rest", -1, None, 10**6, INF, 0.0, None)],
                    ctx=py.Load(),
                )
            )
        memory = py.Attribute(value=_name("S"), attr="winners", ctx=py.Load())
        self.used_sets.add("teammates")
        call = _call(
            "_assign",
            _name("V_player_int"),
            _name("P_teammates"),
            py.Tuple(elts=steps, ctx=py.Load()),
            memory,
            _name("S"),
            _name("T_teammates"),
        )
        line = self.s.assign[0].place.line
        body.append(_assign_stmt("ROLE", call, line))
        if learn is not None:
            body.append(self._learn(learn))
        return body

    def _learn(self, step: AssignStep) -> py.stmt:
        """`if ROLE == -1`: the learner's role, decided anew when a decision is due."""
        learn = step.learn
        line = step.place.line
        robot = py.Attribute(value=_name("S"), attr="learn", ctx=py.Load())
        now = py.Attribute(value=_name("p"), attr="step", ctx=py.Load())
        decide: list[py.stmt] = []
        values: list[py.expr] = []
        for k, feature in enumerate(learn.state):
            if feature.each is None:
                pre, value = self.capture(feature.formula.node)
                decide += pre
                values.append(value)
                continue
            set_name = feature.each.name
            self.used_sets.add(set_name)
            depth = self.loop_depth
            inner_pre, inner = self._per_robot(feature.formula.node)
            items = f"_each{k}"
            decide.append(_assign_stmt(items, py.List(elts=[], ctx=py.Load()), line))
            append = py.Expr(
                value=py.Call(
                    func=py.Attribute(value=_name(items), attr="append", ctx=py.Load()),
                    args=[inner],
                    keywords=[],
                )
            )
            decide.append(_robot_loop(set_name, depth, [*inner_pre, append]))
            values.append(py.Starred(value=_name(items), ctx=py.Load()))
        shaping: py.expr = _const(0.0)
        if learn.shaping is not None:
            pre, shaping = self.capture(learn.shaping.node)
            decide += pre
        state = py.Tuple(elts=values, ctx=py.Load())
        chosen = py.Call(
            func=py.Attribute(value=robot, attr="decide", ctx=py.Load()),
            args=[now, state, _call("float", shaping)],
            keywords=[],
        )
        decide.append(_assign_stmt("ROLE", chosen, line))
        due = py.Call(
            func=py.Attribute(value=robot, attr="due", ctx=py.Load()), args=[now], keywords=[]
        )
        keep = _assign_stmt("ROLE", py.Attribute(value=robot, attr="role", ctx=py.Load()), line)
        test = py.Compare(left=_name("ROLE"), ops=[py.Eq()], comparators=[_const(-1)])
        return py.If(test=test, body=[py.If(test=due, body=decide, orelse=[keep])], orelse=[])

    def goals(self) -> list[py.stmt]:
        """With a `learn` step: a goal ends this robot's episode (`p.just_scored` is ±1)."""
        if not self.s.assign or self.s.assign[-1].mode != "learn":
            return []
        scored = py.Attribute(value=_name("p"), attr="just_scored", ctx=py.Load())
        robot = py.Attribute(value=_name("S"), attr="learn", ctx=py.Load())
        call = py.Call(
            func=py.Attribute(value=robot, attr="goal", ctx=py.Load()), args=[scored], keywords=[]
        )
        return [py.If(test=scored, body=[py.Expr(value=call)], orelse=[])]

    def _keys(self, name: str) -> py.expr:
        """("heard", name, my value): my broadcast let and each teammate's as last heard."""
        self.listens = True
        return py.Tuple(elts=[_const("heard"), _const(name), _name(f"L_{name}")], ctx=py.Load())

    def _step(self, k: int, step: AssignStep, roles: list[str], body: list[py.stmt]) -> py.expr:
        if step.mode == "optimal":
            role_indexes = py.Tuple(
                elts=[_const(roles.index(r.name)) for r, _ in step.optimal], ctx=py.Load()
            )
            costs = py.Tuple(elts=[self._keys(c.name) for _, c in step.optimal], ctx=py.Load())
            return py.Tuple(
                elts=[
                    _const("optimal"),
                    role_indexes,
                    costs,
                    _const(0),
                    _const(INF),
                    _const(0.0),
                    _const(None),
                ],
                ctx=py.Load(),
            )
        role = _const(roles.index(step.role.name))
        count = _const(
            step.count
            if step.count is not None
            else (1 if step.mode in ("closest", "lowest") else 10**6)
        )
        below = margin = None
        if step.below is not None:
            pre, below = self.capture(step.below.node)
            body += pre
        if step.hysteresis is not None:
            pre, margin = self.capture(step.hysteresis.node)
            body += pre
        below = below or _const(INF)
        margin = margin or _const(0.0)
        if step.mode == "player":
            kind, data = "players", py.Tuple(elts=[_const(q) for q in step.players], ctx=py.Load())
        elif step.mode == "rest":
            kind, data = "rest", _const(None)
        elif step.mode == "closest":
            kind, data = "keys", self._distances(f"E{k}", step.key, body)
        else:
            kind, data = "keys", self._keys(step.lowest.name)
        fallback: py.expr = _const(None)
        if step.fallback is not None:
            fallback = self._distances(f"F{k}", step.fallback, body)
        return py.Tuple(
            elts=[_const(kind), role, data, count, below, margin, fallback], ctx=py.Load()
        )

    def _distances(self, local: str, point: Formula, body: list[py.stmt]) -> py.expr:
        """("dist", point): each robot's distance to a point, by sensing."""
        self.used_sets.add("teammates")
        body += self.assign_to(local, point.node, point.origin.line)
        return py.Tuple(elts=[_const("dist"), _name(local)], ctx=py.Load())

    # -------------------------------------------------------------- the function

    def function(self, lets_only: bool = False) -> py.Module:
        """`step(p, inbox, S, C_attack)`: a command; with `lets_only`, a dict of every let."""
        s = self.s
        lets: list[list[py.stmt]] = []
        for name in self.checked.let_order:
            let = s.lets[name]
            lets.append(self.assign_to(f"L_{name}", let.formula.node, let.formula.origin.line))
        if lets_only:
            values = py.Dict(
                keys=[_const(n) for n in self.checked.let_order],
                values=[_name(f"L_{n}") for n in self.checked.let_order],
            )
            flat = [statement for statements in lets for statement in statements]
            body = [*flat, py.Return(value=values)]
            return self._module(_prune(self._prologue(), body), body)
        assign = self.assignment()
        roles = list(s.roles.values())
        dispatch: list[py.stmt] = self.behaviour(roles[-1])
        for i in range(len(roles) - 2, -1, -1):
            test = py.Compare(left=_name("ROLE"), ops=[py.Eq()], comparators=[_const(i)])
            dispatch = [py.If(test=test, body=self.behaviour(roles[i]), orelse=dispatch)]
        message: py.expr = _const(None)
        if s.broadcast:
            message = py.Dict(
                keys=[_const(b.name) for b in s.broadcast],
                values=[_name(f"L_{b.name}") for b in s.broadcast],
            )
        record = py.Assign(
            targets=[py.Attribute(value=_name("S"), attr="current", ctx=py.Store())],
            value=_name("ROLE") if len(roles) > 1 else _const(0),
        )
        ret = py.Return(
            value=py.Tuple(elts=[_name("H"), _name("SP"), _name("K"), message], ctx=py.Load())
        )
        let_statements = {name: stmt for name, stmt in zip(self.checked.let_order, lets)}
        body = _place_lets([*self.goals(), *assign, *dispatch, record, ret], let_statements, set())
        return self._module(_prune(self._prologue(), body), body)

    def _prologue(self) -> list[py.stmt]:
        """Fetch from the percept only what the generated body uses (known once it is built)."""
        if "others" in self.used_sets:
            self.used_sets.update(("teammates", "opponents"))
        prologue: list[py.stmt] = []
        if self.listens:
            prologue.append(
                _assign_stmt("_", _call("_listen", _name("S"), _name("p"), _name("inbox")), 1)
            )
        for name in sorted(self.used_values):
            if name == "ball":  # the engine's complex form of the sensed vector
                value = py.Attribute(value=_name("p"), attr="ball_z", ctx=py.Load())
            elif name in ("own_goal", "opp_goal", "position"):
                value = py.Attribute(value=_name("p"), attr=f"{name}_z", ctx=py.Load())
            elif name in ("heading", "time", "can_kick"):
                value = py.Attribute(value=_name("p"), attr=name, ctx=py.Load())
            elif name == "attack":
                value = _name("C_attack")
            elif name == "player":
                value = _call("float", py.Attribute(value=_name("p"), attr="player", ctx=py.Load()))
                prologue.append(
                    _assign_stmt(
                        "V_player_int",
                        py.Attribute(value=_name("p"), attr="player", ctx=py.Load()),
                        1,
                    )
                )
                if not self.player_used:
                    continue
            else:
                value = _call("float", py.Attribute(value=_name("p"), attr=name, ctx=py.Load()))
            prologue.append(_assign_stmt(f"V_{name}", value, 1))
        prologue.append(
            _assign_stmt(
                "P_teammates",
                py.Attribute(value=_name("p"), attr="teammate_players", ctx=py.Load()),
                1,
            )
        )
        if "teammates" in self.used_sets:
            prologue.append(
                _assign_stmt(
                    "T_teammates",
                    py.Attribute(value=_name("p"), attr="teammates_z", ctx=py.Load()),
                    1,
                )
            )
        if "opponents" in self.used_sets:
            prologue.append(
                _assign_stmt(
                    "T_opponents",
                    py.Attribute(value=_name("p"), attr="opponents_z", ctx=py.Load()),
                    1,
                )
            )
            prologue.append(
                _assign_stmt("P_opponents", _const(tuple(range(self.rules.team_size))), 1)
            )
        if "others" in self.used_sets:
            others = py.BinOp(left=_name("T_teammates"), op=py.Add(), right=_name("T_opponents"))
            prologue.append(_assign_stmt("T_others", others, 1))
            players = py.BinOp(
                left=_call("tuple", _name("P_teammates")), op=py.Add(), right=_name("P_opponents")
            )
            prologue.append(_assign_stmt("P_others", players, 1))
        return prologue

    def _module(self, prologue: list[py.stmt], body: list[py.stmt]) -> py.Module:
        fn = py.FunctionDef(
            name="step",
            args=py.arguments(
                posonlyargs=[],
                args=[
                    py.arg(arg="p"),
                    py.arg(arg="inbox"),
                    py.arg(arg="S"),
                    py.arg(arg="C_attack"),
                ],
                kwonlyargs=[],
                kw_defaults=[],
                defaults=[],
            ),
            body=[*prologue, *body],
            decorator_list=[],
            returns=None,
            type_params=[],
        )
        fn.lineno = 1
        module = py.fix_missing_locations(py.Module(body=[fn], type_ignores=[]))
        for node in py.walk(module):  # children placed after their parent's start line
            if hasattr(node, "lineno") and node.end_lineno < node.lineno:
                node.end_lineno = node.lineno
            if (
                hasattr(node, "lineno")
                and node.end_lineno == node.lineno
                and (node.end_col_offset < node.col_offset)
            ):
                node.end_col_offset = node.col_offset
        return module


def _bind(name: str, value: py.expr) -> tuple[py.expr, py.expr]:
    """(the first use of a value, each later use): `(name := value)`, then `name`; a plain
    name or constant is used as it is."""
    if isinstance(value, (py.Name, py.Constant)):
        return value, value
    return py.NamedExpr(target=_store(name), value=value), _name(name)


def _part(value: py.expr, part: str) -> py.Attribute:
    return py.Attribute(value=value, attr=part, ctx=py.Load())


def _inline_unit(t: str, v: py.expr) -> py.expr:
    """`u / d if (d := abs(u)) > 0.0 else 0j`: unit_vector written out."""
    first, u = _bind(f"{t}u", v)
    length = py.NamedExpr(target=_store(f"{t}d"), value=_call("abs", first))
    return py.IfExp(
        test=py.Compare(left=length, ops=[py.Gt()], comparators=[_const(0.0)]),
        body=py.BinOp(left=u, op=py.Div(), right=_name(f"{t}d")),
        orelse=_const(0j),
    )


def _inline_inverse_square(t: str, v: py.expr, strength: py.expr) -> py.expr:
    """`0j if (d2 := u.real * u.real + u.imag * u.imag) == 0.0 else u / sqrt(d2) *
    (strength / d2)`, as the built-in."""
    first, u = _bind(f"{t}u", v)
    squares = py.BinOp(
        left=py.BinOp(left=_part(first, "real"), op=py.Mult(), right=_part(u, "real")),
        op=py.Add(),
        right=py.BinOp(left=_part(u, "imag"), op=py.Mult(), right=_part(u, "imag")),
    )
    d2 = py.NamedExpr(target=_store(f"{t}d"), value=squares)
    scaled = py.BinOp(
        left=py.BinOp(left=u, op=py.Div(), right=_call("_sqrt", _name(f"{t}d"))),
        op=py.Mult(),
        right=py.BinOp(left=strength, op=py.Div(), right=_name(f"{t}d")),
    )
    return py.IfExp(
        test=py.Compare(left=d2, ops=[py.Eq()], comparators=[_const(0.0)]),
        body=_const(0j),
        orelse=scaled,
    )


def _inline_dot(t: str, a: py.expr, b: py.expr) -> py.expr:
    """`a.real * b.real + a.imag * b.imag`."""
    a_first, a_later = _bind(f"{t}a", a)
    b_first, b_later = _bind(f"{t}b", b)
    return py.BinOp(
        left=py.BinOp(left=_part(a_first, "real"), op=py.Mult(), right=_part(b_first, "real")),
        op=py.Add(),
        right=py.BinOp(left=_part(a_later, "imag"), op=py.Mult(), right=_part(b_later, "imag")),
    )


def _inline_behind(t: str, point: py.expr, target: py.expr, distance: py.expr) -> py.expr:
    """`point + distance * unit(point - target)`."""
    first, later = _bind(f"{t}p", point)
    away = py.BinOp(left=later, op=py.Sub(), right=target)
    return py.BinOp(
        left=first,
        op=py.Add(),
        right=py.BinOp(left=distance, op=py.Mult(), right=_inline_unit(t, away)),
    )


def _inline_angle_between(t: str, a: py.expr, b: py.expr) -> py.expr:
    """`abs(wrap(phase(b) - phase(a)))`."""
    difference = py.BinOp(left=_call("_phase", b), op=py.Sub(), right=_call("_phase", a))
    return _call("abs", _call("_wrap", difference))


# Small pure built-ins the compiler writes out in place of a call (the call costs more than
# the body): each template does exactly the operations of the built-in's implementation, so
# the values are the same bit for bit. `t` names the site's temporaries.
_INLINE = {
    "unit": _inline_unit,
    "toward": _inline_unit,
    "inverse_square": _inline_inverse_square,
    "dot": _inline_dot,
    "angle_between": _inline_angle_between,
    "behind": _inline_behind,
}


def _nonzero_constant(node: py.expr) -> bool:
    return isinstance(node, py.Constant) and type(node.value) is float and node.value != 0.0


def _is_one(node: py.expr) -> bool:
    return isinstance(node, py.Constant) and type(node.value) is float and node.value == 1.0


def _fold(impl, values: list) -> py.Constant | None:
    """A pure function of constants, computed once here: the value it would give every step."""
    if any(type(v) not in (float, complex, bool) for v in values):
        return None
    try:
        value = impl(*values)
    except (ArithmeticError, ValueError):
        return None
    return _const(value) if type(value) in (float, complex, bool) else None


def _prune(prologue: list[py.stmt], body: list[py.stmt]) -> list[py.stmt]:
    """The prologue without the percept fetches that neither the body nor a kept fetch reads."""
    read = {n.id for statement in body for n in py.walk(statement) if isinstance(n, py.Name)}
    kept: list[py.stmt] = []
    for statement in reversed(prologue):
        target = statement.targets[0]
        if isinstance(target, py.Name) and target.id != "_" and target.id not in read:
            continue
        read.update(n.id for n in py.walk(statement.value) if isinstance(n, py.Name))
        kept.append(statement)
    return kept[::-1]


def _let_names(node: py.AST) -> set[str]:
    return {n.id[2:] for n in py.walk(node) if isinstance(n, py.Name) and n.id.startswith("L_")}


def _place_lets(
    statements: list[py.stmt], lets: dict[str, list[py.stmt]], available: set[str]
) -> list[py.stmt]:
    """Compute each let just before the first statement on each path that needs it.

    Lets are pure, so computing one later (or not at all, on a path that never reads it) changes
    nothing but the time taken: a behaviour's lets cost nothing while another behaviour runs.
    `lets` maps names to the statements that compute them, in dependency order.
    """
    out: list[py.stmt] = []
    available = set(available)
    for statement in statements:
        own = statement.test if isinstance(statement, py.If) else statement
        wanted = _let_names(own)
        closure: set[str] = set()
        while wanted - closure:  # a let's own inputs come first
            name = (wanted - closure).pop()
            closure.add(name)
            for part in lets[name]:
                wanted |= _let_names(part)
        for name in lets:  # dependency order
            if name in closure and name not in available:
                out.extend(copy.deepcopy(lets[name]))
                available.add(name)
        if isinstance(statement, py.If):
            statement.body = _place_lets(statement.body, lets, available)
            statement.orelse = _place_lets(statement.orelse, lets, available)
        out.append(statement)
    return out


def _listen(state, percept, inbox):
    step = state.step = percept.step
    heard = state.heard
    for player, message in inbox.items():
        heard[player] = (step, message)


def _clamp_index(value, top):
    """A table index: rounded down, clamped to the table, 0 for nan."""
    if value != value:
        return 0
    return 0 if value < 0 else top if value >= top else int(value)


_NAMESPACE = {
    **{f"F_{name}": fn.impl for name, fn in FUNCTIONS.items() if fn.impl is not None},
    "_divide": RUNTIME["divide"],
    "_modulo": RUNTIME["modulo"],
    "_power": RUNTIME["power"],
    "_avoid": RUNTIME["avoid"],
    "_walls": RUNTIME["walls"],
    "_clearance": RUNTIME["clearance"],
    "_closest": RUNTIME["closest"],
    "_free_direction": RUNTIME["free_direction"],
    "_cell": RUNTIME["cell"],
    "_heard": native("heard", _heard),
    "_assign": native("assign", _assign),
    "_t_align": native("t_align", _t_align),
    "_listen": native("listen", _listen),
    "_phase": cmath.phase,
    "_sqrt": math.sqrt,
    "_wrap": wrap,
    "_clamp_index": _clamp_index,
    "__builtins__": {
        "complex": complex,
        "abs": abs,
        "float": float,
        "int": int,
        "sum": sum,
        "any": any,
        "all": all,
        "zip": zip,
        "min": min,
        "max": max,
        "tuple": tuple,
    },
}


class CompiledController:
    """One robot's controller: the compiled step function and that robot's memory."""

    __slots__ = ("_fn", "_state", "_attack", "_path", "_roles")

    def __init__(self, fn, memory_steps: int, attack: float, path: str, roles, role: int = 0):
        self._fn = fn
        self._state = _State(memory_steps, role)
        self._attack = attack
        self._path = path
        self._roles = roles

    @property
    def role(self) -> str:
        """The role this robot gave itself at its last step."""
        return self._roles[self._state.current]

    def step(self, percept, inbox):
        try:
            return self._fn(percept, inbox, self._state, self._attack)
        except Exception as exc:
            raise StrategyRuntimeError(_where(exc, self._path)) from exc


def _where(exc: Exception, path: str) -> str:
    line = None
    for frame, lineno in traceback.walk_tb(exc.__traceback__):
        if frame.f_code.co_filename == path:
            line = lineno
    text = f"{type(exc).__name__}: {exc}"
    return f"{path}:{line}: {text}" if line else f"{path}: {text}"


class CompiledTeam:
    """A strategy file made playable: the engine's `Team` protocol.

    A team with a `learn` step also holds its learner: the trained model it loads from the
    step's `model` file (or `model=`, another file) the first time it plays, or the learner a
    trainer gives it. `training` makes its robots explore and learn; otherwise they play the
    learned values greedily and change nothing.
    """

    def __init__(self, checked: Checked, model: str | Path | None = None):
        if not checked.ok:
            raise CompileError(f"{checked.strategy.path} has errors; run `teamplay lint` on it")
        if checked.strategy.is_base:
            raise CompileError(
                f"{checked.strategy.path} is a base file (no `team:`): extend it "
                "from a team file to play it"
            )
        self.checked = checked
        self.name = checked.strategy.team
        self.path = checked.strategy.path
        assign = checked.strategy.assign
        self.learn_step = assign[-1] if assign and assign[-1].mode == "learn" else None
        if model is not None and self.learn_step is None:
            raise CompileError(f"{self.path} has no `learn` step, so it takes no model file")
        self.model = Path(model) if model is not None else None
        self.learner: QLambda | None = None
        self.training = False

    # -------------------------------------------------------------- learning

    @property
    def model_path(self) -> Path | None:
        """The model file this team plays with: `model=` if given, else the step's `model`."""
        if self.model is not None or self.learn_step is None:
            return self.model
        learn = self.learn_step.learn
        if learn.model is None:
            return None
        return Path(self.learn_step.place.path).parent / learn.model

    def features(self, rules: Rules) -> list[Feature]:
        """The state vector's features, `each` entries expanded for this team size."""
        sizes = {
            "teammates": rules.team_size - 1,
            "opponents": rules.team_size,
            "others": 2 * rules.team_size - 1,
        }
        out = []
        for feature in self.learn_step.learn.state:
            low, high = feature.range or (0.0, 1.0)
            copies = 1 if feature.each is None else sizes[feature.each.name]
            out += [Feature(low, high, feature.tiles)] * copies
        return out

    def settings(self) -> Settings:
        return Settings(**self.learn_step.learn.learner)

    def new_learner(self, rules: Rules | None = None) -> QLambda:
        """An untrained learner for this team's `learn` step (all values 0)."""
        rules = rules or Rules()
        actions = len(self.learn_step.learn.actions)
        return QLambda(self.settings(), actions, self.features(rules))

    def misfit(self, learner: QLambda, rules: Rules) -> str | None:
        """Why a learner does not fit this team's `learn` step under `rules` (None if it does)."""
        actions = len(self.learn_step.learn.actions)
        features = tuple(self.features(rules))
        if learner.actions == actions and learner.features == features:
            return None
        return (
            f"this model was trained for another state or action set than the `learn` step of "
            f"{self.path} ({learner.actions} actions and {len(learner.features)} state values, "
            f"where the step has {actions} and {len(features)})"
        )

    def _learner_for(self, rules: Rules) -> QLambda:
        if self.learner is None:
            path = self.model_path
            if path is None:
                raise CompileError(
                    f"{self.path}: the `learn` step names no `model` file to play with; "
                    f"train one with `teamplay train {self.path} --against TEAM --out MODEL`",
                    self.learn_step.place,
                )
            if not path.exists():
                raise CompileError(
                    f"no trained model at {path}; train one with "
                    f"`teamplay train {self.path} --against TEAM --out {path}`",
                    self.learn_step.learn.model_place or self.learn_step.place,
                )
            learner = QLambda.load(path)
            misfit = self.misfit(learner, rules)
            if misfit is not None:
                raise ModelError(f"{misfit}; train it again", Place(str(path)))
            self.learner = learner
        return self.learner

    # -------------------------------------------------------------- playing

    def controllers(self, side: str, rules: Rules, rng: np.random.Generator):
        for step in self.checked.strategy.assign:
            missing = [q for q in step.players if q >= rules.team_size]
            if missing:
                place = step.players_place or step.place
                raise CompileError(
                    f"the strategy gives `{step.role.name}` to player {missing[0]}, but these "
                    f"rules field {rules.team_size} robots a side (players 0 to "
                    f"{rules.team_size - 1})",
                    place,
                )
        fn = _compiled(self, rules)
        memory_steps = round(self.checked.strategy.memory / rules.step)
        attack = 1.0 if side == "west" else -1.0
        static = _Generator(self.checked, rules).static_steps()
        roles = tuple(self.checked.strategy.roles)
        learner = self._learner_for(rules) if self.learn_step is not None else None
        out = []
        for player in range(rules.team_size):
            role = 0
            if static is not None:
                mates = tuple(q for q in range(rules.team_size) if q != player)
                role = _assign(player, mates, static)
            controller = CompiledController(fn, memory_steps, attack, self.path, roles, role)
            if learner is not None:
                learn = self.learn_step.learn
                agent = learner.agent(np.random.default_rng(rng.integers(2**63)), self.training)
                controller._state.learn = RobotLearner(
                    agent,
                    [roles.index(a.name) for a in learn.actions],
                    round(learn.every / rules.step),
                    learn.goal_for,
                    learn.goal_against,
                )
            out.append(controller)
        return out

    def python_ast(self, rules: Rules | None = None) -> py.Module:
        """The generated code, for inspection (`teamplay compile --show`)."""
        return _Generator(self.checked, rules or Rules()).function()


@lru_cache(maxsize=64)
def _compiled(team: CompiledTeam, rules: Rules):
    module = _Generator(team.checked, rules).function()
    code = compile(module, filename=team.path, mode="exec")
    namespace = dict(_NAMESPACE)
    exec(code, namespace)  # the code object was built from our AST above, never from text
    return namespace["step"]


def let_function(team: CompiledTeam, rules: Rules | None = None, side: str = "west"):
    """`values(percept, inbox=None) -> {let: value}`: every let of the team for one percept.

    For testing formulas (a user's pytest, the equivalence tests); vectors come back as complex.
    """
    rules = rules or Rules()
    module = _Generator(team.checked, rules).function(lets_only=True)
    namespace = dict(_NAMESPACE)
    exec(compile(module, filename=team.path, mode="exec"), namespace)  # built from our AST
    fn = namespace["step"]
    state = _State(round(team.checked.strategy.memory / rules.step))
    attack = 1.0 if side == "west" else -1.0

    def values(percept, inbox=None):
        return fn(percept, inbox or {}, state, attack)

    return values


def compile_strategy(checked: Checked, model: str | Path | None = None) -> CompiledTeam:
    return CompiledTeam(checked, model)


def source_of(team: CompiledTeam, rules: Rules | None = None) -> str:
    """The generated function as Python source, for reading (never executed)."""
    return py.unparse(team.python_ast(rules))
