"""Compile a checked strategy into the step function its robots run.

The checked AST is translated into a Python *AST* (never text) for one function
`step(percept, inbox, state, attack)`, compiled once per strategy and rules. No user text
reaches `eval` or `exec`: names in the generated code are the compiler's own and user names
appear only after the checker has resolved them, numbers only as constants. The stages:
`expressions` (formulas), `behaviours` (the command), `assignment` (the auction and a `learn`
step), `function` (the whole function), `optimise` (what makes it fast without changing a
result). The code's namespace is built from the vocabulary and the runtime.
"""

from __future__ import annotations

import ast
import builtins
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from teamplay.engine.rules import Rules

from ..check.kinds import Checked
from ..runtime import auction
from ..runtime.helpers import clamp_index, held_for, keep, marked, recall, reward, since
from ..vocabulary import FUNCTIONS, HELPERS, OPERATORS
from ..vocabulary.numbers import length
from .behaviours import Branch
from .function import Generator

__all__ = ["Branch", "Compiled", "Generator", "compile_step", "namespace"]

_BUILTINS = ("complex", "abs", "float", "int", "zip", "min", "max", "tuple")


def namespace() -> dict[str, Any]:
    """What generated code may name: built-ins as `F_<name>`, the operators, the templates'
    helpers, the runtime (auction, broadcasts) and a few Python built-ins, nothing else."""
    return {
        **{f"F_{name}": fn.call for name, fn in FUNCTIONS.items() if fn.impl is not None},
        **OPERATORS,
        **HELPERS,
        "_heard": auction.heard,
        "_listen": auction.listen,
        "_assign": auction.assign,
        "_claims": auction.claims,
        "_clamp_index": clamp_index,
        "_reward": reward,
        "_recall": recall,
        "_keep": keep,
        "_held_for": held_for,
        "_since": since,
        "_marked": marked,
        # `abs` is the one that does not overflow (inf for a vector too long for a float)
        "__builtins__": {**{name: getattr(builtins, name) for name in _BUILTINS}, "abs": length},
    }


@dataclass(frozen=True)
class Compiled:
    """A strategy's step function for one set of rules, and what it needs to run."""

    step: Callable[..., Any]
    lines: tuple[tuple[str, int], ...]  # generated line number -> (file, line) of the formula
    plan: auction.Plan
    static: bool  # the assignment depends on player numbers alone
    branches: tuple[Branch, ...] = ()  # traced: where each command can come from
    slots: int = 0  # memory formulas: the robot keeps one value each from step to step


def compile_step(
    checked: Checked, rules: Rules, filename: str, lets_only: bool = False, trace: bool = False
) -> Compiled:
    """The step function; `trace` makes one that also records the robot's decisions (in its
    state: `why`, `branch`) at some cost, for replays."""
    generator = Generator(checked, rules, trace)
    module = generator.function(lets_only=lets_only)
    code = compile(module, filename=filename, mode="exec")
    names = namespace()
    names["PLAN"] = generator.plan()
    exec(code, names)  # the code object was built from our AST above, never from text
    return Compiled(
        names["step"],
        tuple(generator.lines),
        names["PLAN"],
        generator.is_static(),
        tuple(generator.branches),
        len(generator.memory),
    )


def source(checked: Checked, rules: Rules) -> str:
    """The generated function as Python source, for reading (never executed)."""
    return ast.unparse(Generator(checked, rules).function())
