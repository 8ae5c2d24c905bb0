"""The registry of built-ins: each entry is the one home of what a name means.

A `Value` says its type, unit and doc, and where the compiled code finds it (`Source`). A
`Function` says its parameters, result type and unit and doc, its implementation, the inputs
the compiler appends after the arguments (`needs`), whether it takes or gives field points
rather than egocentric vectors (`frame`), an inline template where writing it out in place is
faster than a call, and the native kernel that stands in for it. The checker, the compiler, the
docs and the tests all read these entries; registering a name twice fails.
"""

from __future__ import annotations

import ast
import functools
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..native import native

NUMBER, VECTOR, BOOLEAN, ROBOTS, ROBOT = "number", "vector", "boolean", "robots", "robot"
ROLE = "role"  # one of the team's roles: `role`, `it.role`, a role's name
TYPES = (NUMBER, VECTOR, BOOLEAN, ROBOTS, ROBOT, ROLE)

# an inline template: (prefix for its temporaries, argument expressions) -> an expression that
# does exactly the operations of the implementation
Template = Callable[..., ast.expr]


@dataclass(frozen=True, slots=True)
class Source:
    """Where compiled code finds a value: a percept attribute (`convert`ed), a rule, a
    constant, the controller's context (`attack`), or a robot set's vectors and numbers."""

    kind: str  # "percept", "rule", "const", "context", "set", "state" (the robot's memory)
    detail: str
    convert: str | None = None  # "float": the percept holds an int or a bool
    players: str | None = None  # a set: the percept attribute of its player numbers, or "range"
    parts: tuple[str, ...] = ()  # a set made of other sets, in order


def percept(attribute: str, convert: str | None = None) -> Source:
    return Source("percept", attribute, convert)


def rule(name: str) -> Source:
    return Source("rule", name)


def constant(value: float | complex) -> Source:
    return Source("const", repr(value))


@dataclass(frozen=True, slots=True)
class Value:
    """A built-in name: what it is, and where the compiled code finds it."""

    name: str
    type: str
    unit: str | None
    doc: str
    source: Source


@dataclass(frozen=True, slots=True)
class Param:
    name: str
    type: str  # a type, or "number|vector" for either
    default: object = None  # None: required; "me", "none", "true" or a number
    per_robot: bool = False  # evaluated once per robot of the first argument, with `it`
    doc: str = ""
    frame: str = "ego"  # "field": the implementation takes the absolute point (position + v)

    @property
    def required(self) -> bool:
        return self.default is None


@dataclass(frozen=True)
class Function:
    name: str
    params: tuple[Param, ...]
    returns: str  # a type, or "same" (the type of the per-robot argument)
    unit: str | None  # a unit, "same" (of the first argument), "per_robot" or None
    doc: str
    impl: Callable[..., Any] | None = field(default=None, compare=False, repr=False)
    needs: tuple[str, ...] = ()  # appended inputs: "value:<built-in value>" or "rule:<field>"
    frame: str = "ego"  # "field": the implementation gives an absolute point
    inline: Template | None = field(default=None, compare=False, repr=False)
    kernel: Callable[..., Any] | None = field(default=None, compare=False, repr=False)
    aggregate: str | None = None  # how the compiler expands a per-robot aggregate
    variadic: bool = False  # takes two or more of its one parameter
    subject: str = ""  # the section of docs/vocabulary.md that lists it
    memory: str | None = None  # "prev", "held_for", "since": kept from step to step

    @property
    def call(self) -> Callable[..., Any]:
        """What compiled code calls: the native kernel, or the implementation."""
        fn = self.kernel or self.impl
        assert fn is not None, f"{self.name} is expanded by the compiler, not called"
        return fn

    @property
    def foldable(self) -> bool:
        """Computed once at compile time when every argument is a constant: a pure function
        that reads nothing of the percept."""
        reads = any(n.startswith("value:") for n in self.needs) or self.frame == "field"
        reads = reads or any(p.frame == "field" for p in self.params)
        return self.impl is not None and not reads


VALUES: dict[str, Value] = {}
FUNCTIONS: dict[str, Function] = {}


def value(name: str, type_: str, unit: str | None, source: Source, doc: str) -> None:
    if name in VALUES or name in FUNCTIONS:
        raise ValueError(f"vocabulary name {name!r} registered twice")
    VALUES[name] = Value(name, type_, unit, doc, source)


def function(
    name: str,
    params: list[Param],
    returns: str,
    unit: str | None,
    doc: str,
    impl: Callable[..., Any] | None = None,
    *,
    needs: tuple[str, ...] = (),
    frame: str = "ego",
    inline: Template | None = None,
    kernel: str | None = None,
    aggregate: str | None = None,
    variadic: bool = False,
    subject: str = "",
    memory: str | None = None,
) -> None:
    """Register a function; `kernel` names its native twin in `dsl/_kernels.c`."""
    if name in VALUES or name in FUNCTIONS:
        raise ValueError(f"vocabulary name {name!r} registered twice")
    fast = native(kernel, impl) if kernel is not None and impl is not None else None
    FUNCTIONS[name] = Function(
        name,
        tuple(params),
        returns,
        unit,
        doc,
        impl,
        needs,
        frame,
        inline,
        fast,
        aggregate,
        variadic,
        subject,
        memory,
    )


def functions_of(subject: str) -> Callable[..., None]:
    """`function` for one subject's module: its entries are listed under `subject` in the docs."""
    return functools.partial(function, subject=subject)


def p(
    name: str,
    type_: str,
    default: object = None,
    doc: str = "",
    per_robot: bool = False,
    frame: str = "ego",
) -> Param:
    return Param(name, type_, default, per_robot, doc, frame)
