"""Playing a scenario: each seed a match from the set-up, each expectation watched step by step
over the true state of the field; a failing seed is played again into a replay (and a viewer
page) for the author to look at. A seed's outcome depends on the seed alone."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from teamplay.dsl.teams import resolve_team
from teamplay.dsl.vocabulary import Value
from teamplay.engine.match import Match, MatchResult, Note, Recorder
from teamplay.engine.protocol import Event
from teamplay.engine.rules import SIDES, Fault
from teamplay.engine.world import World

from .formulas import Evaluator, FieldState
from .model import Expectation, Scenario


@dataclass
class Verdict:
    """One expectation on one seed: held or not, with what to say when not."""

    expectation: Expectation
    held: bool = True
    decided: bool = False
    at: float | None = None  # when it failed (always, never), or held (eventually)
    best: float = -math.inf  # eventually: how close it came (`Evaluator.margin`)
    best_at: float = 0.0
    values: list[tuple[str, Any]] = field(default_factory=list)


@dataclass
class SeedOutcome:
    seed: int
    verdicts: list[Verdict]
    goals: tuple[int, int]
    replay: str | None = None
    page: str | None = None

    @property
    def passed(self) -> bool:
        return all(v.held for v in self.verdicts)


@dataclass
class Outcome:
    """A scenario over its seeds."""

    scenario: Scenario
    seeds: list[SeedOutcome]

    @property
    def rate(self) -> float:
        return sum(s.passed for s in self.seeds) / max(1, len(self.seeds))

    @property
    def passed(self) -> bool:
        return self.rate >= self.scenario.rate - 1e-12


def _frame(x: float, y: float, side: str) -> tuple[float, float]:
    """A point as the team under test sees it (attacking east), to the field's, or back."""
    return (x, y) if side == "west" else (-x, -y)


def place(scenario: Scenario, world: World) -> None:
    """Put the ball and the robots where the scenario says (the others stay in formation)."""
    side = scenario.side
    other = SIDES[1 - SIDES.index(side)]
    turn = 0.0 if side == "west" else math.pi
    for team_side, placed in ((side, scenario.home), (other, scenario.away)):
        for player, spot in placed:
            x, y = _frame(spot.x, spot.y, side)
            default = 0.0 if team_side == side else math.pi  # facing the other's goal
            heading = (spot.heading if spot.heading is not None else default) + turn
            world.place_robot(team_side, player, x, y, heading)
    if scenario.ball is not None:
        b = scenario.ball
        x, y = _frame(b.x, b.y, side)
        vx, vy = _frame(b.vx, b.vy, side)
        world.place_ball(x, y, vx, vy)


class Watcher:
    """A recorder that keeps the field's true state and the team's roles, and decides each
    expectation as the match goes."""

    wants_notes = True

    def __init__(self, scenario: Scenario, evaluator: Evaluator):
        self.s = scenario
        self.evaluator = evaluator
        self.verdicts = [Verdict(e) for e in scenario.expect]
        n = scenario.rules.team_size
        self.home = SIDES.index(scenario.side) * n
        self.away = (1 - SIDES.index(scenario.side)) * n
        self.counts = {k: 0.0 for k in ("kicks", "passes", "opponent_kicks", "opponent_passes")}
        self.counts |= {"free_balls": 0.0, "goals_for": 0.0, "goals_against": 0.0}
        self.last: tuple[list[float], list[float]] | None = None
        self.state: FieldState | None = None
        self.stopped = [False] * n

    def start(self, header: dict[str, Any], world: World) -> None:
        self.last = (list(world.x), list(world.y))

    def frame(
        self,
        world: World,
        step: int,
        time: float,
        score: Sequence[int],
        events: list[Event],
        notes: list[Note | None],
    ) -> None:
        self._count(events, score)
        state = self._state(world, (step + 1) * world.rules.step, notes)
        self.state = state
        for verdict in self.verdicts:
            if not verdict.decided:
                self._judge(verdict, state)

    def finish(self, result: MatchResult) -> None:
        state = self.state
        for verdict in self.verdicts:
            e = verdict.expectation
            if verdict.decided or state is None:
                continue
            if e.kind == "at_end":
                verdict.held = bool(self._holds(e, state, record=True))
                if not verdict.held:
                    verdict.at = state.time
            elif e.kind == "eventually":
                verdict.held = False
            verdict.decided = True

    @property
    def done(self) -> bool:
        """Every expectation decided already: the rest of the match cannot change them."""
        return all(v.decided for v in self.verdicts)

    def _count(self, events: list[Event], score: Sequence[int]) -> None:
        side = self.s.side
        for e in events:
            if e.kind in ("kick", "pass"):
                key = {"kick": "kicks", "pass": "passes"}[e.kind]
                self.counts[key if e.side == side else f"opponent_{key}"] += 1
            elif e.kind == "free_ball":
                self.counts["free_balls"] += 1
            elif e.kind == "fault" and e.side == side and e.player is not None:
                self.stopped[e.player] = e.data.get("fault") == "stop"
        mine = SIDES.index(side)
        self.counts["goals_for"] = float(score[mine])
        self.counts["goals_against"] = float(score[1 - mine])

    def _state(self, world: World, t: float, notes: list[Note | None]) -> FieldState:
        side, n = self.s.side, self.s.rules.team_size
        turn = 0.0 if side == "west" else math.pi

        def point(x: float, y: float) -> complex:
            return complex(*_frame(x, y, side))

        xs, ys = world.x, world.y
        last_x, last_y = self.last or (xs, ys)
        speeds = [
            math.hypot(xs[i] - last_x[i], ys[i] - last_y[i]) / world.rules.step
            for i in range(self.home, self.home + n)
        ]
        self.last = (list(xs), list(ys))
        roles: list[int | None] = []
        for i in range(self.home, self.home + n):
            note = notes[i] if notes else None
            roles.append(None if note is None or note[0] is None else note[0][0])
        goal = world.rules.goal_point(side)
        other = world.rules.goal_point(SIDES[1 - SIDES.index(side)])
        return FieldState(
            time=round(t, 9),
            ball=point(world.ball_x, world.ball_y),
            ball_velocity=point(world.ball_vx, world.ball_vy),
            robots=[point(xs[i], ys[i]) for i in range(self.home, self.home + n)],
            opponents=[point(xs[i], ys[i]) for i in range(self.away, self.away + n)],
            headings=[
                math.remainder(world.heading[i] - turn, 2 * math.pi)
                for i in range(self.home, self.home + n)
            ],
            speeds=speeds,
            roles=roles,
            stopped=list(self.stopped),
            counts=dict(self.counts),
            own_goal=point(*goal),
            opp_goal=point(*other),
        )

    def _holds(self, e: Expectation, state: FieldState, record: bool = False) -> bool:
        evaluator = self.evaluator
        if record:
            evaluator.seen = []
        try:
            return bool(evaluator.value(e.formula.node, state))
        finally:
            if record:
                self._values = evaluator.seen or []
                evaluator.seen = None

    def _judge(self, verdict: Verdict, state: FieldState) -> None:
        e, t = verdict.expectation, state.time
        if e.kind == "at_end":
            return
        if e.kind == "eventually":
            if e.within is not None and t > e.within + 1e-9:
                verdict.held, verdict.decided = False, True
                return
            if self._holds(e, state):
                verdict.held, verdict.decided, verdict.at = True, True, t
                return
            margin = self.evaluator.margin(e.formula.node, state)
            if margin > verdict.best:
                self._holds(e, state, record=True)
                verdict.best, verdict.best_at, verdict.values = margin, t, self._values
            return
        if t < e.after - 1e-9:
            return
        if e.until is not None and t > e.until + 1e-9:
            verdict.decided = True
            return
        holds = self._holds(e, state)
        if holds != (e.kind == "always"):
            self._holds(e, state, record=True)
            verdict.held, verdict.decided, verdict.at = False, True, t
            verdict.values = self._values


