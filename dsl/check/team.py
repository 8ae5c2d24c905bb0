"""The whole file's rules: names that hide built-ins, let order and cycles, behaviours and what
they `use`, broadcasts, the assignment steps, and what is never used."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from pathlib import Path

from teamplay.util.names import did_you_mean

from .. import nodes
from ..diagnostics import Diagnostic
from ..kinds.base import kind_of
from ..nodes import Span
from ..parser import KEYWORDS
from ..strategy import (
    Behaviour,
    Formula,
    Move,
    Param,
    PlayerStep,
    Ref,
    RestStep,
    Select,
    Steer,
    Strategy,
    Table,
    Use,
)
from ..vocabulary import BOOLEAN, FUNCTIONS, NUMBER, ROBOT, VALUES, VECTOR
from .expressions import ExpressionChecker
from .kinds import ANY, Checked, Env
from .units import real_unit


class TeamChecker(ExpressionChecker):
    def __init__(self, strategy: Strategy, team_size: int) -> None:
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
        for name, function in s.functions.items():
            self._shadow(name, function.span, "let-function")
            if name in s.params:
                self.report("TP002", f"`{name}` is both a param and a let-function", function.span)
            for given in function.params:
                self._shadow(given, function.span, f"parameter of `{name}`")
        for name, b in s.behaviours.items():
            for given in b.params:
                self._shadow(given, b.span, f"parameter of `{name}`")
        self._lets()
        self._behaviours()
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
        for name, function in s.functions.items():
            if name not in self.used and function.span.path == s.path:
                self.report("TP112", f"let-function `{name}` is never used", function.span)

    # ------------------------------------------------------------------ lets

    def _function_lets(self) -> dict[str, set[str]]:
        """The lets each let-function reads, through the let-functions it calls too."""
        functions = self.s.functions
        direct = {}
        for name, fn in functions.items():
            walked = list(_walk_now(fn.formula.node))
            names = {n.name for n in walked if isinstance(n, nodes.Name)} - set(fn.params)
            calls = {n.function for n in walked if isinstance(n, nodes.Call)} & set(functions)
            direct[name] = (names & set(self.s.lets), calls)
        out: dict[str, set[str]] = {}
        for name in functions:
            seen, todo, found = {name}, [name], set()
            while todo:
                lets, calls = direct[todo.pop()]
                found |= lets
                for call in calls - seen:
                    seen.add(call)
                    todo.append(call)
            out[name] = found
        return out

    def _lets(self) -> None:
        lets = self.s.lets
        through = self._function_lets()
        deps = {}
        for name, let in lets.items():
            walked = list(_walk_now(let.formula.node))
            names = {n.name for n in walked if isinstance(n, nodes.Name)}
            for call in (n.function for n in walked if isinstance(n, nodes.Call)):
                names |= through.get(call, set())
            deps[name] = sorted(d for d in names if d in lets)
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

    def _behaviours(self) -> None:
        """Every behaviour and role; one with parameters once its uses have typed them (each
        parameter the type its first use gives; a later use must agree)."""
        s = self.s
        for b in [*s.behaviours.values(), *s.roles.values()]:
            if not b.params:
                self._behaviour(b, Env())
        done: set[str] = set()
        while True:
            ready = [
                n
                for n, b in s.behaviours.items()
                if b.params and n not in done and n in self.checked.behaviour_params
            ]
            if not ready:
                break
            for name in ready:
                done.add(name)
                self._behaviour(s.behaviours[name], self._params_env(name))
        for name, b in s.behaviours.items():  # never used: its parameters have no type
            if b.params and name not in done:
                self._behaviour(b, self._params_env(name))

    def _params_env(self, name: str) -> Env:
        env = Env()
        typed = self.checked.behaviour_params.get(name, {})
        for param in self.s.behaviours[name].params:
            env = env.binding(param, typed.get(param, (ANY, None)))
        return env

    def _behaviour(self, b: Behaviour, env: Env) -> None:
        action = b.action
        if isinstance(action, Move):
            self.formula(action.vector, VECTOR, "`move`", env)
        elif isinstance(action, Steer):
            _, unit = self.formula(action.heading, NUMBER, "`heading`", env)
            if real_unit(unit) and unit != "rad":
                self.report(
                    "TP106",
                    f"`heading` is an angle (rad) but this is in {unit}",
                    action.heading.node.span,
                )
        elif isinstance(action, Use):
            self._use(action, env)
        elif isinstance(action, Table):
            self.formula(action.state, NUMBER, "`state`", env)
            for use in action.actions:
                self._use(use, env)
        elif isinstance(action, Select):
            for case in action.cases:
                self.formula(case.when, BOOLEAN, "`when`", env)
                self._behaviour(case.behaviour, env)
        self.formula(b.speed, NUMBER, "`speed`", env)
        self.formula(b.kick, BOOLEAN, "`kick`", env)

    def _use(self, use: Use, env: Env) -> None:
        """A `use` (or table action) with its arguments: as many as the behaviour's
        parameters, each of the type its first use gave."""
        target = self.s.behaviours.get(use.target.name) or self.s.roles.get(use.target.name)
        typed = [self.formula(arg, None, "", env) for arg in use.args]
        if target is None:
            return  # (TP108, from _uses)
        if len(use.args) != len(target.params):
            wanted = f"({', '.join(target.params)})" if target.params else "no arguments"
            self.report(
                "TP103",
                f"`{target.name}` takes {wanted}, but this `use` gives {len(use.args)}",
                use.target.span,
            )
            return
        known = self.checked.behaviour_params.setdefault(target.name, {})
        for param, arg, (t, unit) in zip(target.params, use.args, typed):
            if t == ANY:
                continue
            t = VECTOR if t == ROBOT else t
            if param not in known:
                known[param] = (t, unit)
            elif known[param][0] not in (t, ANY):
                self.report(
                    "TP105",
                    f"`{param}` of `{target.name}` is a {known[param][0]} where it is used "
                    f"first, but this gives a {t}",
                    arg.node.span,
                )

    def _uses(self) -> None:
        known = {**self.s.behaviours, **self.s.roles}
        misspelt = {*self.s.misspelt.get("behaviours", ()), *self.s.misspelt.get("roles", ())}
        for b in known.values():
            for ref in b.references():
                if ref.name not in known and ref.name not in misspelt:
                    self.report(
                        "TP108",
                        f"no behaviour or role named `{ref.name}`",
                        ref.span,
                        did_you_mean(ref.name, known),
                    )
        self._cycles(known)

    def _cycles(self, known: dict[str, Behaviour]) -> None:
        """TP118 for each cycle of behaviours running each other (`use`, select cases, table
        actions): the compiler writes each use out in place, so a cycle has no end."""
        state: dict[str, int] = {}  # 1 on the path, 2 done
        reported: set[frozenset[str]] = set()

        def visit(name: str, path: list[tuple[str, Ref | None]]) -> None:
            state[name] = 1
            for ref in known[name].references():
                if ref.name not in known:
                    continue
                if state.get(ref.name) == 1:
                    names = [n for n, _ in path] + [name]
                    cycle = names[names.index(ref.name) :] + [ref.name]
                    if frozenset(cycle) not in reported:
                        reported.add(frozenset(cycle))
                        self.report(
                            "TP118",
                            "behaviours run each other in a cycle: " + " -> ".join(cycle),
                            ref.span,
                            "end the chain with a case that moves, such as `- move: toward(ball)`",
                        )
                elif state.get(ref.name) is None:
                    visit(ref.name, [*path, (name, ref)])
            state[name] = 2

        for name in known:
            if state.get(name) is None:
                visit(name, [])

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
        """TP108 when an assignment step names a role that is not defined (and not written
        under a misspelt `roles`)."""
        if ref.name not in self.s.roles and ref.name not in self.s.misspelt.get("roles", ()):
            self.report(
                "TP108",
                f"no role named `{ref.name}`",
                ref.span,
                did_you_mean(ref.name, self.s.roles),
            )

    def _assign(self) -> None:
        s = self.s
        if not s.roles and "roles" not in s.misspelt:
            self.report(
                "TP002", "no `roles`: a team needs at least one role", Span(s.path, 1, 1, 1, 2)
            )
        if not s.assign and "assign" not in s.misspelt:
            self.report(
                "TP002",
                "no `assign` steps: say which robot takes which role, e.g. `- chase: {rest: true}`",
                Span(s.path, 1, 1, 1, 2),
            )
        assigned: set[str] = set()
        everyone_given: PlayerStep | RestStep | None = None
        players: set[int] = set()
        for index, step in enumerate(s.assign):
            if everyone_given is not None:
                self.report(
                    "TP119",
                    f"this step never gives a role: the step at line {everyone_given.span.line} "
                    "has already given every robot one",
                    step.span,
                )
            if isinstance(step, RestStep):
                everyone_given = everyone_given or step
            if isinstance(step, PlayerStep):
                players |= set(step.players)
                if players >= set(range(self.team_size)):
                    everyone_given = everyone_given or step
            kind = kind_of(step)
            kind.check(self, step, index, index == len(s.assign) - 1)
            assigned.update(r.name for r in kind.roles(step))
        self._never_assigned(assigned)

    def _never_assigned(self, assigned: set[str]) -> None:
        """TP109, at the role, or (a role from a base file that this file's `assign` no longer
        gives) at this file's `assign`, naming the base."""
        s = self.s
        if "assign" in s.misspelt:
            return
        for name, behaviour in s.roles.items():
            if name in assigned:
                continue
            here = s.assign_span
            if here is not None and behaviour.span.path != here.path:
                self.report(
                    "TP109",
                    f"role `{name}` (from {Path(behaviour.span.path).name}) is never assigned: "
                    "this `assign` does not give it",
                    here,
                    f"assign it, or take it out with `remove: [{name}]`",
                )
            else:
                self.report("TP109", f"role `{name}` is never assigned", behaviour.span)

    def hysteresis(self, f: Formula | None) -> None:
        """A margin: a number, and never a negative constant."""
        if f is None:
            return
        self.formula(f, NUMBER, "`hysteresis`")
        value = constant_value(f.node, self.s.params)
        if value is not None and not value >= 0:
            self.report(
                "TP113",
                f"`hysteresis` must be 0 or more (a margin the holder keeps), not {value:g}",
                f.node.span,
            )


def constant_value(node: nodes.Node, params: Mapping[str, Param]) -> float | None:
    """A formula's value when it is a number written out (or a param, or minus one)."""
    if isinstance(node, nodes.Number):
        return node.value
    if isinstance(node, nodes.Name) and node.name in params:
        value: float = params[node.name].value
        return value
    if isinstance(node, nodes.Unary) and node.op == "-":
        inner = constant_value(node.operand, params)
        return None if inner is None else -inner
    return None


def _walk_now(node: nodes.Node) -> Iterator[nodes.Node]:
    """The nodes a formula needs this step: all but the inside of `prev(...)`, which was
    worked out at the last step (so `v: 0.8 * prev(v) + 0.2 * dist(ball)` is no cycle)."""
    if isinstance(node, nodes.Call) and node.function == "prev":
        yield node
        return
    yield node
    for child in nodes.children(node):
        yield from _walk_now(child)
