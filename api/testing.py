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

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from teamplay.apps.scenarios.formulas import FieldState
from teamplay.apps.scenarios.load import IDLE, team_spec
from teamplay.apps.scenarios.model import Placement, Scenario
from teamplay.apps.scenarios.run import Watcher, _fault_for, place
from teamplay.dsl.nodes import Span
from teamplay.dsl.teams import resolve_team
from teamplay.engine.match import Match, MatchResult, Note
from teamplay.engine.protocol import Event
from teamplay.engine.rules import (
    OPTION_RANGES,
    SIDES,
    Fault,
    Rules,
    fault_problem,
    validate_rules,
)
from teamplay.engine.world import World
from teamplay.util.errors import MatchFileError, OptionError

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


def _numbers(value: Any, sizes: tuple[int, ...]) -> list[float] | None:
    """`value` as finite floats when it is a sequence of one of `sizes` numbers, else None."""
    if isinstance(value, str | bytes) or not isinstance(value, Sequence | np.ndarray):
        return None
    items = list(value)
    if len(items) not in sizes:
        return None
    if not all(isinstance(v, int | float | np.integer | np.floating) for v in items):
        return None
    if any(isinstance(v, bool | np.bool_) for v in items):
        return None
    numbers = [float(v) for v in items]
    return numbers if all(math.isfinite(v) for v in numbers) else None


def _placement(value: Any, where: str, ball: bool = False) -> Placement:
    """A placement given from Python; a bad one is an OptionError naming it (`where`)."""
    span = Span("<python>", 0, 0, 0, 0)
    shape = (
        "(x, y) or {'at': (x, y), 'velocity': (vx, vy)}"
        if ball
        else "(x, y), (x, y, heading) or {'at': (x, y), 'heading': h}"
    )
    bad = OptionError(f"{where}: {shape}, in metres and radians (finite); not {value!r}")
    if isinstance(value, Mapping):
        if set(value) - ({"at", "velocity"} if ball else {"at", "heading"}) or "at" not in value:
            raise bad
        at = _numbers(value["at"], (2,))
        velocity = _numbers(value.get("velocity", (0.0, 0.0)), (2,))
        heading = value.get("heading")
        heading_ok = heading is None or (_numbers([heading], (1,)) is not None)
        if at is None or velocity is None or not heading_ok:
            raise bad
        return Placement(at[0], at[1], span, None if heading is None else float(heading), *velocity)
    numbers = _numbers(value, (2,) if ball else (2, 3))
    if numbers is None:
        raise bad
    return Placement(numbers[0], numbers[1], span, numbers[2] if len(numbers) == 3 else None)


def _robots(
    setup: Mapping[str, Any], key: str, team_size: int
) -> tuple[tuple[int, Placement], ...]:
    robots = setup.get(key, {})
    if not isinstance(robots, Mapping):
        raise OptionError(
            f"setup[{key!r}]: a mapping of player numbers to placements, not {robots!r}"
        )
    out = []
    for player, spot in robots.items():
        if isinstance(player, bool) or not isinstance(player, int | np.integer):
            raise OptionError(f"setup[{key!r}]: player {player!r} is not a player number")
        if not 0 <= player < team_size:
            raise OptionError(
                f"setup[{key!r}]: player {player} does not exist: players are 0 to {team_size - 1}"
            )
        out.append((int(player), _placement(spot, f"setup[{key!r}][{player}]")))
    return tuple(out)


def _checked(
    setup: Any, rules: Any, seed: Any, side: Any, faults: Any
) -> tuple[Mapping[str, Any], Rules]:
    """The options of `play` that are not teams, checked (OptionError names a bad one)."""
    if setup is None:
        setup = {}
    if not isinstance(setup, Mapping) or set(setup) - {"ball", "home", "away"}:
        raise OptionError(f"setup: a mapping with ball, home and away, not {setup!r}")
    if rules is None:
        rules = Rules(duration=10.0)
    if not isinstance(rules, Rules):
        raise OptionError(f"rules: a teamplay Rules, not {rules!r}")
    allowed = OPTION_RANGES["seed"]
    if isinstance(seed, bool) or not allowed.contains(seed):
        raise OptionError(f"seed: a whole number from 0 to {int(allowed.high)}, not {seed!r}")
    if side not in SIDES:
        raise OptionError(f"side: west or east, not {side!r}")
    if isinstance(faults, str) or not isinstance(faults, Sequence):
        raise OptionError(f"faults: a list of Fault(team, player, at, kind), not {faults!r}")
    return setup, rules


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
    setup, rules = _checked(setup, rules, seed, side, faults)
    if duration is not None:
        rules = rules.replace(duration=duration)
    try:
        validate_rules(rules)
    except MatchFileError as exc:
        raise OptionError(f"rules: {exc.message}") from None
    for fault in faults:
        problem = fault_problem(fault, rules.team_size)
        if problem is not None:
            raise OptionError(f"faults: {problem}")
    n = rules.team_size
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
        ball=_placement(setup["ball"], "setup['ball']", ball=True) if "ball" in setup else None,
        home=_robots(setup, "home", n),
        away=_robots(setup, "away", n),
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
