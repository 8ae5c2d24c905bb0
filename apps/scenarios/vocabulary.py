"""The names a scenario's formula reads beyond the language's own: the true state of the field.

Each is an entry of the language's vocabulary kind (`teamplay.dsl.vocabulary`: a `Value` or a
`Function`, with its type, unit and doc), kept in tables of their own, so a strategy never sees
them: the checker types a scenario's formula with them (`formulas.py`), and the compiler lowers
a call to one as it lowers any built-in's. A value is read from the `FieldState` (`Source`
"field": an attribute; "count": one of its event counts); a function's implementation is given
the `FieldState` after its arguments (it `needs` the value `FIELD`, which no formula can name).
Every one is total: a robot number that names no robot gives nan, nowhere, none or false.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

from teamplay.dsl.vocabulary import BOOLEAN, NUMBER, ROLE, VECTOR, Function, Param, Source, Value
from teamplay.dsl.vocabulary.numbers import length

FIELD = "field"  # the hidden value a scenario function needs: the state of the field


@dataclass
class FieldState:
    """The field at one step, as the team under test sees it attacking east."""

    time: float
    ball: complex
    ball_velocity: complex
    robots: list[complex]
    opponents: list[complex]
    headings: list[float]
    speeds: list[float]
    roles: list[int | None]  # role index of each of the team under test's robots
    stopped: list[bool]
    counts: dict[str, float] = field(default_factory=dict)
    own_goal: complex = 0j
    opp_goal: complex = 0j

    @property
    def ball_speed(self) -> float:
        return float(length(self.ball_velocity))


VALUES: dict[str, Value] = {}
FUNCTIONS: dict[str, Function] = {}


def _value(name: str, type_: str, unit: str | None, doc: str, kind: str = "field") -> None:
    VALUES[name] = Value(name, type_, unit, doc, Source(kind, name))


_value("time", NUMBER, "s", "seconds since the start")
_value("ball", VECTOR, "m", "where the ball is")
_value("ball_velocity", VECTOR, "m", "the ball's velocity (m/s)")
_value("ball_speed", NUMBER, "m/s", "the ball's speed")
_value("own_goal", VECTOR, "m", "the centre of the goal the team under test defends")
_value("opp_goal", VECTOR, "m", "the centre of the goal it attacks")
_value("goals_for", NUMBER, None, "goals the team under test has scored", "count")
_value("goals_against", NUMBER, None, "goals scored against it", "count")
_value("kicks", NUMBER, None, "kicks by the team under test so far", "count")
_value("passes", NUMBER, None, "passes by the team under test so far", "count")
_value("opponent_kicks", NUMBER, None, "kicks by the opponent so far", "count")
_value("opponent_passes", NUMBER, None, "passes by the opponent so far", "count")
_value("free_balls", NUMBER, None, "free balls so far", "count")

_NOWHERE = complex(math.nan, math.nan)


def _index(value: float, size: int) -> int | None:
    if value != value or not 0 <= value < size or value != int(value):
        return None
    return int(value)


def robot(n: float, s: FieldState) -> complex:
    i = _index(n, len(s.robots))
    return _NOWHERE if i is None else s.robots[i]


def opponent(n: float, s: FieldState) -> complex:
    i = _index(n, len(s.opponents))
    return _NOWHERE if i is None else s.opponents[i]


def heading(n: float, s: FieldState) -> float:
    i = _index(n, len(s.robots))
    return math.nan if i is None else s.headings[i]


def speed(n: float, s: FieldState) -> float:
    i = _index(n, len(s.robots))
    return math.nan if i is None else s.speeds[i]


def role(n: float, s: FieldState) -> int | None:
    i = _index(n, len(s.robots))
    return None if i is None else s.roles[i]


def holders(r: int, s: FieldState) -> float:
    return float(sum(1 for held in s.roles if held == r))


def stopped(n: float, s: FieldState) -> bool:
    i = _index(n, len(s.robots))
    return False if i is None else s.stopped[i]


def _closest(robots: list[complex], point: complex) -> float:
    return float(min(range(len(robots)), key=lambda i: abs(robots[i] - point)))


def closest_robot(point: complex, s: FieldState) -> float:
    return _closest(s.robots, point)


def closest_opponent(point: complex, s: FieldState) -> float:
    return _closest(s.opponents, point)


def _function(
    impl: Callable[..., object], param: tuple[str, str], returns: str, unit: str | None, doc: str
) -> None:
    name = impl.__name__
    FUNCTIONS[name] = Function(
        name, (Param(*param),), returns, unit, doc, impl, needs=(f"value:{FIELD}",)
    )


_N = ("n", NUMBER)
_function(robot, _N, VECTOR, "m", "where robot n of the team under test is")
_function(opponent, _N, VECTOR, "m", "where the opponent's robot n is")
_function(heading, _N, NUMBER, "rad", "robot n's heading (0: toward the opponents' goal)")
_function(speed, _N, NUMBER, "m/s", "robot n's speed over the last step")
_function(role, _N, ROLE, None, "robot n's role, from its decision trace (none: stopped)")
_function(
    holders, ("role", ROLE), NUMBER, None, "how many robots of the team under test hold a role"
)
_function(stopped, _N, BOOLEAN, None, "whether robot n has stopped (a fault)")
_function(
    closest_robot, ("p", VECTOR), NUMBER, None, "the player of the team under test nearest a point"
)
_function(closest_opponent, ("p", VECTOR), NUMBER, None, "the opponent's player nearest a point")