class Tee:
    """Two recorders as one (the watcher and a replay writer)."""

    def __init__(self, *recorders: Recorder):
        self.recorders = recorders
        self.wants_notes = any(getattr(r, "wants_notes", False) for r in recorders)

    def start(self, header: dict[str, Any], world: World) -> None:
        for r in self.recorders:
            r.start(header, world)

    def frame(
        self,
        world: World,
        step: int,
        time: float,
        score: Sequence[int],
        events: list[Event],
        notes: list[Note | None],
    ) -> None:
        for r in self.recorders:
            r.frame(world, step, time, score, events, notes)

    def finish(self, result: MatchResult) -> None:
        for r in self.recorders:
            r.finish(result)

    def abort(self) -> None:
        for r in self.recorders:
            abort = getattr(r, "abort", None)
            if abort is not None:
                abort()


def play_seed(scenario: Scenario, seed: int, replay: Path | None = None) -> SeedOutcome:
    """One seed of a scenario (to its end, or until every expectation is decided; with
    `replay`, always to the end, written there)."""
    team = resolve_team(scenario.team, scenario.team_set)
    opponent = resolve_team(scenario.opponent, scenario.opponent_set)
    rules = scenario.rules
    values = {name: float(getattr(rules, v.source.detail)) for name, v in _rule_values().items()}
    watcher = Watcher(scenario, Evaluator(scenario.roles, values))
    recorder: Any = watcher
    if replay is not None:
        from teamplay.engine.replay import ReplayWriter

        recorder = Tee(watcher, ReplayWriter(replay))
    west, east = (team, opponent) if scenario.side == "west" else (opponent, team)
    faults = tuple(_fault_for(f, scenario.side) for f in scenario.faults)
    match = Match(
        west,
        east,
        rules=rules,
        seed=seed,
        faults=faults,
        recorder=recorder,
        scenario=lambda world: place(scenario, world),
    )
    try:
        match.start()
        while match.k < rules.steps and (replay is not None or not watcher.done):
            match.step()
        result = match.finish()
    except BaseException:
        match.abort()
        raise
    mine = SIDES.index(scenario.side)
    goals = (result.home_goals, result.away_goals)
    return SeedOutcome(seed, watcher.verdicts, (goals[mine], goals[1 - mine]))


def _fault_for(fault: Fault, side: str) -> Fault:
    """A scenario's fault names `home` (the team under test) and `away` (its opponent); the
    match names its west team home."""
    from dataclasses import replace

    if side == "west":
        return fault
    return replace(fault, team="away" if fault.team == "home" else "home")


def _rule_values() -> dict[str, Value]:
    from teamplay.dsl.vocabulary import VALUES

    return {n: v for n, v in VALUES.items() if v.source.kind == "rule"}
