"""The rules of a match: every SoccerBots constant in one frozen dataclass, and match files.

Defaults are TeamBots 2.0e SoccerBots as the paper modified it (Gaussian sensing noise, free ball
to the quarter centre on deadlock). Units are metres, seconds and radians. Nothing else in the
project hard-codes a field size, a speed or a time step: it asks a `Rules`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from teamplay.util.errors import MatchFileError, Place
from teamplay.util.names import did_you_mean
from teamplay.util.numbers import Range
from teamplay.util.yamlsource import YamlList, YamlMap, load_yaml_file

SIDES = ("west", "east")

# Kick-off and receiving formations for the east team, by player number (0 is the goalie);
# the west team uses the same spots with x negated.
KICKOFF_POSITIONS = ((1.20, 0.00), (0.50, 0.00), (0.15, 0.50), (0.15, 0.00), (0.15, -0.50))
RECEIVING_POSITIONS = ((1.20, 0.00), (0.50, 0.25), (0.15, 0.50), (0.50, -0.25), (0.15, -0.50))


@dataclass(frozen=True, slots=True)
class Rules:
    """Every constant of a match. `Rules()` is SoccerBots; a match file overrides any field."""

    field_length: float = 2.74
    field_width: float = 1.525
    goal_width: float = 0.50
    goal_depth: float = 0.10
    corner_centre: tuple[float, float] = (2.047, 1.4396)
    corner_radius: float = 1.0
    robot_radius: float = 0.06
    ball_radius: float = 0.02
    robot_speed: float = 0.30
    robot_turn_rate: float = 2 * math.pi
    kick_speed: float = 0.50
    kick_spot_radius: float = 0.02
    kick_noise: float = 0.05
    push_turn: float = 0.0
    ball_braking: float = 0.10
    step: float = 0.05
    duration: float = 600.0
    noise: float = 0.01
    message_loss: float = 0.0
    free_ball_time: float = 2.0
    free_ball_distance: float = 0.05
    free_ball_clearance: float = 0.25
    free_ball_spot: str = "quarter"
    shot_clock: float = 60.0
    first_kickoff: str = "west"
    kickoff_positions: tuple[tuple[float, float], ...] = KICKOFF_POSITIONS
    receiving_positions: tuple[tuple[float, float], ...] = RECEIVING_POSITIONS

    @property
    def team_size(self) -> int:
        return len(self.kickoff_positions)

    @property
    def steps(self) -> int:
        """Steps in a match: the clock runs from 0 to `duration` inclusive (12 001 for 10 min)."""
        return math.floor(self.duration / self.step + 1e-9) + 1

    @property
    def half_length(self) -> float:
        return self.field_length / 2

    @property
    def half_width(self) -> float:
        return self.field_width / 2

    @property
    def kick_spot_distance(self) -> float:
        """How far ahead of a robot's centre the kick spot is: the ball touching its front."""
        return self.robot_radius + self.ball_radius

    def goal_point(self, side: str) -> tuple[float, float]:
        """The centre of the goal mouth that `side` defends."""
        return (-self.half_length, 0.0) if side == "west" else (self.half_length, 0.0)

    def free_ball_point(self, x: float, y: float) -> tuple[float, float]:
        """Where a ball stuck at (x, y) is put: the centre of its field quarter, or with
        `free_ball_spot: centre` the centre spot."""
        if self.free_ball_spot == "centre":
            return (0.0, 0.0)
        return (
            math.copysign(self.field_length / 4, x or 1.0),
            math.copysign(self.field_width / 4, y or 1.0),
        )

    def formation(self, side: str, kicking_off: bool) -> tuple[tuple[float, float], ...]:
        spots = self.kickoff_positions if kicking_off else self.receiving_positions
        sign = -1.0 if side == "west" else 1.0
        return tuple((sign * x, y) for x, y in spots)

    def replace(self, **changes: Any) -> Rules:
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict[str, Any]:
        out = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, tuple):
                value = _listify(value)
            out[f.name] = value
        return out


def _listify(value: Any) -> Any:
    return [_listify(v) for v in value] if isinstance(value, tuple) else value


