"""Units of formulas: m, s, rad and their products and quotients (m/s is a speed, m / (m/s)
is seconds); WEIGHTED for anything a param without a declared unit multiplies."""

from __future__ import annotations

WEIGHTED = "?"  # the unit of a param with no declared unit, and of anything it multiplies


def real_unit(unit: str | None) -> bool:
    return unit is not None and unit != WEIGHTED


def _powers(unit: str) -> dict[str, int]:
    """ "m/s" as {"m": 1, "s": -1}; "m*m" or "m^2" as {"m": 2}."""
    out: dict[str, int] = {}
    top, _, bottom = unit.partition("/")
    for sign, part in ((1, top), (-1, bottom)):
        for factor in filter(None, part.split("*")):
            base, _, power = factor.partition("^")
            if base != "1":
                out[base] = out.get(base, 0) + sign * (int(power) if power else 1)
    return out


def _unit_text(powers: dict[str, int]) -> str | None:
    def side(sign: int) -> str:
        parts = [b if abs(n) == 1 else f"{b}^{abs(n)}" for b, n in sorted(powers.items())]
        kept = [t for t, (_, n) in zip(parts, sorted(powers.items())) if n * sign > 0]
        return "*".join(kept)

    top, bottom = side(1), side(-1)
    if not top and not bottom:
        return None
    return f"{top or '1'}/{bottom}" if bottom else top


def product_unit(ua: str | None, ub: str | None, divide: bool = False) -> str | None:
    """The unit of a product (or quotient): a plain number keeps the other's unit, two units
    combine (m / (m/s) is s); a weighted one makes the result weighted."""
    if ua is None and ub is None:
        return None
    if WEIGHTED in (ua, ub):
        return WEIGHTED
    powers = _powers(ua) if ua else {}
    for base, n in (_powers(ub) if ub else {}).items():
        powers[base] = powers.get(base, 0) + (-n if divide else n)
    return _unit_text({b: n for b, n in powers.items() if n})
