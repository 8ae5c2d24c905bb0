"""The registry of assign-step kinds: each entry is the one home of what a kind of step means.

A `Kind` says how the step is written (its fields, each with its meaning and JSON Schema), how
it is read (`read`), checked (`check`), run by the auction (`plan`, and `values`: what the
compiled code works out for it on every step, from the robot's view), described in a replay's
header (`describe`), the decision record it writes into the trace (`record`, a type of
`runtime/records.py`) and how `teamplay trace` puts that record in words (`text`). The loader,
the checker, the compiler, the JSON Schema, the compiled team, the trace's reader and the docs
all read these entries; registering a kind twice fails.

The stages hand themselves to an entry's functions as the small protocols below say, so an
entry depends on none of them.
"""

from __future__ import annotations

import ast
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

from teamplay.engine.rules import Rules

from .. import nodes
from ..nodes import Span
from ..runtime.auction import PlanStep
from ..runtime.records import StepRecord
from ..strategy import AssignStep, Formula, Ref

if TYPE_CHECKING:  # (the checker's side of an entry: a protocol, in the checker's own module)
    from ..check.kinds import Checks

JSON = dict[str, Any]  # a JSON Schema, or a step's description in a replay's header


@dataclass(frozen=True, slots=True)
class Field:
    """A key a step of this kind takes: its meaning and the JSON Schema of its value."""

    name: str
    doc: str
    schema: JSON


@dataclass(frozen=True, slots=True)
class StepInfo:
    """One assign step as the replay's header describes it (`CompiledTeam.describe`)."""

    kind: str
    roles: tuple[str, ...]
    at: str = ""
    count: int | None = None
    by: str | tuple[str, ...] | None = None
    to: str | None = None


class Lowering(Protocol):
    """What an entry's compiled form asks of the assignment compiler."""

    rules: Rules
    loop_depth: int
    pending: list[ast.stmt]

    def line(self, span: Span) -> int: ...

    def captured(self, node: nodes.Node, body: list[ast.stmt]) -> ast.expr:
        """The value of a formula, its hoisted statements added to `body`."""
        ...

    def as_sent(self, key: str, now: ast.expr) -> ast.expr:
        """What I broadcast of `key` at my last step (`now` at the first)."""
        ...

    def broadcasts(self, key: str, value: ast.expr) -> None:
        """Send `value` under `key` beside the broadcast lets (the assignment's own)."""
        ...

    def listen(self) -> None:
        """The assignment reads what teammates broadcast."""
        ...

    def robot_set(self, node: nodes.Node) -> str: ...

    def per_robot(self, node: nodes.Node) -> tuple[list[ast.stmt], ast.expr]: ...


# (step index, the step, the team's role names, the number of robots a side) -> its plan step
Planner = Callable[[int, Any, tuple[str, ...], int], PlanStep]
# (the compiler, the step's index, the step, the statements before the auction) -> the step's
# values (key, below, margin, fallback point), from this robot's view
Valuer = Callable[[Lowering, int, Any, list[ast.stmt]], list[ast.expr]]
# (the record, the step as the header describes it, the team's role names, the robot's
# player number) -> a short phrase
Texter = Callable[[Any, StepInfo, tuple[str, ...], int], str]


@dataclass(frozen=True)
class Kind:
    """One kind of assign step."""

    name: str  # as the header's `steps` say it
    doc: str  # what a step of this kind gives, for the docs
    step: type  # its node in `dsl/strategy.py`
    written: str  # how it is written, for the docs: `role: {closest: point}`
    modes: tuple[str, ...]  # the keys that say a `role: {...}` step is of this kind
    fields: tuple[Field, ...]  # every key it takes (its modes first); () for a section step
    read: Callable[..., AssignStep | None]
    check: Callable[[Checks, Any, int, bool], None]
    plan: Planner
    values: Valuer | None = None  # None: the step needs no values (player, rest, learn)
    describe: Callable[[Any, Rules], JSON] | None = None  # beyond kind, roles and at
    record: type[StepRecord] | None = None  # None: the step writes no decision record
    text: Texter | None = None
    ranked: bool = False  # a `hysteresis` applies: the auction reads the team's claims
    claim: str = "keys"  # how the auction reads its claims (`runtime/auction._claims`)
    section: str | None = None  # written as `- name: {...}` (optimal, learn), not `role: {}`
    schema: JSON | None = None  # a section step's JSON Schema

    def roles(self, step: AssignStep) -> tuple[Ref, ...]:
        """The roles a step of this kind can give."""
        return step.roles_given()

    def formulas(self, step: AssignStep) -> Iterator[Formula]:
        return step.formulas()


KINDS: dict[str, Kind] = {}
_BY_STEP: dict[type, Kind] = {}


def register(kind: Kind) -> Kind:
    if kind.name in KINDS or kind.step in _BY_STEP:
        raise ValueError(f"assign-step kind {kind.name!r} registered twice")
    taken = {m for k in KINDS.values() for m in k.modes}
    if taken & set(kind.modes):
        raise ValueError(f"assign-step kind {kind.name!r}: a mode is another kind's")
    KINDS[kind.name] = kind
    _BY_STEP[kind.step] = kind
    return kind


def in_order(names: tuple[str, ...]) -> None:
    """Put the registry in this order (every kind named once)."""
    if sorted(names) != sorted(KINDS):
        raise ValueError(f"the kinds' order names {names}, the registry holds {tuple(KINDS)}")
    for name in names:
        KINDS[name] = KINDS.pop(name)


def modes() -> tuple[str, ...]:
    """Every key that says which kind a `role: {...}` step is, in the registry's order."""
    return tuple(m for k in KINDS.values() for m in k.modes)


def step_keys() -> set[str]:
    """Every key a `role: {...}` step may hold."""
    return {f.name for k in KINDS.values() for f in k.fields}


def kind_of(step: AssignStep) -> Kind:
    """The registry entry of a step."""
    return _BY_STEP[type(step)]