@dataclass(frozen=True, slots=True)
class Fault:
    """A robot that fails during a match: `stop` halts it for good, `mute` silences its radio."""

    team: str  # "home" or "away"
    player: int
    at: float
    kind: str = "stop"


@dataclass(frozen=True, slots=True)
class MatchSetup:
    """What a match file says: the rules and the faults to inject."""

    rules: Rules = field(default_factory=Rules)
    faults: tuple[Fault, ...] = ()


_RULE_FIELDS = {f.name: f for f in dataclasses.fields(Rules)}
# The numbers each rule takes (docs/engine.md lists them): wide enough for any field a robot
# team plays on, narrow enough that no match overflows, runs for days or never finishes (and no
# size so small that the physics' mass or moment of inertia underflows to 0).
RANGES = {
    "field_length": Range(0.5, 100.0, "m"),
    "field_width": Range(0.5, 100.0, "m"),
    "goal_width": Range(0.001, 100.0, "m"),
    "goal_depth": Range(0.0, 10.0, "m"),
    "corner_radius": Range(0.001, 100.0, "m"),
    "robot_radius": Range(0.001, 1.0, "m"),
    "ball_radius": Range(0.001, 1.0, "m"),
    "robot_speed": Range(0.001, 100.0, "m/s"),
    "robot_turn_rate": Range(0.001, 1000.0, "rad/s"),
    "kick_speed": Range(0.001, 100.0, "m/s"),
    "kick_spot_radius": Range(0.001, 1.0, "m"),
    "kick_noise": Range(0.0, math.pi, "rad"),
    "push_turn": Range(0.0, math.pi, "rad"),
    "ball_braking": Range(0.0, 100.0, "m/s²"),
    "step": Range(0.001, 1.0, "s"),
    "duration": Range(0.0, 86_400.0, "s", low_open=True),
    "noise": Range(0.0, 10.0, "m"),
    "message_loss": Range(0.0, 1.0),
    "free_ball_time": Range(0.0, 86_400.0, "s", low_open=True),
    "free_ball_distance": Range(0.001, 100.0, "m"),
    "free_ball_clearance": Range(0.0, 100.0, "m"),
    "shot_clock": Range(0.0, 86_400.0, "s"),
}
FREE_BALL_SPOTS = ("quarter", "centre")  # the centre of the ball's quarter, or the centre spot
MAX_STEPS = 1_728_000  # a day of play at the default 50 ms step
MAX_COORDINATE = 1000.0  # metres from the centre spot, for any point a match file gives
FAULT_KINDS = ("stop", "mute")
FAULT_AT = Range(0.0, RANGES["duration"].high, "s")  # when a fault strikes
# The numbers the commands, scenario files and the environment take besides the rules
# (docs/engine.md lists them with the rules'): each checked where it is read, so that no seed
# reaches a replay it cannot be written in and no count grows a run past what a machine holds.
# A seed is a whole number a replay's every reader (JSON, the viewer's JavaScript) reads exactly.
MAX_SEED = 2**53 - 1
OPTION_RANGES = {
    "seed": Range(0, MAX_SEED, whole=True),
    "seeds": Range(1, 10_000, "seeds", whole=True),  # `tournament --seeds`: seeds a pairing
    "matches": Range(1, 1_000_000, "matches", whole=True),  # `train`, `reproduce`
    "checkpoint_every": Range(1, 1_000_000, "matches", whole=True),
    "workers": Range(1, 256, "processes", whole=True),
    "scale": Range(1, 1_000, "pixels per metre", whole=True),  # `render --scale`
    "every": Range(1, MAX_STEPS, "steps", whole=True),  # `render --every`
    "fps": Range(1, 100, "frames per second", whole=True),  # `render --fps`
}


