"""Numbers as files hold them."""

from __future__ import annotations


def milli(value: float) -> int | None:
    """A number in thousandths, truncated toward zero, as the decision trace holds it (1.25 s is
    1250); None for inf and nan (and a number too big to scale), which JSON cannot hold."""
    scaled = value * 1e3
    return int(scaled) if scaled - scaled == 0 else None
