"""The `assign` section to code: the team's auction plan, built once, and on every step the
values it ranks by, from this robot's view; a `learn` step's decisions after it."""

from __future__ import annotations

import ast

from teamplay.engine.rules import Rules

from .. import nodes
from ..check.kinds import Checked
from ..kinds.base import kind_of
from ..runtime.auction import LEARN, Plan, static_values
from ..strategy import AssignStep, LearnStep, PlayerStep, RestStep
from ..vocabulary import INF
from . import pyast as a
from .behaviours import BehaviourCompiler


class AssignmentCompiler(BehaviourCompiler):
    def __init__(self, checked: Checked, rules: Rules, trace: bool = False) -> None:
        super().__init__(checked, rules, trace)
        self.sent: dict[str, ast.expr] = {}  # what the assignment broadcasts beside the lets
        self.reads_sent = False  # the assignment ranks my own keys as I broadcast them

    def plan(self) -> Plan:
        """The assign steps as the auction runs them (without the values of each step)."""
        roles = tuple(self.s.roles)
        size = self.rules.team_size
        return tuple(
            kind_of(step).plan(index, step, roles, size) for index, step in enumerate(self.s.assign)
        )

    def claimed(self) -> tuple[tuple[int, int | tuple[int, ...], str], ...]:
        """(step index, role(s), kind) of each ranked step with a hysteresis: whose claims
        the auction needs (`runtime/auction._claims`)."""
        roles = list(self.s.roles)
        out: list[tuple[int, int | tuple[int, ...], str]] = []
        for index, step in enumerate(self.s.assign):
            kind = kind_of(step)
            if not kind.ranked or getattr(step, "hysteresis", None) is None:
                continue
            given = tuple(roles.index(r.name) for r in kind.roles(step))
            out.append((index, given if kind.claim == "optimal" else given[0], kind.claim))
        return tuple(out)

    def is_static(self) -> bool:
        """The assignment depends on player numbers alone: decided once, before the match."""
        return all(isinstance(step, PlayerStep | RestStep) for step in self.s.assign)

    def static_role(self, player: int, team_size: int) -> int:
        from ..runtime.auction import _assign

        mates = tuple(q for q in range(team_size) if q != player)
        plan = self.plan()
        role: int = _assign(player, mates, plan, static_values(plan))
        return role

    def assignment(self) -> list[ast.stmt]:
        """`ROLE = ...`: this robot's role this step."""
        line = self.line(self.s.assign[0].span)
        if len(self.s.roles) == 1:
            return []  # one role: nothing to decide
        if self.is_static():  # fixed by player number: decided once, at start
            return [a.assign("ROLE", a.part(a.name("S"), "role"), line)]
        self.needs_player = True
        body: list[ast.stmt] = []
        values: list[ast.expr] = []
        for index, step in enumerate(self.s.assign):
            values += self._values(index, step, body)
        if self.reads_sent:
            body.insert(0, a.assign("SENT", a.part(a.name("S"), "sent"), line))
        self.used_sets.add("teammates")
        claimed = self.claimed()
        if claimed:  # whom each step's hysteresis favours: the holders the team claims
            self.listens = True
            claims = a.call(
                "_claims",
                a.name("S"),
                a.name("V_player_int"),
                a.name("P_teammates"),
                a.const(claimed),
            )
            winners = ast.Attribute(value=a.name("S"), attr="winners", ctx=ast.Store())
            body.append(ast.Assign(targets=[winners], value=claims))
        args = [
            a.name("V_player_int"),
            a.name("P_teammates"),
            a.name("PLAN"),
            a.tuple_of(values),
            a.part(a.name("S"), "winners"),
            a.name("S"),
            a.name("T_teammates"),
        ]
        if self.trace:  # what each ranked step decided, into S.why
            why = ast.Attribute(value=a.name("S"), attr="why", ctx=ast.Store())
            body.append(ast.Assign(targets=[why], value=ast.List(elts=[], ctx=ast.Load())))
            args.append(a.part(a.name("S"), "why"))
        body.append(a.assign("ROLE", a.call("_assign", *args), line))
        learn = self.s.learn_step
        if learn is not None:
            body.append(self._learn(learn))
        return body

    def _values(self, index: int, step: AssignStep, body: list[ast.stmt]) -> list[ast.expr]:
        """(key, below, margin, fallback point) of a step, from this robot's view (its kind's
        `values`). A robot ranks its own key as it broadcast it at its last step, as its
        teammates heard it, so with every message delivered every robot runs the same auction
        on the same numbers (at the first step, its key now)."""
        values = kind_of(step).values
        if values is None:  # (key, below, margin, fallback point), unused
            return [a.const(None), a.const(INF), a.const(0.0), a.const(None)]
        return values(self, index, step, body)

    # ---------------------------------------------------------- what a kind's values ask for

    def captured(self, node: nodes.Node, body: list[ast.stmt]) -> ast.expr:
        pre, value = self.capture(node)
        body += pre
        return value

    def as_sent(self, key: str, now: ast.expr) -> ast.expr:
        """`SENT.get(key, now)`: what I broadcast of `key` at my last step."""
        self.reads_sent = True
        get = a.part(a.name("SENT"), "get")
        return ast.Call(func=get, args=[a.const(key), now], keywords=[])

    def broadcasts(self, key: str, value: ast.expr) -> None:
        self.sent[key] = value

    def listen(self) -> None:
        self.listens = True

    def _learn(self, learn: LearnStep) -> ast.stmt:
        """`if ROLE == -1`: the learner's role, decided anew when a decision is due."""
        line = self.line(learn.span)
        robot = a.part(a.name("S"), "learn")
        now = a.part(a.name("p"), "step")
        decide: list[ast.stmt] = []
        values: list[ast.expr] = []
        for k, feature in enumerate(learn.state):
            if feature.each is None:
                pre, value = self.capture(feature.formula.node)
                decide += pre
                values.append(value)
                continue
            set_name = feature.each.name
            self.used_sets.add(set_name)
            depth = self.loop_depth
            inner_pre, inner = self.per_robot(feature.formula.node)
            items = f"_each{k}"
            decide.append(a.assign(items, ast.List(elts=[], ctx=ast.Load()), line))
            append = ast.Expr(
                value=ast.Call(func=a.part(a.name(items), "append"), args=[inner], keywords=[])
            )
            decide.append(a.robot_loop(set_name, depth, [*inner_pre, append]))
            values.append(ast.Starred(value=a.name(items), ctx=ast.Load()))
        shaping: ast.expr = a.const(0.0)
        if learn.reward.shaping is not None:
            pre, formula = self.capture(learn.reward.shaping.node)
            # on a line of its own, so that a reward that is not a number names its formula
            decide += [
                *pre,
                a.assign(
                    "REWARD",
                    a.call("_reward", formula, robot),
                    self.line(learn.reward.shaping.span),
                ),
            ]
            shaping = a.name("REWARD")
        chosen = ast.Call(
            func=a.part(robot, "decide"),
            args=[now, a.tuple_of(values), a.call("float", shaping)],
            keywords=[],
        )
        decide.append(a.assign("ROLE", chosen, line))
        due = ast.Call(func=a.part(robot, "due"), args=[now], keywords=[])
        keep = a.assign("ROLE", a.part(robot, "role"), line)
        test = a.compare(a.name("ROLE"), ast.Eq(), a.const(LEARN))
        return ast.If(test=test, body=[ast.If(test=due, body=decide, orelse=[keep])], orelse=[])

    def goals(self) -> list[ast.stmt]:
        """With a `learn` step: a goal ends this robot's episode (`p.just_scored` is ±1)."""
        if self.s.learn_step is None:
            return []
        scored = a.part(a.name("p"), "just_scored")
        call = ast.Call(
            func=a.part(a.part(a.name("S"), "learn"), "goal"), args=[scored], keywords=[]
        )
        return [ast.If(test=scored, body=[ast.Expr(value=call)], orelse=[])]
