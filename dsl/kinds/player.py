"""`role: {player: 0}` or `{players: [1, 2]}`: static roles, by player number."""

from __future__ import annotations

from teamplay.util.yamlsource import YamlList, YamlMap

from ..check.kinds import Checks
from ..load.reader import Reader, is_whole
from ..nodes import Span
from ..runtime.auction import PlanStep
from ..strategy import PlayerStep, Ref
from .base import Field, Kind, register


def _read(read: Reader, role: Ref, how: YamlMap, mode: str, span: Span) -> PlayerStep | None:
    raw = how[mode]
    numbers = raw if isinstance(raw, YamlList) else [raw]
    if not all(is_whole(n) for n in numbers):
        read.report(
            "TP113", "`player` takes a player number (or `players`, a list)", how.value_place(mode)
        )
        return None
    return PlayerStep(role, tuple(numbers), Span.at(how.value_place(mode)), span)


def _check(checker: Checks, step: PlayerStep, index: int, last: bool) -> None:
    checker.role(step.role)
    place = step.players_span
    for number in step.players:
        if not 0 <= number < checker.team_size:
            end = place.column + len(str(number))
            checker.report(
                "TP113",
                f"player {number} does not exist: players are 0 to {checker.team_size - 1}",
                Span(place.path, place.line, place.column, place.line, end),
            )


def _plan(index: int, step: PlayerStep, roles: tuple[str, ...], team_size: int) -> PlanStep:
    return PlanStep("players", roles.index(step.role.name), step.players)


PLAYER = register(
    Kind(
        name="player",
        doc="those player numbers (static roles)",
        step=PlayerStep,
        written="`role: {player: 0}`, or `players: [1, 2]` for several",
        modes=("player", "players"),
        fields=(
            Field(
                "player",
                "this player number",
                {"type": "integer", "minimum": 0},
            ),
            Field(
                "players",
                "these player numbers",
                {"type": "array", "items": {"type": "integer", "minimum": 0}},
            ),
        ),
        read=_read,
        check=_check,
        plan=_plan,
    )
)
