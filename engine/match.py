"""The match loop: sense, decide, kick, move, referee, record. Same seed, same match, bit for bit.

One step, in this order (docs/engine.md has the reasons):
1. every robot senses the state the last step left (noisy vectors, last step's broadcasts);
2. every controller decides, west robots then east;
3. kicks: a robot that asks to kick with the ball in its kick spot sends it off at `kick_speed`;
4. robots turn and move (SoccerBots kinematics), the ball brakes and pymunk moves it;
5. the referee: goal, free ball on deadlock, shot clock; events; the replay frame.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from teamplay.util.errors import ControllerError, MatchFileError

from .protocol import (
    Command,
    Controller,
    Describing,
    Event,
    Explaining,
    Inbox,
    Percept,
    Team,
)
from .radio import Radio
from .referee import Referee
from .rules import FAULT_AT, SIDES, Fault, Rules, validate_rules
from .sensing import Senses
from .world import World

_COMMAND_HINT = " (a controller returns Command(heading, speed, kick, message))"


@dataclass(frozen=True)
class MatchResult:
    """The outcome of a match. `home` played from the west and kicked off first by default."""

    home: str
    away: str
    home_goals: int
    away_goals: int
    seed: int
    steps: int
    sim_seconds: float
    events: tuple[Event, ...] = field(repr=False)

    @property
    def winner(self) -> str | None:
        if self.home_goals == self.away_goals:
            return None
        return "home" if self.home_goals > self.away_goals else "away"

    def count(self, kind: str, side: str | None = None) -> int:
        return sum(1 for e in self.events if e.kind == kind and (side is None or e.side == side))

    def as_dict(self) -> dict[str, Any]:
        return {
            "home": {"team": self.home, "side": "west", "goals": self.home_goals},
            "away": {"team": self.away, "side": "east", "goals": self.away_goals},
            "seed": self.seed,
            "steps": self.steps,
            "sim_seconds": self.sim_seconds,
            "events": [e.as_dict() for e in self.events],
        }


# what a robot said of one step, for recorders that ask (`Recorder.wants_notes`): its
# controller's `explain()` (None when it has none) and the message it broadcast
Note = tuple[Any, Any]


class Recorder(Protocol):
    """Receives every frame of a match; `engine.replay.ReplayWriter` writes them to a file.

    `start` gets the header and the world before the first step (the kick-off formation, or
    the scenario's set-up); `frame` the world after each step with its events and, when the
    recorder has a true `wants_notes` attribute, each robot's `Note` (else an empty list): the
    match then switches on the controllers' tracing (`tracing(True)`, where a controller has
    it). A recorder may also have `abort()`, called when the match fails or is cut short."""

    def start(self, header: dict[str, Any], world: World) -> None: ...

    def frame(
        self,
        world: World,
        step: int,
        time: float,
        score: Sequence[int],
        events: list[Event],
        notes: list[Note | None],
    ) -> None: ...

    def finish(self, result: MatchResult) -> None: ...


class Match:
    """Two teams on one field. `run()` plays the whole match and returns its result.

    The match can also be played a step at a time, which is what `run()` does and what an
    environment driving some robots from outside uses: `start()`, then `step()` (or `sense()`
    then `act(commands)`, to give some robots' commands from outside) until `over`, then
    `finish()`. `scenario(world)`, when given, runs once after the kick-off formation is placed,
    to set up a situation (place robots and ball with `World.place_robot` and `World.place_ball`).
    """

    def __init__(
        self,
        home: Team,
        away: Team,
        rules: Rules | None = None,
        seed: int = 0,
        faults: Sequence[Fault] = (),
        recorder: Recorder | None = None,
        scenario: Callable[[World], None] | None = None,
    ):
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise ValueError(f"seed must be a whole number, 0 or more; got {seed!r}")
        self.rules = rules = rules or Rules()
        validate_rules(rules)
        for fault in faults:
            problem = FAULT_AT.problem(fault.at)
            if problem is not None:
                raise MatchFileError(f"fault `at` {problem}")
        self.seed = seed
        self.teams = (home, away)
        self.recorder = recorder
        self.scenario = scenario
        streams = np.random.SeedSequence(seed).spawn(5)
        self._physics_rng = np.random.default_rng(streams[0])
        self.senses = Senses(rules, np.random.default_rng(streams[1]))
        self.radio = Radio(rules.team_size, rules.message_loss, np.random.default_rng(streams[2]))
        self.referee = Referee(rules)
        n = rules.team_size
        self.world = World(rules, self._physics_rng)
        self.controllers: list[Controller] = []
        for s, team in enumerate(self.teams):
            made = list(team.controllers(SIDES[s], rules, np.random.default_rng(streams[3 + s])))
            if len(made) != n:
                raise ControllerError(
                    f"team {team.name!r} made {len(made)} controllers; the rules field {n} robots"
                )
            self.controllers.extend(made)
        count = 2 * n
        self._stop_at = [math.inf] * count
        self._mute_at = [math.inf] * count
        for fault in faults:
            i = (0 if fault.team == "home" else n) + fault.player
            step = math.ceil(fault.at / rules.step - 1e-9)
            target = self._stop_at if fault.kind == "stop" else self._mute_at
            target[i] = min(target[i], step)
        self.events: list[Event] = []
        self.k = 0  # the next step to play
        self._just_scored = [0, 0]
        self._percepts: list[Percept | None] | None = None
        self._inboxes: Sequence[Inbox] = []
        self._faulted = [False] * count
        self._muted = [False] * count
        self._headings = [0.0] * count
        self._speeds = [0.0] * count
        self._kicks = [False] * count
        self._started = False
        self.tracing = bool(getattr(recorder, "wants_notes", False))
        self._notes: list[Note | None] = [None] * count if self.tracing else []
        self._explain: list[Callable[[], Any] | None] = []

    # ------------------------------------------------------------------ the whole match

    def run(self, progress: Callable[[int, int], object] | None = None) -> MatchResult:
        """Play the match; `progress(done, total)` is called about a hundred times."""
        try:
            self.start()
            steps = self.rules.steps
            every = max(1, steps // 100)
            while self.k < steps:
                self.step()
                if progress is not None and ((self.k - 1) % every == 0 or self.k == steps):
                    progress(self.k, steps)
            return self.finish()
        except BaseException:
            self.abort()
            raise

    # ------------------------------------------------------------------ step by step

    @property
    def over(self) -> bool:
        return self.k >= self.rules.steps

    @property
    def score(self) -> tuple[int, int]:
        """Goals so far: (west, east)."""
        return (self.referee.score[0], self.referee.score[1])

    def start(self) -> None:
        """The kick-off formation (or the scenario's set-up); the replay's header."""
        if self._started:
            raise RuntimeError("this match has started already")
        self._started = True
        self.world.place_formation(self.rules.first_kickoff)
        self.events.append(Event(0, 0.0, "kickoff", side=self.rules.first_kickoff))
        if self.scenario is not None:
            self.scenario(self.world)  # a test or tutorial sets up a situation instead
        self.referee.start(self.world)
        if self.tracing:
            explaining = [c if isinstance(c, Explaining) else None for c in self.controllers]
            for controller in explaining:
                if controller is not None:
                    controller.tracing(True)
            self._explain = [None if c is None else c.explain for c in explaining]
        if self.recorder is not None:
            self.recorder.start(self._header(), self.world)

    def sense(self) -> list[Percept | None]:
        """This step's percepts, robot by robot (west 0..n, then east; None for a robot that
        has stopped); `act` plays the step."""
        if self._percepts is None:
            k = self.k
            awake = [k < stop for stop in self._stop_at]
            score = self.referee.score
            self._percepts = self.senses.percepts(
                self.world, k, k * self.rules.step, awake, score, self._just_scored
            )
            self._inboxes = self.radio.inboxes()
        return self._percepts

    @property
    def inboxes(self) -> Sequence[Inbox]:
        """What each robot receives at the step `sense` prepared (teammates' last messages)."""
        self.sense()
        return self._inboxes

    def step(self, commands: Mapping[int, Command] | None = None) -> list[Event]:
        """Play one step; `commands` gives robot index -> command for robots driven from outside
        (their controllers are not asked). Returns the step's events."""
        self.sense()
        return self.act(commands)

    def act(self, commands: Mapping[int, Command] | None = None) -> list[Event]:
        """Decide (controllers, or `commands` for the robots it names), kick, move, referee."""
        percepts = self.sense()
        self._percepts = None
        k, t = self.k, self.k * self.rules.step
        events: list[Event] = []
        self._decide(percepts, commands or {}, k, t, events)
        self._just_scored = [0, 0]
        self._kick(percepts, k, t, events)
        world = self.world
        world.move_robots(self._headings, self._speeds)
        world.advance()
        scored = self.referee.judge(world, k, t, events)
        if scored is not None:
            self._just_scored = [1, -1] if scored == 0 else [-1, 1]
        if events:
            self.events.extend(events)
        if self.recorder is not None:
            self.recorder.frame(world, k, t, self.referee.score, events, self._notes)
        self.k += 1
        return events

    def finish(self) -> MatchResult:
        """The result of the steps played; the replay is closed."""
        steps = self.k
        score = self.referee.score
        result = MatchResult(
            home=self.teams[0].name,
            away=self.teams[1].name,
            home_goals=score[0],
            away_goals=score[1],
            seed=self.seed,
            steps=steps,
            sim_seconds=(steps - 1) * self.rules.step,
            events=tuple(self.events),
        )
        if self.recorder is not None:
            self.recorder.finish(result)
        return result

    def abort(self) -> None:
        """The match failed or was cut short: drop what the recorder has written."""
        abort = getattr(self.recorder, "abort", None)
        if abort is not None:
            abort()

    # ------------------------------------------------------------------ one step's parts

    def _decide(
        self,
        percepts: list[Percept | None],
        commands: Mapping[int, Command],
        k: int,
        t: float,
        events: list[Event],
    ) -> None:
        """Every robot's command, and the messages it broadcasts (heard next step)."""
        headings, speeds, kicks = self._headings, self._speeds, self._kicks
        hs = self.world.heading
        inboxes = self._inboxes
        sent: list[dict[int, Mapping[str, Any]]] = [{}, {}]
        n = self.rules.team_size
        for i, percept in enumerate(percepts):
            if percept is None:  # stopped
                if self.tracing:
                    self._notes[i] = None
                if not self._faulted[i]:
                    self._faulted[i] = True
                    events.append(Event(k, t, "fault", SIDES[i // n], i % n, {"fault": "stop"}))
                headings[i], speeds[i], kicks[i] = hs[i], 0.0, False
                continue
            command = commands.get(i)
            try:
                if command is None:
                    command = self.controllers[i].step(percept, inboxes[i])
                heading, speed, kick, message = command
                heading, speed = float(heading), float(speed)
            except Exception as exc:
                raise ControllerError(
                    f"{self.teams[i // n].name}, player {i % n}, step {k}: "
                    f"{type(exc).__name__}: {exc}"
                    + ("" if isinstance(exc, ControllerError) else _COMMAND_HINT)
                ) from exc
            if not speed > 0.0:  # also catches NaN
                speed = 0.0
            elif speed > 1.0:
                speed = 1.0
            if heading - heading != 0.0:  # nan or ±inf
                heading = hs[i]
            headings[i], speeds[i], kicks[i] = heading, speed, bool(kick)
            if self.tracing:
                explain = None if i in commands else self._explain[i]
                self._notes[i] = (None if explain is None else explain(), message)
            if k < self._mute_at[i]:
                if message is not None:
                    sent[i // n][i % n] = message
            elif not self._muted[i]:
                self._muted[i] = True
                events.append(Event(k, t, "fault", SIDES[i // n], i % n, {"fault": "mute"}))
        self.radio.sent = sent

    def _kick(self, percepts: list[Percept | None], k: int, t: float, events: list[Event]) -> None:
        """A robot that asks to kick with the ball in its kick spot sends it off; when two do,
        the later one (west 0..n, then east) wins."""
        kick_noise, push_turn = self.rules.kick_noise, self.rules.push_turn
        n = self.rules.team_size
        hs = self.world.heading
        for i, percept in enumerate(percepts):
            if self._kicks[i] and percept is not None and percept.can_kick:
                direction = hs[i]
                if kick_noise > 0.0:
                    direction += self._physics_rng.uniform(-kick_noise, kick_noise)
                if push_turn > 0.0:
                    direction += self._physics_rng.uniform(0.0, push_turn)
                self.world.kick_ball(direction)
                self.referee.kicked(i)
                events.append(Event(k, t, "kick", SIDES[i // n], i % n))

    def _header(self) -> dict[str, Any]:
        """What a replay's header says of the match: seed, teams, rules, the robots in frame
        order, and each team's own description of its decisions (when it has `describe`)."""
        n = self.rules.team_size
        describe = [team.describe if isinstance(team, Describing) else None for team in self.teams]
        return {
            "seed": self.seed,
            "home": self.teams[0].name,
            "away": self.teams[1].name,
            "rules": self.rules.as_dict(),
            "robots": [
                {"team": self.teams[i // n].name, "side": SIDES[i // n], "player": i % n}
                for i in range(2 * n)
            ],
            "teams": [None if d is None or not self.tracing else d(self.rules) for d in describe],
        }
