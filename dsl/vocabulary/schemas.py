"""Motor schemas and fields: vectors a behaviour sums into its `move` (TeamBots' convention:
the direction is the heading, the length the speed, at most 1)."""

from __future__ import annotations

import ast
import cmath
import math

from teamplay.util.angles import wrap_angle

from .geometry import _inline_unit, unit_vector
from .inline import bind, binop, call, const, name, part
from .numbers import length as vector_length
from .registry import NUMBER, ROBOTS, VECTOR, functions_of, p


def _linear_attraction(v: complex, full: float, dead: float) -> complex:
    d = vector_length(v)
    if d <= dead or d == 0.0:
        return 0j
    strength = 1.0 if d >= full or full <= dead else (d - dead) / (full - dead)
    return v / d * strength


def _avoid(robots: list[complex], sphere: float, safety: float, radius: float) -> complex:
    total = 0j
    biggest = 0.0
    for v in robots:
        centre = vector_length(v)
        if centre == 0.0:
            continue
        d = centre - radius  # to the robot's surface, 0 when touching
        if d < 0.0:
            d = 0.0
        if d < safety:
            strength = 1e14
        elif d < sphere:
            strength = (sphere - d) / (sphere - safety)
        else:
            continue
        total -= v / centre * strength
        if strength > biggest:
            biggest = strength
    length = vector_length(total)
    if length > 1.0:
        total = total / length * biggest
    return total


def _swirl(obstacle: complex, ref: complex, sphere: float, safety: float) -> complex:
    d = vector_length(obstacle)
    if d >= sphere or d == 0.0:
        return 0j
    delta = wrap_angle(cmath.phase(ref) - cmath.phase(obstacle))
    if abs(delta) >= math.pi / 2:
        return 0j
    strength = 1.0 if d < safety or sphere <= safety else (sphere - d) / (sphere - safety)
    turn = -1j if delta < 0 else 1j
    return obstacle / d * turn * strength


def _inverse_square(v: complex, strength: float) -> complex:
    d2 = v.real * v.real + v.imag * v.imag
    if d2 == 0.0:
        return 0j
    return v / math.sqrt(d2) * (strength / d2)


def _inline_inverse_square(t: str, v: ast.expr, strength: ast.expr) -> ast.expr:
    """`0j if (d2 := u.real * u.real + u.imag * u.imag) == 0.0 else u / sqrt(d2) *
    (strength / d2)`, as the built-in."""
    first, u = bind(f"{t}u", v)
    squares = binop(
        binop(part(first, "real"), ast.Mult(), part(u, "real")),
        ast.Add(),
        binop(part(u, "imag"), ast.Mult(), part(u, "imag")),
    )
    d2 = ast.NamedExpr(target=ast.Name(id=f"{t}d", ctx=ast.Store()), value=squares)
    scaled = binop(
        binop(u, ast.Div(), call("_sqrt", name(f"{t}d"))),
        ast.Mult(),
        binop(strength, ast.Div(), name(f"{t}d")),
    )
    return ast.IfExp(
        test=ast.Compare(left=d2, ops=[ast.Eq()], comparators=[const(0.0)]),
        body=const(0j),
        orelse=scaled,
    )


def _walls(strength: float, position: complex, half_length: float, half_width: float) -> complex:
    x, y = position.real, position.imag
    fx = (
        1.0 / (half_length + x) ** 2 - 1.0 / (half_length - x) ** 2 if abs(x) < half_length else 0.0
    )
    fy = 1.0 / (half_width + y) ** 2 - 1.0 / (half_width - y) ** 2 if abs(y) < half_width else 0.0
    return complex(fx, fy) * strength


def _blocked_arc(
    r: complex, target: complex, length: float, clearance: float
) -> tuple[float, float]:
    """The angles a robot at `r` blocks on the way to `target`, as (right, left) bearings:
    within `clearance` of me, ±99° about its bearing; otherwise from its bearing shifted
    `clearance` across the path (the edge toward the path) to its bearing moved `clearance`
    back toward me along the path (the far edge), so a robot more than `clearance` from the
    path blocks nothing of it."""
    d = vector_length(r)
    if d <= clearance:
        half = 1.1 * math.pi / 2
        centre = cmath.phase(r)
        return centre - half, centre + half
    ahead = target / length
    left_of_path = ahead.real * r.imag - ahead.imag * r.real >= 0.0
    inner = r + clearance * ahead * (-1j if left_of_path else 1j)
    back = r - clearance * ahead
    if left_of_path:
        return cmath.phase(inner), cmath.phase(back)
    return cmath.phase(back), cmath.phase(inner)


