"""Geometry: lengths, directions, points on the field and the paper's grid of cells.

Vectors are Python complex numbers x + yj, egocentric (from the robot's centre) in the field's
global orientation, in metres. Functions marked `frame="field"` take or give absolute field
points; the compiler converts with the robot's position.
"""

from __future__ import annotations

import ast
import cmath
import math

from teamplay.util.angles import wrap_angle

from .inline import bind, binop, call, const, name, part
from .numbers import length
from .registry import NUMBER, ROBOTS, VECTOR, functions_of, p

INF = math.inf


def unit_vector(v: complex) -> complex:
    d = length(v)
    return v / d if d > 0.0 else 0j


def _inline_unit(t: str, v: ast.expr) -> ast.expr:
    """`u / d if (d := abs(u)) > 0.0 else 0j`: unit_vector written out."""
    first, u = bind(f"{t}u", v)
    length = ast.NamedExpr(target=ast.Name(id=f"{t}d", ctx=ast.Store()), value=call("abs", first))
    return ast.IfExp(
        test=ast.Compare(left=length, ops=[ast.Gt()], comparators=[const(0.0)]),
        body=binop(u, ast.Div(), name(f"{t}d")),
        orelse=const(0j),
    )


def _dot(a: complex, b: complex) -> float:
    return a.real * b.real + a.imag * b.imag


def _inline_dot(t: str, a: ast.expr, b: ast.expr) -> ast.expr:
    """`a.real * b.real + a.imag * b.imag`."""
    a_first, a_later = bind(f"{t}a", a)
    b_first, b_later = bind(f"{t}b", b)
    return binop(
        binop(part(a_first, "real"), ast.Mult(), part(b_first, "real")),
        ast.Add(),
        binop(part(a_later, "imag"), ast.Mult(), part(b_later, "imag")),
    )


def _angle_between(a: complex, b: complex) -> float:
    return abs(wrap_angle(cmath.phase(b) - cmath.phase(a)))


def _inline_angle_between(t: str, a: ast.expr, b: ast.expr) -> ast.expr:
    """`abs(wrap(phase(b) - phase(a)))`."""
    difference = binop(call("_phase", b), ast.Sub(), call("_phase", a))
    return call("abs", call("_wrap", difference))


def _behind(point: complex, target: complex, distance: float) -> complex:
    return point + distance * unit_vector(point - target)


def _inline_behind(t: str, point: ast.expr, target: ast.expr, distance: ast.expr) -> ast.expr:
    """`point + distance * unit(point - target)`."""
    first, later = bind(f"{t}p", point)
    away = binop(later, ast.Sub(), target)
    return binop(first, ast.Add(), binop(distance, ast.Mult(), _inline_unit(t, away)))


def _spot(x: float, y: float, attack: float) -> complex:
    return complex(attack * x, attack * y)


def _inline_spot(t: str, x: ast.expr, y: ast.expr, attack: ast.expr) -> ast.expr:
    """`complex(attack * x, attack * y)`."""
    return call("complex", binop(attack, ast.Mult(), x), binop(attack, ast.Mult(), y))


def _spot_of(point: complex, attack: float) -> complex:
    return complex(attack * point.real, attack * point.imag)


def _field_point(point: complex) -> complex:
    return point


def _inline_field_point(t: str, point: ast.expr) -> ast.expr:
    return point


def _cell(point: complex, attack: float, half_length: float, half_width: float) -> float:
    """The paper's 12-cell grid, seen from the attacking side: 4·row + column."""
    x, y = point.real * attack, point.imag * attack  # the east team's field turned 180°
    across = (x + half_length) / (half_length / 2)  # 4 sections of the length
    up = (y + half_width) / (2 * half_width / 3)  # 3 bands of the width
    if across != across or up != up:
        return math.nan  # no cell holds a point with a nan coordinate
    # clamped before rounding down, so that an infinite coordinate is the end column or row
    column = 0 if across < 0 else 3 if across >= 4 else math.floor(across)
    row = 0 if up < 0 else 2 if up >= 3 else math.floor(up)
    return float(4 * row + column)


