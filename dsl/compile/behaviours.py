"""Behaviours to statements that set the command: `H` (heading), `SP` (speed), `K` (kick).

Traced (`teamplay match --replay`), each place a command can come from (a motor behaviour at
the end of a chain of roles, uses, select cases and table actions) also records its number in
`S.branch`; `branches` says, for each number, the chain and the file and line it ends at.
"""

from __future__ import annotations

import ast
from typing import NamedTuple

from teamplay.engine.rules import Rules

from .. import nodes
from ..check.kinds import Checked
from ..nodes import Span
from ..strategy import Behaviour, Case, Idle, Move, Select, Steer, Table, Use
from ..vocabulary import ROBOTS
from . import pyast as a
from .expressions import ExpressionCompiler


class Branch(NamedTuple):
    """Where a command came from: the chain of behaviours and cases, and the file and line."""

    path: str
    file: str
    line: int


class BehaviourCompiler(ExpressionCompiler):
    def __init__(self, checked: Checked, rules: Rules, trace: bool = False) -> None:
        super().__init__(checked, rules)
        self.tables = 0  # `table` behaviours compiled so far: each gets its own index local
        self.trace = trace
        self.branches: list[Branch] = []
        self._path: list[str] = []

    def behaviour(self, b: Behaviour, label: str | None = None) -> list[ast.stmt]:
        self._path.append(label or b.name)  # (its arguments, if any, are bound by `run`)
        try:
            return self._behaviour(b)
        finally:
            self._path.pop()

    def _branch(self, span: Span, last: str = "") -> list[ast.stmt]:
        """`S.branch = n` (traced only): the command comes from here."""
        if not self.trace:
            return []
        path = " > ".join([*self._path, last] if last else self._path)
        self.branches.append(Branch(path, span.path, span.line))
        target = ast.Attribute(value=a.name("S"), attr="branch", ctx=ast.Store())
        return [ast.Assign(targets=[target], value=a.const(len(self.branches) - 1))]

    def _behaviour(self, b: Behaviour) -> list[ast.stmt]:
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

    def _composite(self, b: Behaviour) -> list[ast.stmt]:
        action = b.action
        if isinstance(action, Use):
            return self.run(action)
        if isinstance(action, Select):
            return self._select(list(action.cases))
        assert isinstance(action, Table)
        return self._table(action)

    def run(self, use: Use) -> list[ast.stmt]:
        """The behaviour a `use` names, written out here: each argument computed once into a
        local that the behaviour's parameter stands for (a robot set: its locals)."""
        target = self.known(use.target.name)
        if not target.params:
            return self.behaviour(target)
        out: list[ast.stmt] = []
        scope: dict[str, str] = {}
        for param, arg in zip(target.params, use.args):
            if self.checked.types.get(id(arg.node)) == ROBOTS:
                pre, holder = self.capture_set(arg.node)
                out += pre
            else:
                holder = self.temp("_u")
                out += self.assign_to(holder, arg.node)
            scope[param] = holder
        saved = self.bound
        self.bound = [{}, scope]  # a behaviour sees its parameters, not the caller's
        label = f"{target.name}({', '.join(arg.text for arg in use.args)})"
        try:
            return out + self.behaviour(target, label)
        finally:
            self.bound = saved

    def capture_set(self, node: nodes.Node) -> tuple[list[ast.stmt], str]:
        saved, self.pending = self.pending, []
        try:
            holder = self.robot_set(node)
            return self.pending, holder
        finally:
            self.pending = saved

    def _table(self, table: Table) -> list[ast.stmt]:
        index_name = f"IDX{self.tables}"
        self.tables += 1
        pre, state = self.capture(table.state.node)
        index = a.call("_clamp_index", state, a.const(len(table.actions) - 1))
        chain: list[ast.stmt] = self.run(table.actions[-1])
        for i in range(len(table.actions) - 2, -1, -1):
            test = a.compare(a.name(index_name), ast.Eq(), a.const(i))
            body = self.run(table.actions[i])
            chain = [ast.If(test=test, body=body, orelse=chain)]
        return [*pre, a.assign(index_name, index, self.line(table.state.span)), *chain]

    def _select(self, cases: list[Case]) -> list[ast.stmt]:
        case, rest = cases[0], cases[1:]
        body = self.behaviour(case.behaviour)
        if case.when is None:
            return body
        orelse = self._select(rest) if rest else self._idle(case.behaviour.span, "(no case holds)")
        pre, test = self.capture(case.when.node)
        node = ast.If(test=test, body=body, orelse=orelse)
        node.lineno = self.line(case.when.span)
        return [*pre, node]

    def _idle(self, span: Span, label: str = "") -> list[ast.stmt]:
        """Nothing to do (no case holds): keep the heading and stop."""
        return [
            *self._branch(span, label),
            a.assign("H", self.value("heading"), 1),
            a.assign("SP", a.const(0.0), 1),
            a.assign("K", a.const(False), 1),
        ]

    def _motor(self, b: Behaviour) -> list[ast.stmt]:
        out: list[ast.stmt] = []
        heading = self.value("heading")
        action = b.action
        if isinstance(action, Move):
            line = self.line(action.vector.span)
            out += self.assign_to("M", action.vector.node)
            steer = ast.IfExp(test=a.name("M"), body=a.call("_phase", a.name("M")), orelse=heading)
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
            return self._idle(b.span)
        if b.kick is not None:
            out += self.assign_to("K", b.kick.node)
        else:
            out.append(a.assign("K", a.const(False), self.line(b.span)))
        return [*self._branch(b.span), *out]
