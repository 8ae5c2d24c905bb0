"""The vocabulary: every built-in name and function of the language, in one registry.

Each entry carries its type, unit, doc and implementation, so the checker, the compiler and
docs/vocabulary.md all read the same table. At run time a vector is a Python `complex`
(x + y·j): egocentric, in the field's global orientation, in metres.

Types: `number`, `vector`, `boolean`, `robots` (a set: teammates or opponents), `robot` (one robot
of a set, inside an aggregate; usable wherever a vector is). Units: `m`, `s`, `rad`, or none.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass, field

from teamplay.util.angles import wrap_angle

from .native import native

NUMBER, VECTOR, BOOLEAN, ROBOTS, ROBOT = "number", "vector", "boolean", "robots", "robot"
TYPES = (NUMBER, VECTOR, BOOLEAN, ROBOTS, ROBOT)
INF = math.inf


@dataclass(frozen=True, slots=True)
class Value:
    """A built-in name: what it is, and which percept field or rule gives it."""

    name: str
    type: str
    unit: str | None
    doc: str
    source: str  # how the compiler fetches it: "percept:<expr>", "rule:<field>", "const:<v>"


@dataclass(frozen=True, slots=True)
class Param:
    name: str
    type: str  # a type, or "number|vector" for either
    default: object = None  # None: required
    per_robot: bool = False  # evaluated once per robot of the first argument, with `it`
    doc: str = ""

    @property
    def required(self) -> bool:
        return self.default is None


@dataclass(frozen=True, slots=True)
class Function:
    name: str
    params: tuple[Param, ...]
    returns: str  # a type, or "same" (the type of the per-robot argument)
    unit: str | None  # a unit, "same" (of the first argument) or None
    doc: str
    impl: object = field(default=None, compare=False, repr=False)
    aggregate: str | None = None  # how the compiler expands a per-robot aggregate
    variadic: bool = False  # takes two or more of its one parameter


VALUES: dict[str, Value] = {}
FUNCTIONS: dict[str, Function] = {}


def _value(name, type_, unit, source, doc):
    if name in VALUES or name in FUNCTIONS:
        raise ValueError(f"vocabulary name {name!r} registered twice")
    VALUES[name] = Value(name, type_, unit, doc, source)


def _function(name, params, returns, unit, doc, impl=None, aggregate=None, variadic=False):
    if name in VALUES or name in FUNCTIONS:
        raise ValueError(f"vocabulary name {name!r} registered twice")
    FUNCTIONS[name] = Function(name, tuple(params), returns, unit, doc, impl, aggregate, variadic)


def _p(name, type_, default=None, doc="", per_robot=False):
    return Param(name, type_, default, per_robot, doc)


# ------------------------------------------------------------------ values
_value("ball", VECTOR, "m", "percept:ball", "Vector from me to the ball's centre (noisy).")
_value(
    "me",
    VECTOR,
    "m",
    "const:0j",
    "The zero vector: where I am, as every other point is measured from me.",
)
_value("own_goal", VECTOR, "m", "percept:own_goal", "Vector to the centre of the goal I defend.")
_value("opp_goal", VECTOR, "m", "percept:opp_goal", "Vector to the centre of the goal I attack.")
_value(
    "position",
    VECTOR,
    "m",
    "percept:position",
    "My absolute position on the field "
    "(the only absolute vector; origin at the centre spot, +x east, +y north).",
)
_value("heading", NUMBER, "rad", "percept:heading", "My heading, counter-clockwise from east.")
_value("teammates", ROBOTS, "m", "percept:teammates", "My teammates (not me), by player number.")
_value("opponents", ROBOTS, "m", "percept:opponents", "The opponents, by player number.")
_value("others", ROBOTS, "m", "percept:others", "Every robot but me: teammates, then opponents.")
_value("time", NUMBER, "s", "percept:time", "Seconds since the start of the match.")
_value("player", NUMBER, None, "percept:player", "My player number, 0 (goalie slot) to 4.")
_value("can_kick", BOOLEAN, None, "percept:can_kick", "True when the ball is in my kick spot.")
_value(
    "just_scored",
    NUMBER,
    None,
    "percept:just_scored",
    "+1 the step after we scored, -1 after they scored, else 0.",
)
_value("goals_for", NUMBER, None, "percept:goals_for", "Goals my team has scored.")
_value("goals_against", NUMBER, None, "percept:goals_against", "Goals scored against my team.")
_value(
    "attack",
    NUMBER,
    None,
    "percept:attack",
    "+1 when I attack east (west team), -1 "
    "otherwise: multiply an x by it to write side-independent formulas.",
)
_value("pi", NUMBER, "rad", "const:3.141592653589793", "π.")
_value("robot_radius", NUMBER, "m", "rule:robot_radius", "Robot radius (0.06 m).")
_value("ball_radius", NUMBER, "m", "rule:ball_radius", "Ball radius (0.02 m).")
_value("field_length", NUMBER, "m", "rule:field_length", "Field length, goal line to goal line.")
_value("field_width", NUMBER, "m", "rule:field_width", "Field width, wall to wall.")
_value("goal_width", NUMBER, "m", "rule:goal_width", "Width of a goal mouth.")
_value("top_speed", NUMBER, None, "rule:robot_speed", "Top robot speed (m/s).")
_value("turn_rate", NUMBER, None, "rule:robot_turn_rate", "Top turning rate (rad/s).")
_value("kick_speed", NUMBER, None, "rule:kick_speed", "Speed of a kicked ball (m/s).")


# ------------------------------------------------------------------ helpers used by the code


def unit_vector(v: complex) -> complex:
    d = abs(v)
    return v / d if d > 0.0 else 0j


wrap = wrap_angle


def divide(a, b):
    """IEEE division: x/0 is ±inf (nan for 0/0) instead of stopping the match."""
    try:
        return a / b
    except ZeroDivisionError:
        if isinstance(a, complex):
            return complex(math.nan, math.nan)
        return math.copysign(INF, a) * math.copysign(1.0, b) if a else math.nan


def modulo(a: float, b: float) -> float:
    return math.fmod(a, b) if b else math.nan


def power(a: float, b: float) -> float:
    try:
        result = a**b
    except (OverflowError, ZeroDivisionError):
        return INF
    return result if isinstance(result, float) else math.nan


def _linear_attraction(v: complex, full: float, dead: float) -> complex:
    d = abs(v)
    if d <= dead or d == 0.0:
        return 0j
    strength = 1.0 if d >= full or full <= dead else (d - dead) / (full - dead)
    return v / d * strength


def _avoid(robots: list, sphere: float, safety: float, radius: float) -> complex:
    total = 0j
    biggest = 0.0
    for v in robots:
        centre = abs(v)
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
    length = abs(total)
    if length > 1.0:
        total = total / length * biggest
    return total


def _swirl(obstacle: complex, ref: complex, sphere: float, safety: float) -> complex:
    d = abs(obstacle)
    if d >= sphere or d == 0.0:
        return 0j
    delta = wrap(cmath.phase(ref) - cmath.phase(obstacle))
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


def _walls(position: complex, strength: float, half_length: float, half_width: float) -> complex:
    x, y = position.real, position.imag
    fx = (
        1.0 / (half_length + x) ** 2 - 1.0 / (half_length - x) ** 2 if abs(x) < half_length else 0.0
    )
    fy = 1.0 / (half_width + y) ** 2 - 1.0 / (half_width - y) ** 2 if abs(y) < half_width else 0.0
    return complex(fx, fy) * strength


def _clearance(v: complex, robots: list, start: complex, radius: float, cap: float) -> float:
    """Smallest gap between the path from `start` to v and the surface of any robot of the set."""
    v = v - start  # (z - 0j is z exactly, so no test for the common start at me)
    vx, vy = v.real, v.imag
    length2 = vx * vx + vy * vy
    best = cap
    if length2 == 0.0:
        for r in robots:
            d = abs(r - start)
            if d < best + radius:
                best = d - radius
    else:
        conjugate = v.conjugate()  # (r · conj(v)).real is the dot product r·v, bit for bit
        for r in robots:
            r = r - start
            t = (r * conjugate).real / length2
            d = abs(r - v * (0.0 if t < 0.0 else 1.0 if t > 1.0 else t))
            if d < best + radius:
                best = d - radius
    return best if best > 0.0 else 0.0


def _free_direction(
    target: complex, robots: list, reach: float, clearance: float, radius: float
) -> complex:
    """`target` turned to the nearest direction that no robot blocks (same length).

    A robot blocks when it touches my clearance circle, or when it is within `reach`, no farther
    than the target and nearer to the target than I am. It blocks the angles within
    asin(clearance / distance) of its bearing (±99° when touching); overlapping blocked arcs
    merge, and the direction moves to the nearer edge of the arc that holds it.
    """
    length = abs(target)
    if length == 0.0:
        return target
    bearing = cmath.phase(target)
    arcs = []
    far = clearance if clearance > reach else reach  # beyond both tests below
    for r in robots:
        d = abs(r)
        if d > far or d == 0.0:
            continue
        if d <= clearance:
            half = 1.1 * math.pi / 2
        elif d <= reach and d < length + radius and abs(r - target) < length:
            half = math.asin(clearance / d)
        else:
            continue
        centre = wrap(cmath.phase(r) - bearing)
        arcs.append((centre - half, centre + half))
    low = high = 0.0
    changed = True
    while changed:  # grow the blocked arc around the bearing until no arc overlaps it
        changed = False
        for a, b in arcs:
            if a < high and b > low and (a < low or b > high):
                low, high, changed = min(low, a), max(high, b), True
    if high - low >= 2 * math.pi or (low == 0.0 and high == 0.0):
        return target
    turn = low if -low < high else high
    return cmath.rect(length, bearing + turn)


def _cell(point: complex, attack: float, half_length: float, half_width: float) -> float:
    """The paper's 12-cell grid, seen from the attacking side: 4·row + column."""
    x, y = point.real * attack, point.imag * attack  # the east team's field turned 180°
    column = math.floor((x + half_length) / (half_length / 2))  # 4 sections of the length
    row = math.floor((y + half_width) / (2 * half_width / 3))  # 3 bands of the width
    column = 0 if column < 0 else 3 if column > 3 else column
    row = 0 if row < 0 else 2 if row > 2 else row
    return float(4 * row + column)


