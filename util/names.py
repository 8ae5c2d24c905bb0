"""Names a user mistyped: the one "did you mean" of the whole project."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


def closest_name(name: str, pool: Iterable[str], cutoff: float = 0.6) -> str | None:
    """The name in `pool` that `name` most likely misspells, or None."""
    close = difflib.get_close_matches(str(name), [str(p) for p in pool], n=1, cutoff=cutoff)
    return close[0] if close else None


def did_you_mean(name: str, pool: Iterable[str]) -> str | None:
    """ "did you mean `x`?" for the closest name in `pool`, or None when nothing is close."""
    close = closest_name(name, pool)
    return f"did you mean `{close}`?" if close else None
