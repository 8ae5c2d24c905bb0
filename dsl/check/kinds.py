"""What the checker's parts share: the type of a mistake, a formula's (type, unit), the names
in scope where a formula is typed."""

from __future__ import annotations

from dataclasses import dataclass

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
