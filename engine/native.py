"""teamplay's optional native code: C extensions built at install time when a C compiler is at
hand, each bit for bit the Python it stands in for.

- `teamplay.engine._kinematics` (`engine/_kinematics.c`): `World.move_robots`;
- `teamplay.dsl._kernels` (`dsl/_kernels.c`, loaded by `teamplay.dsl.native`): the
  vocabulary's hottest built-ins and the auction's hot path.

Without a compiler the install still works and the Python runs; results are the same either
way (tests/engine/test_physics.py, tests/dsl/test_kernels.py). `TEAMPLAY_PURE_PYTHON=1` in the
environment turns the native code off.
"""

from __future__ import annotations

import importlib
import os
from types import ModuleType

PURE = os.environ.get("TEAMPLAY_PURE_PYTHON", "") not in ("", "0")


def load(name: str) -> ModuleType | None:
    """The native module `name`, or None when it was not built or is turned off."""
    if PURE:
        return None
    try:
        return importlib.import_module(name)
    except ImportError:  # built without a C compiler
        return None
