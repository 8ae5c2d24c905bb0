"""What the checker's parts share: the type of a mistake, a formula's (type, unit), the names
in scope where a formula is typed, the checker's result (`Checked`), and what the parts that
check one section (the assign-step kinds, the `learn` step) ask of the checker (`Checks`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from .. import nodes
from ..diagnostics import ERROR, Diagnostic
from ..nodes import Span
from ..strategy import Formula, Ref, Strategy
from ..vocabulary import ROBOT, VECTOR, Function

ANY = "error"  # the type of an expression that already has a diagnostic: no cascades

Typed = tuple[str, str | None]  # (type, unit)


def vectorish(t: str) -> bool:
    return t in (VECTOR, ROBOT)


def signature(fn: Function) -> str:
    return ", ".join(p.name if p.required else f"{p.name}={p.default}" for p in fn.params)


@dataclass(frozen=True)
class Env:
    it: str | None = None  # the robot set `it` ranges over, inside an aggregate
    # names bound here: a let-function's arguments, a behaviour's parameters -> (type, unit);
    # a bound robot set also records its set kind
    bound: tuple[tuple[str, Typed, str | None], ...] = ()

    def lookup(self, name: str) -> tuple[Typed, str | None] | None:
        for bound_name, typed, kind in reversed(self.bound):
            if bound_name == name:
                return typed, kind
        return None

    def binding(self, name: str, typed: Typed, kind: str | None = None) -> Env:
        return Env(self.it, (*self.bound, (name, typed, kind)))

    def inside(self, it: str | None) -> Env:
        return Env(it, self.bound)


@dataclass
class Checked:
    """What the compiler needs: the strategy, node types, robot-set kinds and the let order."""

    strategy: Strategy
    diagnostics: list[Diagnostic]
    types: dict[int, str] = field(default_factory=dict)
    sets: dict[int, str] = field(default_factory=dict)  # id(node) -> "teammates" | "opponents"
    let_order: list[str] = field(default_factory=list)
    let_types: dict[str, str] = field(default_factory=dict)
    # id(call of a let-function) -> its expansion: the function's formula, arguments bound
    expanded: dict[int, nodes.Node] = field(default_factory=dict)
    # a behaviour's parameters: name -> (type, unit), as its uses give them
    behaviour_params: dict[str, dict[str, Typed]] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return not any(d.severity == ERROR for d in self.diagnostics)


class Checks(Protocol):
    """What checking one assign step asks of the team's checker."""

    s: Strategy
    out: list[Diagnostic]
    team_size: int
    checked: Checked

    def report(self, code: str, message: str, span: Span, hint: str | None = None) -> None: ...

    def role(self, ref: Ref) -> None:
        """TP108 when the step names a role the team does not define."""
        ...

    def formula(
        self, f: Formula | None, want: str | None, what: str = "", env: Env | None = None
    ) -> Typed: ...

    def expr(self, node: nodes.Node, env: Env) -> Typed: ...

    def broadcast_let(self, ref: Ref, step: str) -> None:
        """The let a step ranks by must be broadcast."""
        ...

    def hysteresis(self, f: Formula | None) -> None:
        """A margin: a number, and never a negative constant."""
        ...
