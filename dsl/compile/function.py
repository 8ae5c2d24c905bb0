"""The generated function: `step(p, inbox, S, C_attack) -> (heading, speed, kick, message)`.

Its body: the goals a `learn` step hears, the assignment, the chosen role's behaviour, the
broadcast message; before them a prologue that fetches from the percept only what the body
reads (as each value's vocabulary entry says where it is), and each let placed where it is
first needed.
"""

from __future__ import annotations

import ast
import sys
from typing import Any

from teamplay.engine.rules import Rules

from ..check.kinds import Checked
from ..runtime.auction import CLAIM
from ..vocabulary import VALUES
from . import pyast as a
from .assignment import AssignmentCompiler
from .optimise import place_lets, prune


class Generator(AssignmentCompiler):
    def __init__(self, checked: Checked, rules: Rules, trace: bool = False) -> None:
        super().__init__(checked, rules, trace)
        self.needs_player = False  # the auction ranks by player number

    def function(self, lets_only: bool = False) -> ast.Module:
        """The module defining `step`; with `lets_only`, a `step` returning a dict of every let."""
        s = self.s
        order = self.checked.let_order
        lets = [self.assign_to(f"L_{name}", s.lets[name].formula.node) for name in order]
        if lets_only:
            values = ast.Dict(
                keys=[a.const(n) for n in order], values=[a.name(f"L_{n}") for n in order]
            )
            steps = [*self.memory_reads(), *self.memory_writes(), ast.Return(value=values)]
            body = place_lets(steps, dict(zip(order, lets)), set())
            return self._module(prune(self._prologue(), body), body)
        assign = self.assignment()
        roles = list(s.roles.values())
        dispatch: list[ast.stmt] = self.behaviour(roles[-1])
        for i in range(len(roles) - 2, -1, -1):
            test = a.compare(a.name("ROLE"), ast.Eq(), a.const(i))
            dispatch = [ast.If(test=test, body=self.behaviour(roles[i]), orelse=dispatch)]
        record = self._record(len(roles) > 1)
        ret = ast.Return(value=a.tuple_of([a.name("H"), a.name("SP"), a.name("K"), a.name("MSG")]))
        placed = dict(zip(order, lets))
        reads, writes = self.memory_reads(), self.memory_writes()  # (formulas known by now)
        steps = [*reads, *self.goals(), *assign, *dispatch, *record, *writes, ret]
        body = place_lets(steps, placed, set())
        return self._module(prune(self._prologue(), body), body)

    def _record(self, several_roles: bool) -> list[ast.stmt]:
        """What the robot remembers of this step, and its broadcast (`MSG`): the broadcast
        lets, and with a moving assignment its claim (`@role`, and what the assign steps
        broadcast of their own: distances for `closest` and `match` steps)."""
        s = self.s
        state = a.name("S")
        out: list[ast.stmt] = []
        role: ast.expr = a.name("ROLE") if several_roles else a.const(0)
        if several_roles and not self.is_static():
            changed = a.compare(role, ast.NotEq(), a.part(state, "current"))
            since = ast.Attribute(value=state, attr="since", ctx=ast.Store())
            step = a.part(a.name("p"), "step")
            out.append(
                ast.If(test=changed, body=[ast.Assign(targets=[since], value=step)], orelse=[])
            )
        out.append(
            ast.Assign(
                targets=[ast.Attribute(value=state, attr="current", ctx=ast.Store())], value=role
            )
        )
        keys: list[ast.expr | None] = [a.const(b.name) for b in s.broadcast]
        values: list[ast.expr] = [a.name(f"L_{b.name}") for b in s.broadcast]
        if several_roles and not self.is_static():
            keys.append(a.const(CLAIM))
            values.append(role)
            for key, value in self.sent.items():
                keys.append(a.const(key))
                values.append(value)
        if not keys:
            out.append(a.assign("MSG", a.const(None), 1))
            return out
        out.append(a.assign("MSG", ast.Dict(keys=keys, values=values), 1))
        sent = ast.Attribute(value=state, attr="sent", ctx=ast.Store())
        out.append(ast.Assign(targets=[sent], value=a.name("MSG")))
        return out

    def _prologue(self) -> list[ast.stmt]:
        """Fetch from the percept what the generated body uses (known once it is built)."""
        prologue: list[ast.stmt] = []
        if self.listens:
            listen = a.call("_listen", a.name("S"), a.name("p"), a.name("inbox"))
            prologue.append(a.assign("_", listen, 1))
        for name in sorted(self.used_values):
            source = VALUES[name].source
            fetched: ast.expr = a.part(a.name("p"), source.detail)
            if source.convert == "float":
                fetched = a.call("float", fetched)
            prologue.append(a.assign(f"V_{name}", fetched, 1))
        if self.needs_player:
            prologue.append(a.assign("V_player_int", a.part(a.name("p"), "player"), 1))
        return prologue + self._sets()

    def _sets(self) -> list[ast.stmt]:
        """`T_<set>` (the vectors) and `P_<set>` (the player numbers) of every robot set."""
        used = set(self.used_sets)
        for name in list(used):
            used.update(VALUES[name].source.parts)
        out: list[ast.stmt] = []
        for name, value in VALUES.items():
            source = value.source
            if source.kind != "set" or (name not in used and name != "teammates"):
                continue
            if source.parts:
                vectors: ast.expr = a.name(f"T_{source.parts[0]}")
                players: ast.expr = a.call("tuple", a.name(f"P_{source.parts[0]}"))
                for part in source.parts[1:]:
                    vectors = a.binop(vectors, ast.Add(), a.name(f"T_{part}"))
                    players = a.binop(players, ast.Add(), a.name(f"P_{part}"))
            else:
                vectors = a.part(a.name("p"), source.detail)
                if source.players == "range":
                    players = a.const(tuple(range(self.rules.team_size)))
                else:
                    assert source.players is not None
                    players = a.part(a.name("p"), source.players)
            out.append(a.assign(f"P_{name}", players, 1))
            if name in used:
                out.append(a.assign(f"T_{name}", vectors, 1))
        return out

    def _module(self, prologue: list[ast.stmt], body: list[ast.stmt]) -> ast.Module:
        since_312: dict[str, Any] = {"type_params": []} if sys.version_info >= (3, 12) else {}
        fn = ast.FunctionDef(
            name="step",
            args=ast.arguments(
                posonlyargs=[],
                args=[ast.arg(arg=n) for n in ("p", "inbox", "S", "C_attack")],
                kwonlyargs=[],
                kw_defaults=[],
                defaults=[],
            ),
            body=[*prologue, *body],
            decorator_list=[],
            returns=None,
            **since_312,
        )
        fn.lineno = 1
        module = ast.fix_missing_locations(ast.Module(body=[fn], type_ignores=[]))
        for node in ast.walk(module):  # children placed after their parent's start line
            if not isinstance(node, ast.stmt | ast.expr):
                continue
            if node.end_lineno is None or node.end_lineno < node.lineno:
                node.end_lineno = node.lineno
            if node.end_lineno == node.lineno and (node.end_col_offset or 0) < node.col_offset:
                node.end_col_offset = node.col_offset
        return module
