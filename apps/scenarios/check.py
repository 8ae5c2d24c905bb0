"""Checking a scenario file as the linter checks a strategy: its structure (`load.py`), its
teams (they exist and lint clean), its set-up (on the field, robots apart) and its formulas
(`formulas.py`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

from teamplay.dsl.compiled import CompiledTeam
from teamplay.dsl.diagnostics import ERROR, Diagnostic, diagnostic
from teamplay.dsl.nodes import Span
from teamplay.dsl.pipeline import Overrides
from teamplay.dsl.vocabulary import BOOLEAN
from teamplay.engine.rules import SIDES
from teamplay.util.errors import TeamplayError
from teamplay.util.names import did_you_mean

from .formulas import ScenarioChecker
from .load import read_scenarios
from .model import Scenario

# (spec, overrides) -> its compiled team, or why it is not one
Teams = dict[tuple[str, Overrides], CompiledTeam | TeamplayError]

SUFFIX = ".scenario.yaml"


def is_scenario_file(path: str | Path) -> bool:
    return str(path).endswith(SUFFIX)


@dataclass
class CheckedScenarios:
    path: str
    scenarios: list[Scenario]
    diagnostics: list[Diagnostic]
    sources: dict[str, str]

    @property
    def ok(self) -> bool:
        return not any(d.severity == ERROR for d in self.diagnostics)


def check_file(path: str | Path) -> CheckedScenarios:
    """Read and check a scenario file; every diagnostic, sorted by place."""
    scenarios, diagnostics, text = read_scenarios(path)
    out = []
    teams: Teams = {}  # (spec, overrides) -> its compiled team, or why it is not one
    sources = {str(path): text}
    listed: dict[Diagnostic, Diagnostic] = {}  # a team file's error -> the TP124 it follows
    for scenario in scenarios:
        scenario, found = _check(scenario, teams, sources, listed)
        diagnostics += found
        out.append(scenario)
    # by place; a team's own errors right after the TP124 that names the team
    order = {d: n for n, d in enumerate(diagnostics)}
    diagnostics.sort(
        key=lambda d: (*listed.get(d, d).sort_key(), d in listed, order[d] if d in listed else 0)
    )
    return CheckedScenarios(str(path), out, diagnostics, sources)


def _team_errors(spec: str, sets: Overrides, sources: dict[str, str]) -> list[Diagnostic]:
    """The errors of a team file that does not compile, with its sources (for their quotes)."""
    from teamplay.dsl.pipeline import check_file as check_strategy
    from teamplay.dsl.teams import find_strategy, split_spec

    try:
        checked = check_strategy(find_strategy(split_spec(spec)[0]), overrides=sets)
    except TeamplayError:
        return []
    sources.update(checked.strategy.sources)
    return [d for d in checked.diagnostics if d.severity == ERROR]


def _check(
    scenario: Scenario,
    teams: Teams,
    sources: dict[str, str] | None = None,
    listed: dict[Diagnostic, Diagnostic] | None = None,
) -> tuple[Scenario, list[Diagnostic]]:
    """One scenario's diagnostics; `teams` holds the teams compiled for the file's earlier
    scenarios, which often name the same ones. A team file with errors is a TP124 followed by
    its errors (`listed` maps each to that TP124; once a file: later TP124s say so)."""
    from teamplay.dsl.teams import resolve_team
    from teamplay.util.errors import StrategyError

    sources = {} if sources is None else sources
    listed = {} if listed is None else listed
    found: list[Diagnostic] = []
    roles: tuple[str, ...] = ()
    for key, spec, sets in (
        ("team", scenario.team, scenario.team_set),
        ("opponent", scenario.opponent, scenario.opponent_set),
    ):
        if not spec:
            continue
        if (spec, sets) not in teams:
            try:
                teams[spec, sets] = resolve_team(spec, sets)
            except TeamplayError as exc:
                teams[spec, sets] = exc
        compiled = teams[spec, sets]
        if isinstance(compiled, TeamplayError):
            message = compiled.message.splitlines()[0].partition(" (shipped:")[0]
            at = dict(scenario.places).get(key, scenario.span)
            errors = []
            if isinstance(compiled, StrategyError):
                errors = _team_errors(spec, sets, sources)
            if errors:
                shown = [d for d in errors if d not in listed]
                word = "1 error" if len(errors) == 1 else f"{len(errors)} errors"
                where = "listed below" if shown else "listed above"
                head = diagnostic("TP124", f"`{key}` {spec} has {word} ({where})", at)
                found.append(head)
                for d in shown:
                    listed[d] = head
                found += shown
                continue
            folder = Path(scenario.path).parent
            nearby = [p.name for p in folder.glob("*.y*ml") if not is_scenario_file(p)]
            hint = did_you_mean(Path(spec).name, nearby) if "/" not in message else None
            found.append(diagnostic("TP124", f"`{key}` {spec}: {message}", at, hint))
            continue
        if key == "team":
            roles = tuple(compiled.checked.strategy.roles)
    scenario = replace(scenario, roles=roles)
    checker = ScenarioChecker(scenario.path, roles)
    for expectation in scenario.expect:
        checker.formula(expectation.formula, BOOLEAN, "an expectation")
    found += checker.out
    found += _setup(scenario)
    return scenario, found


def _setup(scenario: Scenario) -> list[Diagnostic]:
    """TP123 for a robot off the field or on another, and a ball inside a robot."""
    rules = scenario.rules
    side = scenario.side
    other = SIDES[1 - SIDES.index(side)]
    r, rb = rules.robot_radius, rules.ball_radius
    spots: dict[tuple[str, int], tuple[float, float, Span | None]] = {}
    for team_side in SIDES:  # the kick-off formation, as the team under test sees it
        kicking = team_side == rules.first_kickoff
        for player, (x, y) in enumerate(rules.formation(team_side, kicking)):
            if side == "east":
                x, y = -x, -y
            spots[(team_side, player)] = (x, y, None)
    for team_side, placed in ((side, scenario.home), (other, scenario.away)):
        for player, spot in placed:
            spots[(team_side, player)] = (spot.x, spot.y, spot.span)
    out = []
    hx, hy = rules.half_length - r, rules.half_width - r
    for x, y, span in spots.values():
        if span is not None and (abs(x) > hx or abs(y) > hy):
            message = f"({x:g}, {y:g}) puts the robot off the field (|x| <= {hx:g}, |y| <= {hy:g})"
            out.append(diagnostic("TP123", message, span))
    items = list(spots.items())
    for i, (_, (xa, ya, span_a)) in enumerate(items):
        for (side_b, b), (xb, yb, span_b) in items[:i]:
            gap = math.hypot(xa - xb, ya - yb)
            at = span_a or span_b
            if gap < 2 * r and at is not None:
                who = f"{'home' if side_b == side else 'away'} player {b}"
                out.append(
                    diagnostic(
                        "TP123",
                        f"this robot stands on {who} (their centres {gap:.3f} m apart)",
                        at,
                        "move one, or place the other too (the rest keep their kick-off spots)",
                    )
                )
    ball = scenario.ball
    if ball is not None:
        bx, by = ball.x, ball.y
        if abs(bx) > rules.half_length - rb or abs(by) > rules.half_width - rb:
            out.append(
                diagnostic("TP123", f"({bx:g}, {by:g}) puts the ball off the field", ball.span)
            )
        for (team_side, player), (x, y, _) in spots.items():
            if math.hypot(x - bx, y - by) < r + rb:
                whose = "home" if team_side == side else "away"
                message = f"the ball is inside {whose} player {player}"
                out.append(diagnostic("TP123", message, ball.span))
    return out
