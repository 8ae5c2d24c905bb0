"""Testing strategies from Python: play a situation and read what happened, with no reaching
into private attributes. `pytest` (with teamplay installed) also collects scenario files
(`*.scenario.yaml`) by itself and gives this module's `play` as a fixture (docs/testing.md).

    from teamplay.testing import play

    def test_the_attacker_goes_for_the_ball():
        run = play("market", setup={"ball": (0.3, 0.0)}, duration=3)
        assert run.first(lambda s: abs(s.robot(3) - s.ball) < 0.1) is not None
        assert run.roles(3)[-1] == "attacker"

Positions are as the team under test sees the field attacking east (turned 180° when it plays
from the east end), exact; vectors are complex numbers x + yj.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from teamplay.apps.scenarios.formulas import FieldState
from teamplay.apps.scenarios.load import IDLE, team_spec
from teamplay.apps.scenarios.model import Placement, Scenario
from teamplay.apps.scenarios.run import Watcher, _fault_for, place
from teamplay.dsl.ast import Span
from teamplay.dsl.teams import resolve_team
from teamplay.engine.match import Match, MatchResult, Note
from teamplay.engine.protocol import Event
from teamplay.engine.rules import Fault, Rules
from teamplay.engine.world import World

__all__ = ["Played", "State", "play"]


@dataclass
class State:
    """The field after one step, as the team under test sees it."""

    _s: FieldState
    _roles: tuple[str, ...]

    @property
    def time(self) -> float:
        return self._s.time

    @property
    def ball(self) -> complex:
        return self._s.ball

    def robot(self, player: int) -> complex:
        return self._s.robots[player]

    def opponent(self, player: int) -> complex:
        return self._s.opponents[player]

    def heading(self, player: int) -> float:
        return self._s.headings[player]

    def role(self, player: int) -> str | None:
        """The robot's role (None when it has stopped or its team has no roles to trace)."""
        index = self._s.roles[player]
        return None if index is None else self._roles[index]

    @property
    def goals_for(self) -> int:
        return int(self._s.counts["goals_for"])

    @property
    def goals_against(self) -> int:
        return int(self._s.counts["goals_against"])


@dataclass
class Played:
    """A played situation: the field after every step, the events and the result."""

    states: list[State]
    events: list[Event]
    result: MatchResult
    side: str
    roles_of_team: tuple[str, ...] = field(default=())

    def at(self, time: float) -> State:
        """The state at `time` (the last one at or before it)."""
        best = self.states[0]
        for state in self.states:
            if state.time > time + 1e-9:
                break
            best = state
        return best

    def first(self, condition: Callable[[State], bool]) -> float | None:
        """The first time the condition holds, or None."""
        return next((s.time for s in self.states if condition(s)), None)

    def roles(self, player: int) -> list[str | None]:
        return [s.role(player) for s in self.states]

    def positions(self, player: int) -> list[complex]:
        return [s.robot(player) for s in self.states]

    def count(self, kind: str, by_team: bool = True) -> int:
        """Events of a kind (goal, kick, pass, free_ball...), by the team under test's side."""
        return sum(
            1
            for e in self.events
            if e.kind == kind and (not by_team or e.side in (None, self.side))
        )


def _placement(value: Any, ball: bool = False) -> Placement:
    span = Span("<python>", 0, 0, 0, 0)
    if isinstance(value, Mapping):
        at = value["at"]
        vx, vy = value.get("velocity", (0.0, 0.0))
        return Placement(float(at[0]), float(at[1]), span, value.get("heading"), vx, vy)
    x, y, *rest = value
    return Placement(float(x), float(y), span, float(rest[0]) if rest else None)


def play(
    team: str,
    opponent: str | None = None,
    *,
    setup: Mapping[str, Any] | None = None,
    rules: Rules | None = None,
    duration: float | None = None,
    seed: int = 1,
    side: str = "west",
    faults: Sequence[Fault] = (),
    set: Mapping[str, float] | None = None,  # noqa: A002  (as the command line's --set)
    opponent_set: Mapping[str, float] | None = None,
) -> Played:
    """Play `team` (a strategy file or a shipped name) from `side` against `opponent`, from a
    set-up such as `{"ball": (0.3, 0), "home": {3: (0.1, 0, 0)}, "away": {0: (1.2, 0)}}`
    (positions as the team sees the field attacking east; robots not placed keep their kick-off
    spots), for `duration` seconds (default 10); `faults` name `home` for the team under test.
    The default opponent stands still."""
    setup = setup or {}
    rules = rules or Rules(duration=10.0)
    if duration is not None:
        rules = rules.replace(duration=duration)
    compiled = resolve_team(team, tuple((set or {}).items()))
    against = team_spec(opponent, Path.cwd()) if opponent is not None else str(IDLE)
    roles = tuple(compiled.checked.strategy.roles)
    scenario = Scenario(
        name="python",
        path="<python>",
        span=Span("<python>", 0, 0, 0, 0),
        team=team,
        opponent=against,
        side=side,
        rules=rules,
        faults=tuple(faults),
        ball=_placement(setup["ball"], ball=True) if "ball" in setup else None,
        home=tuple((int(p), _placement(v)) for p, v in setup.get("home", {}).items()),
        away=tuple((int(p), _placement(v)) for p, v in setup.get("away", {}).items()),
        roles=roles,
    )
    other = resolve_team(against, tuple((opponent_set or {}).items()))
    watcher = _Keeper(scenario)
    west, east = (compiled, other) if side == "west" else (other, compiled)
    match = Match(
        west,
        east,
        rules=rules,
        seed=seed,
        faults=tuple(_fault_for(f, side) for f in scenario.faults),
        recorder=watcher,
        scenario=lambda world: place(scenario, world),
    )
    result = match.run()
    return Played(watcher.kept, list(result.events), result, side, roles)


class _Keeper(Watcher):
    """The scenario watcher keeping every state instead of judging expectations."""

    def __init__(self, scenario: Scenario):
        from teamplay.apps.scenarios.formulas import Evaluator

        super().__init__(scenario, Evaluator(scenario.roles, {}))
        self.kept: list[State] = []

    def frame(
        self,
        world: World,
        step: int,
        time: float,
        score: Sequence[int],
        events: list[Event],
        notes: list[Note | None],
    ) -> None:
        super().frame(world, step, time, score, events, notes)
        assert self.state is not None
        self.kept.append(State(self.state, self.s.roles))
