"""The native kernels (`engine/_kernels.c`): the robots' kinematics, the vocabulary's hottest
built-ins and the auction's hot path in C, bit for bit their Python references.

teamplay is installed with them when a C compiler is at hand and runs the Python references
otherwise; results are the same either way (tests/dsl/test_kernels.py). Each kernel handles the
inputs a match gives it (complex numbers with finite parts, plain floats, an auction of
`players`, `rest` and one-winner `keys` steps) and hands anything else, arguments and all, to
its Python reference, which returns or raises what it always did. `TEAMPLAY_PURE_PYTHON=1` in
the environment turns them off.

They follow CPython's complex arithmetic up to 3.13 (a float operand becomes a complex with
imaginary part 0.0); Python 3.14 changed those rules, so there the references run.
"""

from __future__ import annotations

import os
import sys

_kernels = None
if os.environ.get("TEAMPLAY_PURE_PYTHON", "") in ("", "0") and sys.version_info < (3, 14):
    try:
        from . import _kernels  # type: ignore[no-redef]
    except ImportError:  # built without a C compiler
        _kernels = None

ACTIVE = _kernels is not None


def kernel(name: str):
    """The kernel `name`, or None without the kernels (for kernels that tell their caller when
    they leave the work to it, such as `move_robots`)."""
    return None if _kernels is None else getattr(_kernels, name)


def native(name: str, reference):
    """The kernel `name`, handing what it does not handle to `reference`; or `reference`."""
    if _kernels is None:
        return reference
    _kernels.register(name, reference)
    return getattr(_kernels, name)
