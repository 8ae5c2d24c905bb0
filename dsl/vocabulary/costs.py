"""The paper's cost terms: time to drive, time to turn, and clearance of a path."""

from __future__ import annotations

import ast
import cmath

from teamplay.util.angles import wrap_angle

from .inline import binop, call
from .numbers import length
from .registry import NUMBER, ROBOTS, VECTOR, functions_of, p


def _t_dist(v: complex, speed: float) -> float:
    return length(v) / speed


def _inline_t_dist(t: str, v: ast.expr, speed: ast.expr) -> ast.expr:
    """`abs(v) / speed`."""
    return binop(call("abs", v), ast.Div(), speed)


def _t_align(v: complex, then: complex | None, heading: float, turn_rate: float) -> float:
    """|the turn| / turn_rate: from my heading to v, or from the direction of v to v→then."""
    if then is None:
        return abs(wrap_angle(cmath.phase(v) - heading)) / turn_rate
    return abs(wrap_angle(cmath.phase(then - v) - cmath.phase(v))) / turn_rate


def _clearance(
    v: complex, robots: list[complex], start: complex, radius: float, cap: float
) -> float:
    """Smallest gap between the path from `start` to v and the surface of any robot of the set."""
    v = v - start  # (z - 0j is z exactly, so no test for the common start at me)
    vx, vy = v.real, v.imag
    length2 = vx * vx + vy * vy
    best = cap
    if length2 == 0.0:
        for r in robots:
            d = length(r - start)
            if d < best + radius:
                best = d - radius
    else:
        conjugate = v.conjugate()  # (r · conj(v)).real is the dot product r·v, bit for bit
        for r in robots:
            r = r - start
            t = (r * conjugate).real / length2
            d = length(r - v * (0.0 if t < 0.0 else 1.0 if t > 1.0 else t))
            if d < best + radius:
                best = d - radius
    return best if best > 0.0 else 0.0


function = functions_of("The paper's cost terms")

N, V, R = NUMBER, VECTOR, ROBOTS
function(
    "t_dist",
    [p("v", V)],
    N,
    "s",
    "The paper's t_dist: time to drive to v at top speed.",
    _t_dist,
    needs=("rule:robot_speed",),
    inline=_inline_t_dist,
)
function(
    "t_align",
    [p("v", V), p("then", V, "none")],
    N,
    "s",
    "The paper's t_align: time to turn to face v; with `then`, time to turn from the "
    "direction of v to the direction from v to `then` (aligning at the ball for a shot).",
    _t_align,
    needs=("value:heading", "rule:robot_turn_rate"),
    kernel="t_align",
)
function(
    "clearance",
    [p("v", V), p("robots", R), p("start", V, "me")],
    N,
    "m",
    "The paper's clearance: the smallest gap between the straight path from `start` (default: "
    "me) to v and any robot of the set (field length when the set is empty); "
    "`clearance(opp_goal, opponents, start=ball)` is the ball's lane to their goal.",
    _clearance,
    needs=("rule:robot_radius", "rule:field_length"),
    kernel="clearance",
)