def _closest(robots: list, to: complex) -> complex:
    best, best_d = 0j, INF
    for r in robots:
        d = abs(r - to)
        if d < best_d:
            best, best_d = r, d
    return best


# ------------------------------------------------------------------ functions
N, V, B, R = NUMBER, VECTOR, BOOLEAN, ROBOTS
_function("dist", [_p("v", V)], N, "m", "Length of a vector: distance from me to a point.", abs)
_function("angle", [_p("v", V)], N, "rad", "Direction of a vector, in (-π, π].", cmath.phase)
_function(
    "unit", [_p("v", V)], V, None, "Unit vector along v (the zero vector for zero).", unit_vector
)
_function("vec", [_p("x", N), _p("y", N)], V, "same", "The vector (x, y).", complex)
_function(
    "rotate",
    [_p("v", V), _p("a", N)],
    V,
    "same",
    "v turned counter-clockwise by a.",
    lambda v, a: v * cmath.exp(1j * a),
)
_function(
    "dot",
    [_p("a", V), _p("b", V)],
    N,
    None,
    "Dot product.",
    lambda a, b: a.real * b.real + a.imag * b.imag,
)
_function("abs", [_p("x", N)], N, "same", "Absolute value.", abs)
_function("min", [_p("x", N)], N, "same", "Smallest of two or more numbers.", min, variadic=True)
_function("max", [_p("x", N)], N, "same", "Largest of two or more numbers.", max, variadic=True)
_function(
    "clamp",
    [_p("x", N), _p("low", N), _p("high", N)],
    N,
    "same",
    "x limited to [low, high].",
    lambda x, lo, hi: lo if x < lo else hi if x > hi else x,
)
_function(
    "sqrt",
    [_p("x", N)],
    N,
    None,
    "Square root (nan below 0).",
    lambda x: math.sqrt(x) if x >= 0 else math.nan,
)
_function(
    "sin",
    [_p("a", N)],
    N,
    None,
    "Sine (nan for an infinite angle).",
    lambda a: math.sin(a) if math.isfinite(a) else math.nan,
)
_function(
    "cos",
    [_p("a", N)],
    N,
    None,
    "Cosine (nan for an infinite angle).",
    lambda a: math.cos(a) if math.isfinite(a) else math.nan,
)
_function("atan2", [_p("y", N), _p("x", N)], N, "rad", "Angle of (x, y).", math.atan2)
_function("wrap", [_p("a", N)], N, "rad", "Angle wrapped to (-π, π].", wrap)
_function(
    "angle_between",
    [_p("a", V), _p("b", V)],
    N,
    "rad",
    "Unsigned angle between the directions of a and b, in [0, π].",
    lambda a, b: abs(wrap(cmath.phase(b) - cmath.phase(a))),
)
_function(
    "clip",
    [_p("v", V), _p("length", N)],
    V,
    "same",
    "v shortened to at most `length`.",
    lambda v, n: v / abs(v) * n if abs(v) > n else v,
)
_function(
    "toward",
    [_p("v", V)],
    V,
    None,
    "Motor schema: unit vector toward a point (TeamBots' to-point schemas).",
    unit_vector,
)
_function(
    "linear_attraction",
    [_p("v", V), _p("full", N, 0.0), _p("dead", N, 0.0)],
    V,
    None,
    "Motor schema: toward v, 0 inside `dead`, rising linearly to 1 at `full` and beyond.",
    _linear_attraction,
)
_function(
    "avoid",
    [_p("robots", R), _p("sphere", N, 1.0), _p("safety", N, 0.16)],
    V,
    None,
    "Motor schema: away from each robot whose surface is within `sphere`; strength "
    "(sphere-d)/(sphere-safety), huge inside `safety`; a sum over 1 is rescaled to the "
    "largest single strength.",
    _avoid,
)
_function(
    "swirl",
    [_p("obstacle", V), _p("ref", V), _p("sphere", N, 0.5), _p("safety", N, 0.0)],
    V,
    None,
    "Motor schema: sideways around an obstacle, on the side of `ref`; 1 inside `safety`, "
    "falling to 0 at `sphere`; 0 when ref points away from the obstacle.",
    _swirl,
)
_function(
    "inverse_square",
    [_p("v", V), _p("strength", N, 1.0)],
    V,
    None,
    "Field: toward v with magnitude strength/d² (negative strength repels).",
    _inverse_square,
)
_function(
    "walls",
    [_p("strength", N, 1.0)],
    V,
    None,
    "Field: repulsion 1/d² from all four walls, from my absolute position.",
    _walls,
)
_function(
    "behind",
    [_p("point", V), _p("target", V), _p("distance", N)],
    V,
    "same",
    "The point `distance` beyond `point` on the far side from `target`: the spot to stand "
    "on to push `point` toward `target` (TeamBots' sweet spot).",
    lambda p, t, d: p + d * unit_vector(p - t),
)
_function(
    "spot",
    [_p("x", N), _p("y", N)],
    V,
    "m",
    "Vector to the field point (x, y) written as if attacking east; x is mirrored for the "
    "team attacking west, so one formula serves both sides.",
)
_function(
    "at",
    [_p("x", N), _p("y", N)],
    V,
    "m",
    "Vector to the absolute field point (x, y), not mirrored.",
)
_function("field_point", [_p("v", V)], V, "m", "Absolute position of the point v.")
_function("t_dist", [_p("v", V)], N, "s", "The paper's t_dist: time to drive to v at top speed.")
_function(
    "t_align",
    [_p("v", V), _p("then", V, "none")],
    N,
    "s",
    "The paper's t_align: time to turn to face v; with `then`, time to turn from the "
    "direction of v to the direction from v to `then` (aligning at the ball for a shot).",
)
_function(
    "clearance",
    [_p("v", V), _p("robots", R), _p("start", V, "me")],
    N,
    "m",
    "The paper's clearance: the smallest gap between the straight path from `start` (default: "
    "me) to v and any robot of the set (field length when the set is empty); "
    "`clearance(opp_goal, opponents, start=ball)` is the ball's lane to their goal.",
)
_function(
    "free_direction",
    [_p("target", V), _p("robots", R), _p("reach", N, 0.3), _p("clearance", N, 0.14)],
    V,
    "same",
    "Obstacle avoidance: `target` turned to the nearest direction the robots of the set leave "
    "free (a robot within `reach`, between me and the target, blocks the angles within "
    "asin(clearance/d) of its bearing, ±99° when touching; blocked arcs merge).",
)
_function(
    "cell",
    [_p("point", V)],
    N,
    None,
    "The paper's grid (its Fig. 5): the number, 0 to 11, of the cell that holds the point. "
    "Columns 0-3 run from our end to theirs (backward, two midfield sections, forward), rows "
    "0-2 from the right wing to the left as seen attacking; cell = 4·row + column, the same "
    "from either end of the field. `count(opponents, cell(it) == 5)` counts a cell.",
)
_function(
    "closest",
    [_p("robots", R), _p("to", V, "me")],
    V,
    "m",
    "The robot of the set closest to `to` (default: to me), as a vector; zero if empty.",
)
_function(
    "count",
    [_p("robots", R), _p("where", B, "true", per_robot=True)],
    N,
    None,
    "How many robots of the set satisfy `where` (all, by default).",
    aggregate="count",
)
_function(
    "any",
    [_p("robots", R), _p("where", B, per_robot=True)],
    B,
    None,
    "True when some robot of the set satisfies `where`.",
    aggregate="any",
)
_function(
    "all",
    [_p("robots", R), _p("where", B, per_robot=True)],
    B,
    None,
    "True when every robot of the set satisfies `where` (true for an empty set).",
    aggregate="all",
)
_function(
    "min_of",
    [_p("robots", R), _p("value", N, per_robot=True)],
    N,
    "per_robot",
    "Smallest `value` over the set (inf when empty).",
    aggregate="min",
)
_function(
    "max_of",
    [_p("robots", R), _p("value", N, per_robot=True)],
    N,
    "per_robot",
    "Largest `value` over the set (-inf when empty).",
    aggregate="max",
)
_function(
    "lowest_of",
    [_p("robots", R), _p("value", N, per_robot=True)],
    V,
    "m",
    "The robot of the set with the smallest `value` (an argmin), as a vector; zero if the set "
    "is empty. With `it.cost`, the teammate with the best bid.",
    aggregate="argmin",
)
_function(
    "highest_of",
    [_p("robots", R), _p("value", N, per_robot=True)],
    V,
    "m",
    "The robot of the set with the largest `value` (an argmax), as a vector.",
    aggregate="argmax",
)
_function(
    "sum_of",
    [_p("robots", R), _p("value", "number|vector", per_robot=True)],
    "same",
    "per_robot",
    "Sum of `value` over the set: numbers, or vectors (fields).",
    aggregate="sum",
)

RUNTIME = {
    "unit_vector": unit_vector,
    "wrap": wrap,
    "divide": divide,
    "modulo": modulo,
    "power": power,
    "phase": cmath.phase,
    "linear_attraction": _linear_attraction,
    "avoid": native("avoid", _avoid),
    "swirl": _swirl,
    "inverse_square": _inverse_square,
    "walls": _walls,
    "clearance": native("clearance", _clearance),
    "closest": _closest,
    "free_direction": _free_direction,
    "cell": native("cell", _cell),
    "INF": INF,
}

KEYWORDS = ("if", "then", "else", "and", "or", "not", "true", "false", "it")


def known_names() -> list[str]:
    return sorted([*VALUES, *FUNCTIONS])