def fault_problem(fault: object, team_size: int) -> str | None:
    """What is wrong with a fault given from Python (the environment, `teamplay.testing`), in
    a match file's terms, or None."""
    if not isinstance(fault, Fault):
        return f"each a Fault(team, player, at, kind), not {fault!r}"
    if fault.team not in ("home", "away"):
        return f"a fault's team is home or away, not {fault.team!r}"
    if isinstance(fault.player, bool) or not isinstance(fault.player, int):
        return f"a fault's player is a player number, not {fault.player!r}"
    if not 0 <= fault.player < team_size:
        return f"a fault names player {fault.player}; players are 0 to {team_size - 1}"
    problem = FAULT_AT.problem(fault.at)
    if problem is not None:
        return f"a fault's `at` {problem}"
    if fault.kind not in FAULT_KINDS:
        return f"a fault's kind is one of {', '.join(FAULT_KINDS)}, not {fault.kind!r}"
    return None


def rules_from(changes: object, where: str) -> Rules:
    """Rules from a mapping of rule names to values given from Python, checked as a match
    file's are (`MatchFileError`, every problem, each placed at `where`)."""
    if not isinstance(changes, dict):
        raise MatchFileError("a mapping of rule names to values", Place(where))
    data = YamlMap({key: _listify(value) for key, value in changes.items()})
    data.place, data.key_places, data.value_places, data.text_origins = Place(where), {}, {}, {}
    if "faults" in data:
        raise MatchFileError("faults are an option of their own, not a rule", Place(where))
    return match_setup(data).rules


def validate_rules(
    rules: Rules,
    where: dict[str, Place] | None = None,
    problems: list[MatchFileError] | None = None,
) -> None:
    """Refuse rule values that cannot make a match (each number in its range, `RANGES`); `where`
    gives the place of each value. With `problems`, every one is added to it instead of raising
    the first."""
    where = where or {}

    def fail(name: str, message: str) -> None:
        error = MatchFileError(f"rule `{name}`: {message}", where.get(name))
        if problems is None:
            raise error
        problems.append(error)

    for name, allowed in RANGES.items():
        value = getattr(rules, name)
        problem = allowed.problem(value)
        if problem is None:
            continue
        if name == "message_loss" and value == value:
            problem = f"is a probability, between 0 and 1; got {value:g}"
        elif name == "step" and isinstance(value, float) and value > 1.0:
            problem = f"{problem}; the physics is not stable with steps over 1 s (at most 1 s)"
        fail(name, problem)
    if rules.first_kickoff not in SIDES:
        fail("first_kickoff", f"must be `west` or `east`, got {rules.first_kickoff!r}")
    if rules.free_ball_spot not in FREE_BALL_SPOTS:
        fail("free_ball_spot", f"must be `quarter` or `centre`, got {rules.free_ball_spot!r}")
    if len(rules.kickoff_positions) != len(rules.receiving_positions):
        fail("receiving_positions", "must list as many robots as `kickoff_positions`")
    if not 1 <= rules.team_size <= 11:
        fail("kickoff_positions", "must list between 1 and 11 robots")
    if rules.goal_width >= rules.field_width:
        fail("goal_width", "must be narrower than the field")
    if RANGES["step"].contains(rules.step) and RANGES["duration"].contains(rules.duration):
        steps = rules.duration / rules.step
        if steps > MAX_STEPS:
            fail(
                "duration",
                f"{rules.duration:g} s at a step of {rules.step:g} s is {steps:.0f} steps; "
                f"a match has at most {MAX_STEPS:,} steps",
            )
    x, y = rules.corner_centre
    if not (abs(x) <= MAX_COORDINATE and abs(y) <= MAX_COORDINATE):
        fail("corner_centre", f"must be a point within {MAX_COORDINATE:g} m of the centre spot")
    for name in ("kickoff_positions", "receiving_positions"):
        for x, y in getattr(rules, name):
            inside_x = abs(x) <= rules.half_length - rules.robot_radius
            if not (inside_x and abs(y) <= rules.half_width - rules.robot_radius):
                fail(name, f"spot ({x:g}, {y:g}) puts a robot outside the field")


def load_match_file(path: str | Path) -> MatchSetup:
    """Read a match file: top-level rule overrides and an optional `faults` list."""
    data = load_yaml_file(path)
    name = str(path)
    if data is None:
        return MatchSetup()
    if not isinstance(data, YamlMap):
        raise MatchFileError("a match file must be a mapping of rule names to values", Place(name))
    return match_setup(data)


