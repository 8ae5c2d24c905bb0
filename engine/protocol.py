"""What a controller sees and returns, and what a team is, as far as the engine is concerned.

A team is anything with a `name` and `controllers(side, rules, rng)` that returns one controller
per robot; a controller is anything with `step(percept, inbox) -> Command`. For the decision
trace a controller may also be `Explaining` and a team `Describing`. Strategy files compile
to this protocol; tests and benchmarks may implement it in Python directly.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Protocol, cast, runtime_checkable

import numpy as np

from .rules import Rules

Vector = Sequence[float]  # (x, y); egocentric vectors point in the field's global orientation


class Command(NamedTuple):
    """One robot's decision for one step.

    heading: the absolute direction to turn toward (radians, counter-clockwise from east);
    speed: fraction of the top speed, clamped to [0, 1]; kick: kick if the ball is in the kick
    spot; message: a small mapping broadcast to teammates, who receive it next step.
    """

    heading: float
    speed: float
    kick: bool = False
    message: Mapping[str, Any] | None = None


class Percept:
    """What one robot senses at the start of a step. Nothing global, nothing exact but its pose.

    Vectors are egocentric (from the robot's centre) in the field's global orientation, to the
    centre of each object, with Gaussian noise of standard deviation `rules.noise` on each axis
    for the ball and the other robots; goals are exact because each robot knows where it is.
    `position`, `own_goal`, `opp_goal`, `ball`, `teammates` and `opponents` are (x, y) pairs;
    the `_z` slots hold the same vectors as complex numbers x + yj, which is how the engine
    computes them and how compiled strategies use them. The constructor takes either form.
    """

    __slots__ = (
        "step",
        "time",
        "side",
        "player",
        "position_z",
        "heading",
        "ball_z",
        "own_goal_z",
        "opp_goal_z",
        "teammates_z",
        "teammate_players",
        "opponents_z",
        "can_kick",
        "just_scored",
        "goals_for",
        "goals_against",
        "rules",
    )

    def __init__(
        self,
        step: int,
        time: float,
        side: str,
        player: int,
        position: Vector | complex,
        heading: float,
        ball: Vector | complex,
        own_goal: Vector | complex,
        opp_goal: Vector | complex,
        teammates: Sequence[Vector] | Sequence[complex],
        teammate_players: Sequence[int],
        opponents: Sequence[Vector] | Sequence[complex],
        can_kick: bool,
        just_scored: int,
        goals_for: int,
        goals_against: int,
        rules: Rules,
    ):
        self.step = step
        self.time = time
        self.side = side
        self.player = player
        self.position_z = _complex(position)
        self.heading = heading
        self.ball_z = _complex(ball)
        self.own_goal_z = _complex(own_goal)
        self.opp_goal_z = _complex(opp_goal)
        self.teammates_z = _complex_list(teammates)
        self.teammate_players = teammate_players
        self.opponents_z = _complex_list(opponents)
        self.can_kick = can_kick
        self.just_scored = just_scored
        self.goals_for = goals_for
        self.goals_against = goals_against
        self.rules = rules

    @property
    def position(self) -> tuple[float, float]:
        return (self.position_z.real, self.position_z.imag)

    @property
    def own_goal(self) -> tuple[float, float]:
        return (self.own_goal_z.real, self.own_goal_z.imag)

    @property
    def opp_goal(self) -> tuple[float, float]:
        return (self.opp_goal_z.real, self.opp_goal_z.imag)

    @property
    def ball(self) -> tuple[float, float]:
        return (self.ball_z.real, self.ball_z.imag)

    @property
    def teammates(self) -> list[tuple[float, float]]:
        return [(v.real, v.imag) for v in self.teammates_z]

    @property
    def opponents(self) -> list[tuple[float, float]]:
        return [(v.real, v.imag) for v in self.opponents_z]


def _complex(vector: Vector | complex) -> complex:
    return vector if isinstance(vector, complex) else complex(*vector)


def _complex_list(vectors: Sequence[Vector] | Sequence[complex]) -> list[complex]:
    if vectors and type(vectors[0]) is complex:
        return cast("list[complex]", vectors)  # (the engine's own list, as it is)
    return [complex(*v) for v in cast("Sequence[Vector]", vectors)]


Inbox = Mapping[int, Mapping[str, Any]]  # teammate's player number -> its last broadcast


class Controller(Protocol):
    def step(self, percept: Percept, inbox: Inbox) -> Command: ...


@runtime_checkable
class Explaining(Protocol):
    """What a controller may also have, for the decision trace: `tracing(True)` switches on
    recording its decisions (the match calls it when its recorder wants notes), and `explain()`
    says what it decided at its last step, which the recorder writes as it is (JSON)."""

    def tracing(self, on: bool) -> None: ...

    def explain(self) -> Any: ...


class Team(Protocol):
    name: str

    def controllers(
        self, side: str, rules: Rules, rng: np.random.Generator
    ) -> Sequence[Controller]:
        """One controller per player number, 0 (the goalie slot) first."""
        ...


@runtime_checkable
class Describing(Protocol):
    """What a team may also have: `describe(rules)`, what a reader of its decision trace needs
    (its roles, steps and branches), which the replay's header holds."""

    def describe(self, rules: Rules) -> dict[str, Any]: ...


@dataclass(frozen=True, slots=True)
class Event:
    """Something the referee saw: goal, kickoff, free_ball, shot_clock, kick, pass, fault."""

    step: int
    time: float
    kind: str
    side: str | None = None
    player: int | None = None
    data: Mapping[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        """The event as JSON: its time rounded to the microsecond (steps are exact)."""
        out: dict[str, Any] = {"step": self.step, "time": round(self.time, 6), "kind": self.kind}
        if self.side is not None:
            out["side"] = self.side
        if self.player is not None:
            out["player"] = self.player
        out.update(self.data)
        return out
