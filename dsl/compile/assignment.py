"""The `assign` section to code: the team's auction plan, built once, and on every step the
values it ranks by, from this robot's view; a `learn` step's decisions after it."""

from __future__ import annotations

import ast as py

from ..runtime.auction import LEARN, MARK, Plan, PlanStep, static_values
from ..strategy import (
    RANKED,
    AssignStep,
    ClosestStep,
    LearnStep,
    LowestStep,
    MatchStep,
    OptimalStep,
    PlayerStep,
    RestStep,
)
from ..vocabulary import INF
from . import pyast as a
from .behaviours import BehaviourCompiler

_NOTHING = [a.const(None), a.const(INF), a.const(0.0), a.const(None)]  # a step's values, unused


def distance_key(index: int) -> str:
    """The broadcast key of a `closest` step's distance (each robot's own, as it sensed it)."""
    return f"@d{index}"


def rows_key(index: int) -> str:
    """The broadcast key of a `match` step's distances, one per target (inf: not a target)."""
    return f"@m{index}"


class AssignmentCompiler(BehaviourCompiler):
    def __init__(self, checked, rules, trace: bool = False) -> None:
        super().__init__(checked, rules, trace)
        self.sent: dict[str, py.expr] = {}  # what the assignment broadcasts beside the lets
        self.reads_sent = False  # the assignment ranks my own keys as I broadcast them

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
                # a closest step ranks the distances each robot sensed and broadcast (its own,
                # as it sent them), and falls back on sensing when no teammate is heard
                index = len(out)
                closest = isinstance(step, ClosestStep)
                heard = distance_key(index) if closest else step.cost.name  # type: ignore[union-attr]
                fallback = closest or step.fallback is not None  # type: ignore[union-attr]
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
            elif isinstance(step, MatchStep):
                count = self.rules.team_size if step.count is None else step.count
                role = roles.index(step.role.name)
                out.append(PlanStep("match", role, winners=count, heard=rows_key(len(out))))
            else:  # the robots left go to the learner
                assert isinstance(step, LearnStep)
                out.append(PlanStep("rest", LEARN))
        return tuple(out)

    def claimed(self) -> tuple:
        """(step index, role(s), kind) of each ranked step with a hysteresis: whose claims
        the auction needs (`runtime/auction._claims`)."""
        roles = list(self.s.roles)
        out: list[tuple[int, int | tuple[int, ...], str]] = []
        for index, step in enumerate(self.s.assign):
            if not isinstance(step, RANKED) or step.hysteresis is None:
                continue
            if isinstance(step, OptimalStep):
                out.append((index, tuple(roles.index(r.name) for r, _ in step.roles), "optimal"))
            else:
                kind = "match" if isinstance(step, MatchStep) else "keys"
                out.append((index, roles.index(step.role.name), kind))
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
            winners = py.Attribute(value=a.name("S"), attr="winners", ctx=py.Store())
            body.append(py.Assign(targets=[winners], value=claims))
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

    def _values(self, index: int, step: AssignStep, body: list[py.stmt]) -> list[py.expr]:
        """(key, below, margin, fallback point) of a step, from this robot's view. A robot
        ranks its own key as it broadcast it at its last step, as its teammates heard it, so
        with every message delivered every robot runs the same auction on the same numbers
        (at the first step, its key now)."""
        margin: py.expr = a.const(0.0)
        if isinstance(step, RANKED) and step.hysteresis is not None:
            margin = self._captured(step.hysteresis.node, body)
        if isinstance(step, OptimalStep):
            self.listens = True
            mine = a.tuple_of(
                [self._as_sent(cost.name, a.name(f"L_{cost.name}")) for _, cost in step.roles]
            )
            return [mine, a.const(INF), margin, a.const(None)]
        if isinstance(step, MatchStep):
            return self._match_values(index, step, body, margin)
        if not isinstance(step, ClosestStep | LowestStep):
            return list(_NOTHING)
        self.listens = True
        fallback: py.expr = a.const(None)
        if isinstance(step, LowestStep):
            key: py.expr = self._as_sent(step.cost.name, a.name(f"L_{step.cost.name}"))
            if step.fallback is not None:
                fallback = self._captured(step.fallback.node, body)
        else:
            point = self._captured(step.point.node, body)
            body.append(a.assign(f"PT{index}", point, self.line(step.point.span)))
            body.append(a.assign(f"D{index}", a.call("abs", a.name(f"PT{index}")), 1))
            self.sent[distance_key(index)] = a.name(f"D{index}")
            key = self._as_sent(distance_key(index), a.name(f"D{index}"))
            fallback = a.name(f"PT{index}")
        below = self._captured(step.below.node, body) if step.below else a.const(INF)
        return [key, below, margin, fallback]

    def _as_sent(self, key: str, now: py.expr) -> py.expr:
        """`SENT.get(key, now)`: what I broadcast of `key` at my last step."""
        self.reads_sent = True
        get = a.part(a.name("SENT"), "get")
        return py.Call(func=get, args=[a.const(key), now], keywords=[])

    def _match_values(self, index: int, step: MatchStep, body: list[py.stmt], margin) -> list:
        """A match step's values: my distance to each target's point, by player number (inf:
        not a target), which I broadcast, and the points, to sense an unheard teammate's."""
        self.listens = True
        n = self.rules.team_size
        rows, points = f"R{index}", f"Q{index}"
        line = self.line(step.targets.span)
        body.append(
            a.assign(
                rows,
                a.binop(py.List(elts=[a.const(INF)], ctx=py.Load()), py.Mult(), a.const(n)),
                line,
            )
        )
        body.append(
            a.assign(
                points,
                a.binop(py.List(elts=[a.const(None)], ctx=py.Load()), py.Mult(), a.const(n)),
                line,
            )
        )
        saved, self.pending = self.pending, []
        try:
            suffix = self.robot_set(step.targets.node)
            depth = self.loop_depth
            if step.at is not None:
                at_pre, at = self.per_robot(step.at.node)
            else:
                at_pre, at = [], a.name(f"it{depth}")
            target = a.name(f"it_pl{depth}")
            point = a.name(f"_pt{index}")
            loop = [
                *at_pre,
                a.assign(f"_pt{index}", at, line),
                py.Assign(
                    targets=[py.Subscript(value=a.name(points), slice=target, ctx=py.Store())],
                    value=point,
                ),
                py.Assign(
                    targets=[py.Subscript(value=a.name(rows), slice=target, ctx=py.Store())],
                    value=a.call("abs", point),
                ),
            ]
            body += [*self.pending, a.robot_loop(suffix, depth, loop, numbered=True)]
        finally:
            self.pending = saved
        body.append(a.assign(rows, a.call("tuple", a.name(rows)), line))
        self.sent[rows_key(index)] = a.name(rows)
        self.sent[MARK] = a.part(a.name("S"), "marked")
        return [self._as_sent(rows_key(index), a.name(rows)), a.const(INF), margin, a.name(points)]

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