def match_setup(data: YamlMap) -> MatchSetup:
    """Rule overrides and `faults` from a mapping (a match file's, or a scenario's); every
    problem is raised at once (`MatchFileError.problems`)."""
    changes: dict[str, Any] = {}
    where: dict[str, Place] = {}
    faults: list[tuple[Fault, Place]] = []
    problems: list[MatchFileError] = []  # every one, in the file's order
    for key, value in data.items():
        try:
            if key == "faults":
                faults = _faults(value, data.value_place(key), problems)
                continue
            if key not in _RULE_FIELDS:
                close = did_you_mean(str(key), [*_RULE_FIELDS, "faults"])
                hint = f"; {close}" if close else ""
                raise MatchFileError(f"unknown rule `{key}`{hint}", data.key_place(key))
            changes[key] = _coerce(key, value, data.value_place(key))
            where[key] = data.value_place(key)
        except MatchFileError as exc:
            problems.append(exc)
    rules = Rules().replace(**changes)
    validate_rules(rules, where, problems)
    for fault, player_place in faults:
        if not 0 <= fault.player < rules.team_size:
            problems.append(
                MatchFileError(
                    f"fault names player {fault.player}; players are 0 to {rules.team_size - 1}",
                    player_place,
                )
            )
    if problems:
        problems.sort(key=lambda e: (e.place.line, e.place.column) if e.place else (0, 0))
        raise MatchFileError.of(problems)
    return MatchSetup(rules=rules, faults=tuple(fault for fault, _ in faults))


def _coerce(name: str, value: Any, place: Place) -> Any:
    default = getattr(Rules(), name)
    if isinstance(default, str):
        if not isinstance(value, str):
            raise MatchFileError(f"rule `{name}` takes a name, got {value!r}", place)
        return value
    if isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise MatchFileError(f"rule `{name}` takes a number, got {value!r}", place)
        return float(value)
    if name == "corner_centre":
        return _point(name, value, place)
    if not isinstance(value, list) or not value:
        raise MatchFileError(f"rule `{name}` takes a list of [x, y] spots", place)
    return tuple(_point(name, v, place) for v in value)


def _point(name: str, value: Any, place: Place) -> tuple[float, float]:
    ok = isinstance(value, list) and len(value) == 2
    if ok and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
        return (float(value[0]), float(value[1]))
    raise MatchFileError(f"rule `{name}` takes [x, y] points, got {value!r}", place)


def _faults(value: Any, place: Place, problems: list[MatchFileError]) -> list[tuple[Fault, Place]]:
    """The faults, each one that has a problem added to `problems` instead."""
    if not isinstance(value, YamlList):
        raise MatchFileError("`faults` takes a list of {team, player, at, kind}", place)
    out = []
    for index, item in enumerate(value):
        try:
            out.append(_fault(item, value.item_place(index)))
        except MatchFileError as exc:
            problems.append(exc)
    return out


def _fault(item: Any, item_place: Place) -> tuple[Fault, Place]:
    if not isinstance(item, YamlMap):
        raise MatchFileError("each fault is a mapping {team, player, at, kind}", item_place)
    unknown = set(item) - {"team", "player", "at", "kind"}
    if unknown:
        key = sorted(unknown, key=str)[0]
        raise MatchFileError(
            f"unknown fault field `{key}`; a fault has team, player, at, kind",
            item.key_place(key),
        )
    team = item.get("team")
    if team not in ("home", "away"):
        raise MatchFileError("fault `team` must be `home` or `away`", item.value_place("team"))
    player = item.get("player")
    if isinstance(player, bool) or not isinstance(player, int):
        raise MatchFileError("fault `player` must be a player number", item.value_place("player"))
    at = item.get("at", 0.0)
    problem = FAULT_AT.problem(at)
    if problem is not None:
        raise MatchFileError(f"fault `at` {problem}", item.value_place("at"))
    kind = item.get("kind", "stop")
    if kind not in FAULT_KINDS:
        raise MatchFileError(
            f"fault `kind` must be one of {', '.join(FAULT_KINDS)}", item.value_place("kind")
        )
    fault = Fault(team=team, player=player, at=float(at), kind=kind)
    return fault, item.value_place("player")