def _clip(v: complex, n: float) -> complex:
    d = length(v)
    if d > n:
        return v / d * n if n >= 0.0 else 0j
    return v


def _closest(robots: list[complex], to: complex) -> complex:
    best, best_d = 0j, INF
    for r in robots:
        d = length(r - to)
        if d < best_d:
            best, best_d = r, d
    return best


function = functions_of("Geometry")

N, V, R = NUMBER, VECTOR, ROBOTS
function(
    "dist",
    [p("v", V)],
    N,
    "m",
    "Length of a vector: distance from me to a point (inf for a vector too long for a float).",
    length,
)
function("angle", [p("v", V)], N, "rad", "Direction of a vector, in (-π, π].", cmath.phase)
function(
    "unit",
    [p("v", V)],
    V,
    None,
    "Unit vector along v (the zero vector for zero).",
    unit_vector,
    inline=_inline_unit,
)
function("vec", [p("x", N), p("y", N)], V, "same", "The vector (x, y).", complex)
function(
    "rotate",
    [p("v", V), p("a", N)],
    V,
    "same",
    "v turned counter-clockwise by a.",
    lambda v, a: v * cmath.exp(1j * a),
)
function("dot", [p("a", V), p("b", V)], N, None, "Dot product.", _dot, inline=_inline_dot)
function(
    "angle_between",
    [p("a", V), p("b", V)],
    N,
    "rad",
    "Unsigned angle between the directions of a and b, in [0, π].",
    _angle_between,
    inline=_inline_angle_between,
)
function(
    "clip",
    [p("v", V), p("length", N)],
    V,
    "same",
    "v shortened to at most `length` (a length below 0 counts as 0, nan leaves v as it is).",
    _clip,
)
function(
    "behind",
    [p("point", V), p("target", V), p("distance", N)],
    V,
    "same",
    "The point `distance` beyond `point` on the far side from `target`: the spot to stand "
    "on to push `point` toward `target` (TeamBots' sweet spot).",
    _behind,
    inline=_inline_behind,
)
function(
    "spot",
    [p("x", N), p("y", N)],
    V,
    "m",
    "Vector to the field point (x, y) written as if my team attacked east: for the team "
    "attacking west the field is turned 180° (x and y both change sign), as for `cell` and "
    "`spot_of`, so one file plays the same from either end.",
    _spot,
    needs=("value:attack",),
    frame="field",
    inline=_inline_spot,
)
function(
    "spot_of",
    [p("v", V, frame="field")],
    V,
    "m",
    "The point v written as `spot` takes it (as if my team attacked east): "
    "`spot_of(ball).x < 0` is the ball in our half, from either end.",
    _spot_of,
    needs=("value:attack",),
)
function(
    "at",
    [p("x", N), p("y", N)],
    V,
    "m",
    "Vector to the absolute field point (x, y), not mirrored.",
    complex,
    frame="field",
)
function(
    "field_point",
    [p("v", V, frame="field")],
    V,
    "m",
    "Absolute position of the point v.",
    _field_point,
    inline=_inline_field_point,
)
function(
    "cell",
    [p("point", V, frame="field")],
    N,
    None,
    "The paper's grid (its Fig. 5): the number, 0 to 11, of the cell that holds the point. "
    "Columns 0-3 run from our end to theirs (backward, two midfield sections, forward), rows "
    "0-2 from the right wing to the left as seen attacking; cell = 4·row + column, the same "
    "from either end of the field. `count(opponents, cell(it) == 5)` counts a cell. A point "
    "beyond the field is in the cell at its edge (an infinite one too); nan for a nan point.",
    _cell,
    needs=("value:attack", "rule:half_length", "rule:half_width"),
    kernel="cell",
)
function(
    "closest",
    [p("robots", R), p("to", V, "me")],
    V,
    "m",
    "The robot of the set closest to `to` (default: to me), as a vector; zero if empty.",
    _closest,
)
