"""teamplay's optional native code: C extensions built at install time when a C compiler is at
hand, each bit for bit the Python it stands in for.

- `teamplay.engine._kinematics` (`engine/_kinematics.c`): `World.move_robots`;
- `teamplay.dsl._kernels` (`dsl/_kernels.c`, loaded by `teamplay.dsl.native`): the
  vocabulary's hottest built-ins and the auction's hot path.

Without a compiler the install still works and the Python runs; results are the same either
way (tests/engine/test_physics.py, tests/dsl/test_kernels.py). `TEAMPLAY_PURE_PYTHON=1` in the
environment turns the native code off. `TEAMPLAY_NATIVE_STRICT=1` makes an input that does not
have a kernel's interface an error instead of a silent hand-over to the Python (the tests run
whole matches so): a value the fast path does not handle (inf, nan) is still handed over.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Iterator
from contextlib import contextmanager
from types import ModuleType

PURE = os.environ.get("TEAMPLAY_PURE_PYTHON", "") not in ("", "0")
STRICT = os.environ.get("TEAMPLAY_NATIVE_STRICT", "") not in ("", "0")
_LOADED: list[ModuleType] = []


def load(name: str) -> ModuleType | None:
    """The native module `name`, or None when it was not built or is turned off."""
    if PURE:
        return None
    try:
        module = importlib.import_module(name)
    except ImportError:  # built without a C compiler
        return None
    module.set_strict(STRICT)
    _LOADED.append(module)
    return module


@contextmanager
def strict(on: bool = True) -> Iterator[None]:
    """Within the block, inputs without a kernel's interface are errors (`on`) or not."""
    for module in _LOADED:
        module.set_strict(on)
    try:
        yield
    finally:
        for module in _LOADED:
            module.set_strict(STRICT)
