"""The language's native kernels (`dsl/_kernels.c`): the vocabulary's hottest built-ins and the
auction's hot path in C, bit for bit their Python references (see `teamplay.engine.native`).

Each kernel handles the inputs a match gives it (complex numbers with finite parts, plain
floats, an auction of `players`, `rest` and one-winner `keys` steps) and hands anything else,
arguments and all, to its Python reference, which returns or raises what it always did.

They follow CPython's complex arithmetic up to 3.13 (a float operand becomes a complex with
imaginary part 0.0); Python 3.14 changed those rules, so there the references run.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any, TypeVar

from teamplay.engine.native import load, strict

_kernels = load("teamplay.dsl._kernels") if sys.version_info < (3, 14) else None

ACTIVE = _kernels is not None
F = TypeVar("F", bound=Callable[..., Any])

__all__ = ["ACTIVE", "native", "provide", "strict", "total"]


def total(reference: Callable[[Any], float]) -> Callable[[Any], float]:
    """The kernel for `length` (abs() that does not overflow), or its Python `reference`."""
    if _kernels is None:
        return reference
    fast: Callable[[Any], float] = _kernels.length
    return fast


def native(name: str, reference: F) -> F:
    """The kernel `name`, handing what it does not handle to `reference`; or `reference`."""
    if _kernels is None:
        return reference
    _kernels.register(name, reference)
    fast: F = getattr(_kernels, name)
    return fast


def provide(name: str, value: object) -> None:
    """Give the kernels a Python object they build their results with (a record type)."""
    if _kernels is not None:
        _kernels.register(name, value)
