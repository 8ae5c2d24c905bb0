"""Behaviours to statements that set the command: `H` (heading), `SP` (speed), `K` (kick)."""

from __future__ import annotations

import ast as py

from ..strategy import Behaviour, Case, Idle, Move, Select, Steer, Table, Use
from . import pyast as a
from .expressions import ExpressionCompiler


class BehaviourCompiler(ExpressionCompiler):
    def __init__(self, checked, rules) -> None:
        super().__init__(checked, rules)
        self.tables = 0  # `table` behaviours compiled so far: each gets its own index local

    def behaviour(self, b: Behaviour) -> list[py.stmt]:
        if b.is_motor:
            return self._motor(b)
        body = self._composite(b)
        # `speed` and `kick` beside use/select/table override what the chosen behaviour says
        if b.speed is not None:
            body += self.assign_to("SP", b.speed.node)
        if b.kick is not None:
            body += self.assign_to("K", b.kick.node)
        return body

    def known(self, name: str) -> Behaviour:
        return self.s.behaviours[name] if name in self.s.behaviours else self.s.roles[name]

    def _composite(self, b: Behaviour) -> list[py.stmt]:
        action = b.action
        if isinstance(action, Use):
            return self.behaviour(self.known(action.target.name))
        if isinstance(action, Select):
            return self._select(list(action.cases))
        assert isinstance(action, Table)
        return self._table(action)

    def _table(self, table: Table) -> list[py.stmt]:
        index_name = f"IDX{self.tables}"
        self.tables += 1
        pre, state = self.capture(table.state.node)
        index = a.call("_clamp_index", state, a.const(len(table.actions) - 1))
        chain: list[py.stmt] = self.behaviour(self.known(table.actions[-1].name))
        for i in range(len(table.actions) - 2, -1, -1):
            test = a.compare(a.name(index_name), py.Eq(), a.const(i))
            body = self.behaviour(self.known(table.actions[i].name))
            chain = [py.If(test=test, body=body, orelse=chain)]
        return [*pre, a.assign(index_name, index, self.line(table.state.span)), *chain]

    def _select(self, cases: list[Case]) -> list[py.stmt]:
        case, rest = cases[0], cases[1:]
        body = self.behaviour(case.behaviour)
        if case.when is None:
            return body
        orelse = self._select(rest) if rest else self._idle()
        pre, test = self.capture(case.when.node)
        node = py.If(test=test, body=body, orelse=orelse)
        node.lineno = self.line(case.when.span)
        return [*pre, node]

    def _idle(self) -> list[py.stmt]:
        """No case holds: keep the heading and stop."""
        return [
            a.assign("H", self.value("heading"), 1),
            a.assign("SP", a.const(0.0), 1),
            a.assign("K", a.const(False), 1),
        ]

    def _motor(self, b: Behaviour) -> list[py.stmt]:
        out: list[py.stmt] = []
        heading = self.value("heading")
        action = b.action
        if isinstance(action, Move):
            line = self.line(action.vector.span)
            out += self.assign_to("M", action.vector.node)
            steer = py.IfExp(test=a.name("M"), body=a.call("_phase", a.name("M")), orelse=heading)
            out.append(a.assign("H", steer, line))
            if b.speed is not None:
                out += self.assign_to("SP", b.speed.node)
            else:
                speed = a.call("min", a.const(1.0), a.call("abs", a.name("M")))
                out.append(a.assign("SP", speed, line))
        elif isinstance(action, Steer):
            out += self.assign_to("H", action.heading.node)
            if b.speed is not None:
                out += self.assign_to("SP", b.speed.node)
            else:
                out.append(a.assign("SP", a.const(1.0), self.line(action.heading.span)))
        else:
            assert isinstance(action, Idle)
            return self._idle()
        if b.kick is not None:
            out += self.assign_to("K", b.kick.node)
        else:
            out.append(a.assign("K", a.const(False), self.line(b.span)))
        return out