def _free_direction(
    target: complex, robots: list[complex], reach: float, clearance: float, radius: float
) -> complex:
    """`target` turned to the nearer edge of the blocked arc that holds it (same length).

    A robot blocks when it is within `clearance` of me, or when it is within `reach`, no
    farther than the target (plus a radius) and nearer to the target than I am; its arc is
    `_blocked_arc`'s. Overlapping arcs merge; only the most counter-clockwise of the merged
    arcs deflects (as TeamBots' AIKHomoG checks only the first of its list): a direction
    blocked by another one is kept.
    """
    length = vector_length(target)
    if length == 0.0:
        return target
    if not clearance > 0.0:  # a negative (or nan) clearance is none
        clearance = 0.0
    bearing = cmath.phase(target)
    arcs = []
    for r in robots:
        d = vector_length(r)
        if d == 0.0:
            continue
        ahead = d < reach and d < length + radius and vector_length(target - r) < length
        if d <= clearance or ahead:
            right, left = _blocked_arc(r, target, length, clearance)
            low = wrap_angle(right - bearing)
            arcs.append([low, low + (left - right) % (2 * math.pi)])
    if not arcs:
        return target
    arcs.sort()
    merged = [arcs[0]]
    for a, b in arcs[1:]:  # arcs relative to the bearing, from clockwise-most
        if a <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], b)
        else:
            merged.append([a, b])
    first = max(merged, key=lambda arc: arc[0] + arc[1])  # the most counter-clockwise
    low, high = first
    inside = low < 0.0 < high or low < 2 * math.pi < high
    if not inside:
        return target
    if high - low >= 2 * math.pi:
        return target
    to_left = high if low < 0.0 else high - 2 * math.pi
    to_right = low if low < 0.0 else low - 2 * math.pi
    turn = to_left if abs(to_left) < abs(to_right) else to_right
    return cmath.rect(length, bearing + turn)


function = functions_of("Motor schemas and fields")

N, V, R = NUMBER, VECTOR, ROBOTS
function(
    "toward",
    [p("v", V)],
    V,
    None,
    "Motor schema: unit vector toward a point (TeamBots' to-point schemas).",
    unit_vector,
    inline=_inline_unit,
)
function(
    "linear_attraction",
    [p("v", V), p("full", N, 0.0), p("dead", N, 0.0)],
    V,
    None,
    "Motor schema: toward v, 0 inside `dead`, rising linearly to 1 at `full` and beyond.",
    _linear_attraction,
)
function(
    "avoid",
    [p("robots", R), p("sphere", N, 1.0), p("safety", N, 0.16)],
    V,
    None,
    "Motor schema: away from each robot whose surface is within `sphere`; strength "
    "(sphere-d)/(sphere-safety), huge inside `safety`; a sum over 1 is rescaled to the "
    "largest single strength.",
    _avoid,
    needs=("rule:robot_radius",),
    kernel="avoid",
)
function(
    "swirl",
    [p("obstacle", V), p("ref", V), p("sphere", N, 0.5), p("safety", N, 0.0)],
    V,
    None,
    "Motor schema: sideways around an obstacle, on the side of `ref`; 1 inside `safety`, "
    "falling to 0 at `sphere`; 0 when ref points away from the obstacle.",
    _swirl,
)
function(
    "inverse_square",
    [p("v", V), p("strength", N, 1.0)],
    V,
    None,
    "Field: toward v with magnitude strength/d² (negative strength repels).",
    _inverse_square,
    inline=_inline_inverse_square,
)
function(
    "walls",
    [p("strength", N, 1.0)],
    V,
    None,
    "Field: repulsion 1/d² from all four walls, from my absolute position.",
    _walls,
    needs=("value:position", "rule:half_length", "rule:half_width"),
)
function(
    "free_direction",
    [p("target", V), p("robots", R), p("reach", N, 0.3), p("clearance", N, 0.14)],
    V,
    "same",
    "Obstacle avoidance (as TeamBots' AIKHomoG): `target` turned to the nearer edge of the "
    "blocked arc holding it. A robot within `clearance` blocks ±99° of its bearing; one within "
    "`reach`, between me and the target, blocks from its bearing shifted `clearance` across the "
    "path to its bearing moved `clearance` back along it; arcs merge, and only the most "
    "counter-clockwise one deflects; a clearance below 0 counts as 0.",
    _free_direction,
    needs=("rule:robot_radius",),
)
