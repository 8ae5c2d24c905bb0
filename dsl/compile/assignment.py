"""The `assign` section to code: the team's auction plan, built once, and on every step the
values it ranks by, from this robot's view; a `learn` step's decisions after it."""

from __future__ import annotations

import ast as py

from ..runtime.auction import LEARN, Plan, PlanStep, static_values
from ..strategy import (
    AssignStep,
    ClosestStep,
    LearnStep,
    LowestStep,
    OptimalStep,
    PlayerStep,
    RestStep,
)
from ..vocabulary import INF
from . import pyast as a
from .behaviours import BehaviourCompiler

_NOTHING = [a.const(None), a.const(INF), a.const(0.0), a.const(None)]  # a step's values, unused


class AssignmentCompiler(BehaviourCompiler):
    def plan(self) -> Plan:
        """The assign steps as the auction runs them (without the values of each step)."""
        roles = list(self.s.roles)
        out = []
        for step in self.s.assign:
            if isinstance(step, PlayerStep):
                out.append(PlanStep("players", roles.index(step.role.name), step.players))
            elif isinstance(step, RestStep):
                out.append(PlanStep("rest", roles.index(step.role.name)))
            elif isinstance(step, OptimalStep):
                indexes = tuple(roles.index(role.name) for role, _ in step.roles)
                costs = tuple(cost.name for _, cost in step.roles)
                out.append(PlanStep("optimal", roles=indexes, costs=costs))
            elif isinstance(step, ClosestStep | LowestStep):
                heard = step.cost.name if isinstance(step, LowestStep) else None
                fallback = isinstance(step, LowestStep) and step.fallback is not None
                count = 1 if step.count is None else step.count
                out.append(
                    PlanStep(
                        "keys",
                        roles.index(step.role.name),
                        winners=count,
                        heard=heard,
                        fallback=fallback,
                    )
                )
            else:  # the robots left go to the learner
                assert isinstance(step, LearnStep)
                out.append(PlanStep("rest", LEARN))
        return tuple(out)

    def is_static(self) -> bool:
        """The assignment depends on player numbers alone: decided once, before the match."""
        return all(isinstance(step, PlayerStep | RestStep) for step in self.s.assign)

    def static_role(self, player: int, team_size: int) -> int:
        from ..runtime.auction import _assign

        mates = tuple(q for q in range(team_size) if q != player)
        plan = self.plan()
        return _assign(player, mates, plan, static_values(plan))

    def assignment(self) -> list[py.stmt]:
        """`ROLE = ...`: this robot's role this step."""
        line = self.line(self.s.assign[0].span)
        if len(self.s.roles) == 1:
            return []  # one role: nothing to decide
        if self.is_static():  # fixed by player number: decided once, at start
            return [a.assign("ROLE", a.part(a.name("S"), "role"), line)]
        self.needs_player = True
        body: list[py.stmt] = []
        values: list[py.expr] = []
        for step in self.s.assign:
            values += self._values(step, body)
        self.used_sets.add("teammates")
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
            why = py.Attribute(value=a.name("S"), attr="why", ctx=py.Store())
            body.append(py.Assign(targets=[why], value=py.List(elts=[], ctx=py.Load())))
            args.append(a.part(a.name("S"), "why"))
        body.append(a.assign("ROLE", a.call("_assign", *args), line))
        learn = self.s.learn_step
        if learn is not None:
            body.append(self._learn(learn))
        return body

    def _values(self, step: AssignStep, body: list[py.stmt]) -> list[py.expr]:
        """(key, below, margin, fallback point) of a step, from this robot's view."""
        if isinstance(step, OptimalStep):
            self.listens = True
            mine = a.tuple_of([a.name(f"L_{cost.name}") for _, cost in step.roles])
            return [mine, *_NOTHING[1:]]
        if not isinstance(step, ClosestStep | LowestStep):
            return list(_NOTHING)
        if isinstance(step, LowestStep):
            self.listens = True
            key: py.expr = a.name(f"L_{step.cost.name}")
        else:
            key = self._captured(step.point.node, body)
        below = self._captured(step.below.node, body) if step.below else a.const(INF)
        margin = self._captured(step.hysteresis.node, body) if step.hysteresis else a.const(0.0)
        fallback: py.expr = a.const(None)
        if isinstance(step, LowestStep) and step.fallback is not None:
            fallback = self._captured(step.fallback.node, body)
        return [key, below, margin, fallback]

    def _captured(self, node, body: list[py.stmt]) -> py.expr:
        pre, value = self.capture(node)
        body += pre
        return value

    def _learn(self, learn: LearnStep) -> py.stmt:
        """`if ROLE == -1`: the learner's role, decided anew when a decision is due."""
        line = self.line(learn.span)
        robot = a.part(a.name("S"), "learn")
        now = a.part(a.name("p"), "step")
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
            inner_pre, inner = self.per_robot(feature.formula.node)
            items = f"_each{k}"
            decide.append(a.assign(items, py.List(elts=[], ctx=py.Load()), line))
            append = py.Expr(
                value=py.Call(func=a.part(a.name(items), "append"), args=[inner], keywords=[])
            )
            decide.append(a.robot_loop(set_name, depth, [*inner_pre, append]))
            values.append(py.Starred(value=a.name(items), ctx=py.Load()))
        shaping: py.expr = a.const(0.0)
        if learn.reward.shaping is not None:
            pre, shaping = self.capture(learn.reward.shaping.node)
            decide += pre
        chosen = py.Call(
            func=a.part(robot, "decide"),
            args=[now, a.tuple_of(values), a.call("float", shaping)],
            keywords=[],
        )
        decide.append(a.assign("ROLE", chosen, line))
        due = py.Call(func=a.part(robot, "due"), args=[now], keywords=[])
        keep = a.assign("ROLE", a.part(robot, "role"), line)
        test = a.compare(a.name("ROLE"), py.Eq(), a.const(LEARN))
        return py.If(test=test, body=[py.If(test=due, body=decide, orelse=[keep])], orelse=[])

    def goals(self) -> list[py.stmt]:
        """With a `learn` step: a goal ends this robot's episode (`p.just_scored` is ±1)."""
        if self.s.learn_step is None:
            return []
        scored = a.part(a.name("p"), "just_scored")
        call = py.Call(
            func=a.part(a.part(a.name("S"), "learn"), "goal"), args=[scored], keywords=[]
        )
        return [py.If(test=scored, body=[py.Expr(value=call)], orelse=[])]
