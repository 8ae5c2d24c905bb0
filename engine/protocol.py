"""What a controller sees and returns, and what a team is, as far as the engine is concerned.

A team is anything with a `name` and `controllers(side, rules, rng)` that returns one controller
per robot; a controller is anything with `step(percept, inbox) -> Command`. Strategy files compile
to this protocol; tests and benchmarks may implement it in Python directly.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple, Protocol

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
    `ball_z`, `teammates_z` and `opponents_z` are the same vectors as complex numbers x + yj,
    for controllers that do vector arithmetic (the compiled strategies do).
    """

    __slots__ = (
        "step",
        "time",
        "side",
        "player",
        "position",
        "heading",
        "ball",
        "own_goal",
        "opp_goal",
        "teammates",
        "teammate_players",
        "opponents",
        "can_kick",
        "just_scored",
        "ball_z",
        "teammates_z",
        "opponents_z",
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
        position: Vector,
        heading: float,
        ball: Vector,
        own_goal: Vector,
        opp_goal: Vector,
        teammates: Sequence[Vector],
        teammate_players: Sequence[int],
        opponents: Sequence[Vector],
        can_kick: bool,
        just_scored: int,
        goals_for: int,
        goals_against: int,
        rules: Rules,
        ball_z: complex | None = None,
        teammates_z: Sequence[complex] | None = None,
        opponents_z: Sequence[complex] | None = None,
    ):
        self.step = step
        self.time = time
        self.side = side
        self.player = player
        self.position = position
        self.heading = heading
        self.ball = ball
        self.own_goal = own_goal
        self.opp_goal = opp_goal
        self.teammates = teammates
        self.teammate_players = teammate_players
        self.opponents = opponents
        self.can_kick = can_kick
        self.just_scored = just_scored
        self.goals_for = goals_for
        self.goals_against = goals_against
        self.rules = rules
        # the engine passes the complex forms; anyone else gets them derived from the tuples
        self.ball_z = complex(*ball) if ball_z is None else ball_z
        self.teammates_z = [complex(*v) for v in teammates] if teammates_z is None else teammates_z
        self.opponents_z = [complex(*v) for v in opponents] if opponents_z is None else opponents_z


Inbox = Mapping[int, Mapping[str, Any]]  # teammate's player number -> its last broadcast


class Controller(Protocol):
    def step(self, percept: Percept, inbox: Inbox) -> Command: ...


class Team(Protocol):
    name: str

    def controllers(
        self, side: str, rules: Rules, rng: np.random.Generator
    ) -> Sequence[Controller]:
        """One controller per player number, 0 (the goalie slot) first."""
        ...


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
        out: dict[str, Any] = {"step": self.step, "time": self.time, "kind": self.kind}
        if self.side is not None:
            out["side"] = self.side
        if self.player is not None:
            out["player"] = self.player
        out.update(self.data)
        return out
