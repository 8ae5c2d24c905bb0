"""Numbers as files hold them: how big a number a file may write, the range each field takes,
and the thousandths the decision trace holds."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

# The largest number a file may write (an integer or a float, in YAML or in a formula); past it
# arithmetic on floats overflows. `.inf` is infinity, taken only where a field says so.
LARGEST = 1e300
# An integer literal with more digits than this is refused before it is converted (so that no
# literal can reach the 4,300-digit limit of Python's integer conversion).
MAX_DIGITS = 301

# What a scientist writes: YAML 1.1 needs a dot in a float (`1.0e-3`), YAML 1.2 and every
# programming language do not (`1e-3`, `1E5`, `+2e+3`, `.5e1`).
EXPONENT_FLOAT = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$")


def too_large(text: str, value: float | int) -> str | None:
    """What is wrong with a number literal `text` read as `value`, or None: past `LARGEST`, or
    a float literal that overflowed to infinity (only `.inf` spells infinity)."""
    spelt_inf = text.strip().lstrip("+-").lower() == ".inf"
    if abs(value) <= LARGEST or value != value or (math.isinf(value) and spelt_inf):
        return None
    return f"number {_short(text)} is out of range; numbers are between -1e300 and 1e300"


def integer_too_long(text: str) -> str | None:
    """What is wrong with an integer literal too long to convert, or None."""
    digits = text.strip().lstrip("+-").replace("_", "").lstrip("0")
    if len(digits) > MAX_DIGITS:
        return (
            f"number with {len(digits)} digits is out of range; numbers are between -1e300 "
            "and 1e300"
        )
    return None


def _short(text: str) -> str:
    text = text.strip()
    return text if len(text) <= 24 else f"{text[:10]}…{text[-6:]} ({len(text)} characters)"


@dataclass(frozen=True, slots=True)
class Range:
    """The numbers a field takes: from `low` to `high` (each end included unless `*_open`),
    whole numbers only with `whole`; `unit` names what they count (s, m, steps). NaN is never in
    a range, infinity only when `high` is infinite."""

    low: float
    high: float
    unit: str = ""
    low_open: bool = False
    whole: bool = False

    def __str__(self) -> str:
        unit = f" {self.unit}" if self.unit else ""
        kind = "a whole number" if self.whole else "a number"
        if self.high == math.inf:
            low = "greater than" if self.low_open else "at least"
            return f"{kind} {low} {_g(self.low)}{unit} (.inf allowed)"
        if self.low_open:
            return f"{kind} greater than {_g(self.low)} and at most {_g(self.high)}{unit}"
        return f"{kind} from {_g(self.low)} to {_g(self.high)}{unit}"

    def problem(self, value: object) -> str | None:
        """Why `value` is not in the range (`must be ..., got ...`), or None when it is."""
        number = isinstance(value, int | float) and not isinstance(value, bool)
        if not number:
            return f"must be {self}, got {value!r}"
        assert isinstance(value, int | float)
        if self.whole and not isinstance(value, int):
            return f"must be {self}, got {_g(value)}"
        low_ok = value > self.low if self.low_open else value >= self.low
        if math.isnan(value) or not low_ok or value > self.high:
            return f"must be {self}, got {_g(value)}"
        return None

    def contains(self, value: object) -> bool:
        return self.problem(value) is None


def _g(value: float | int) -> str:
    if isinstance(value, int) and not isinstance(value, bool):
        return str(value) if abs(value) < 10**15 else f"{value:.6g}"
    if value == math.inf:
        return ".inf"
    if value == -math.inf:
        return "-.inf"
    if math.isnan(value):
        return ".nan"
    return f"{value:g}"


def milli(value: float) -> int | None:
    """A number in thousandths, truncated toward zero, as the decision trace holds it (1.25 s is
    1250); None for inf and nan (and a number too big to scale), which JSON cannot hold."""
    scaled = value * 1e3
    return int(scaled) if scaled - scaled == 0 else None
