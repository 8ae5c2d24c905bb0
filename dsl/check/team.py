"""The whole file's rules: names that hide built-ins, let order and cycles, behaviours and what
they `use`, broadcasts, the assignment steps, and what is never used."""

from __future__ import annotations

from teamplay.util.names import did_you_mean

from .. import ast
from ..ast import Span
from ..diagnostics import Diagnostic
from ..parser import KEYWORDS
from ..strategy import (
    Behaviour,
    ClosestStep,
    LearnStep,
    LowestStep,
    Move,
    OptimalStep,
    PlayerStep,
    Ref,
    Select,
    Steer,
    Table,
    Use,
)
from ..vocabulary import BOOLEAN, FUNCTIONS, NUMBER, VALUES, VECTOR
from .expressions import ANY, Checked, ExpressionChecker, real_unit
from .learn import check_learn


class TeamChecker(ExpressionChecker):
    def __init__(self, strategy, team_size: int):
        super().__init__(strategy)
        self.team_size = team_size

    def run(self) -> Checked:
        s = self.s
        for name, param in s.params.items():
            self._shadow(name, param.span, "param")
        for name, let in s.lets.items():
            self._shadow(name, let.span, "let")
            if name in s.params:
                self.report("TP002", f"`{name}` is both a param and a let", let.span)
        self._lets()
        for b in [*s.behaviours.values(), *s.roles.values()]:
            self._behaviour(b)
        self._uses()
        self._broadcasts()
        if not s.is_base:  # a base file is a fragment: whole-team checks wait for a team
            self._assign()
            self._unused()
        self.out.sort(key=Diagnostic.sort_key)
        return self.checked

    def _shadow(self, name: str, span: Span, what: str) -> None:
        if name in VALUES or name in FUNCTIONS or name in KEYWORDS:
            kind = "keyword" if name in KEYWORDS else "built-in"
            code = "TP002" if name in KEYWORDS else "TP114"
            self.report(
                code, f"{what} `{name}` hides the {kind} `{name}`", span, "choose another name"
            )

    def _unused(self) -> None:
        """Only what this file itself defines: a base's spare parts are not its fault."""
        s = self.s
        for name, param in s.params.items():
            if name not in self.used and param.span.path == s.path:
                self.report("TP111", f"param `{name}` is never used", param.span)
        for name, let in s.lets.items():
            if name not in self.used and let.span.path == s.path:
                self.report("TP112", f"let `{name}` is never used", let.span)

    # ------------------------------------------------------------------ lets

    def _lets(self) -> None:
        lets = self.s.lets
        deps = {
            name: [n.name for n in ast.walk(let.formula.node) if isinstance(n, ast.Name)]
            for name, let in lets.items()
        }
        deps = {name: [d for d in names if d in lets] for name, names in deps.items()}
        order: list[str] = []
        state: dict[str, int] = {}  # 1 visiting, 2 done

        def visit(name: str, path: list[str]) -> None:
            if state.get(name) == 2:
                return
            if state.get(name) == 1:
                cycle = path[path.index(name) :] + [name]
                self.report(
                    "TP107",
                    "lets depend on each other in a cycle: " + " -> ".join(cycle),
                    lets[cycle[0]].span,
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
            if name not in self.let_types:  # (not in a cycle)
                self.let_types[name] = self.formula(lets[name].formula, None)
        self.checked.let_order = order
        self.checked.let_types = {n: t for n, (t, _) in self.let_types.items()}

    # ------------------------------------------------------------------ behaviours

    def _behaviour(self, b: Behaviour) -> None:
        action = b.action
        if isinstance(action, Move):
            self.formula(action.vector, VECTOR, "`move`")
        elif isinstance(action, Steer):
            _, unit = self.formula(action.heading, NUMBER, "`heading`")
            if real_unit(unit) and unit != "rad":
                self.report(
                    "TP106",
                    f"`heading` is an angle (rad) but this is in {unit}",
                    action.heading.node.span,
                )
        elif isinstance(action, Table):
            self.formula(action.state, NUMBER, "`state`")
        elif isinstance(action, Select):
            for case in action.cases:
                self.formula(case.when, BOOLEAN, "`when`")
                self._behaviour(case.behaviour)
        self.formula(b.speed, NUMBER, "`speed`")
        self.formula(b.kick, BOOLEAN, "`kick`")

    def _uses(self) -> None:
        known = {**self.s.behaviours, **self.s.roles}
        for b in known.values():
            for ref in b.references():
                if ref.name not in known:
                    self.report(
                        "TP108",
                        f"no behaviour or role named `{ref.name}`",
                        ref.span,
                        did_you_mean(ref.name, known),
                    )
        for start in known:  # `use` chains must end
            seen, current = [start], known[start]
            while isinstance(current.action, Use) and current.action.target.name in known:
                target = current.action.target
                if target.name in seen:
                    self.report(
                        "TP108",
                        "`use` loops back: " + " -> ".join([*seen, target.name]),
                        target.span,
                    )
                    break
                seen.append(target.name)
                current = known[target.name]

    # ------------------------------------------------------------------ broadcasts

    def _broadcasts(self) -> None:
        for b in self.s.broadcast:
            if b.name not in self.s.lets:
                self.report(
                    "TP110",
                    f"`broadcast` names `{b.name}`, which is not a let",
                    b.span,
                    did_you_mean(b.name, self.s.lets),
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

    def broadcast_let(self, ref: Ref, step: str) -> None:
        """A let that an assignment step compares across teammates: it must be broadcast."""
        name = ref.name
        if name not in self.s.lets:
            self.report(
                "TP101",
                f"`{step}` names `{name}`, which is not a let",
                ref.span,
                did_you_mean(name, self.s.lets),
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

    # ------------------------------------------------------------------ assignment

    def role(self, ref: Ref) -> None:
        """TP108 when an assignment step names a role that is not defined."""
        if ref.name not in self.s.roles:
            self.report(
                "TP108",
                f"no role named `{ref.name}`",
                ref.span,
                did_you_mean(ref.name, self.s.roles),
            )

    def _assign(self) -> None:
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
        assigned: set[str] = set()
        for index, step in enumerate(s.assign):
            if isinstance(step, LearnStep):
                check_learn(self, step, index == len(s.assign) - 1)
                assigned.update(a.name for a in step.actions)
                continue
            if isinstance(step, OptimalStep):
                for role, cost in step.roles:
                    self.role(role)
                    assigned.add(role.name)
                    self.broadcast_let(cost, "optimal")
                continue
            self.role(step.role)
            assigned.add(step.role.name)
            if isinstance(step, PlayerStep):
                self._players(step)
            if isinstance(step, ClosestStep):
                self.formula(step.point, VECTOR, "`closest`")
            if isinstance(step, LowestStep):
                self.broadcast_let(step.cost, "lowest")
                self.formula(step.fallback, VECTOR, "`fallback`")
            if isinstance(step, ClosestStep | LowestStep):
                self.formula(step.below, NUMBER, "`below`")
                self.formula(step.hysteresis, NUMBER, "`hysteresis`")
        for name, behaviour in s.roles.items():
            if name not in assigned:
                self.report("TP109", f"role `{name}` is never assigned", behaviour.span)

    def _players(self, step: PlayerStep) -> None:
        place = step.players_span
        for number in step.players:
            if not 0 <= number < self.team_size:
                self.report(
                    "TP113",
                    f"player {number} does not exist: players are 0 to {self.team_size - 1}",
                    Span(
                        place.path,
                        place.line,
                        place.column,
                        place.line,
                        place.column + len(str(number)),
                    ),
                )
