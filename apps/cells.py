"""Where one team's robots stand: robot-steps in each of the 12 cells of the paper's grid.

A probe for tournament fixtures (`apps/tournament.py`): its recorder counts, every step, the
robots of one team in each cell, numbered as the other team sees the field (the language's
`cell(point)`); the summary is the 12 counts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from teamplay.dsl.vocabulary import FUNCTIONS
from teamplay.engine.match import MatchResult, Note
from teamplay.engine.protocol import Event
from teamplay.engine.rules import SIDES, Rules
from teamplay.engine.world import World

CELLS = 12


class CellCounter:
    """A recorder: robot-steps of the robots opposing `viewer` in each cell, seen by `viewer`."""

    def __init__(self, viewer: str, rules: Rules):
        self.counts = [0] * CELLS
        self._cell = FUNCTIONS["cell"].call
        self._attack = 1.0 if viewer == SIDES[0] else -1.0
        first = rules.team_size if viewer == SIDES[0] else 0
        self._robots = range(first, first + rules.team_size)
        self._half = (rules.half_length, rules.half_width)

    def start(self, header: dict[str, Any], world: World) -> None:
        pass

    def frame(
        self,
        world: World,
        step: int,
        time: float,
        score: Sequence[int],
        events: list[Event],
        notes: list[Note | None],
    ) -> None:
        cell, attack, (hl, hw), counts = self._cell, self._attack, self._half, self.counts
        for i in self._robots:
            counts[int(cell(complex(world.x[i], world.y[i]), attack, hl, hw))] += 1

    def finish(self, result: MatchResult) -> None:
        pass

    def abort(self) -> None:
        pass


@dataclass(frozen=True)
class OpponentCells:
    """Probe: the opponents of the team playing from `viewer`'s end, counted per cell."""

    viewer: str

    def recorder(self, rules: Rules) -> CellCounter:
        return CellCounter(self.viewer, rules)

    def summary(self, recorder: CellCounter) -> tuple[int, ...]:
        return tuple(recorder.counts)


def cell_shares(counts: list[tuple[int, ...]]) -> list[float]:
    """Percent of robot-time in each cell, over several matches' counts."""
    totals = [sum(c[k] for c in counts) for k in range(CELLS)]
    whole = sum(totals) or 1
    return [100.0 * c / whole for c in totals]


def cell_grid(shares: list[float]) -> list[list[float]]:
    """Rows as the paper prints them (left wing on top, seen attacking), columns our end to
    theirs; `cell(point)` numbers rows from the right wing, so row 2 comes first."""
    return [[shares[4 * row + column] for column in range(4)] for row in (2, 1, 0)]
