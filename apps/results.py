"""Results over many matches: the one won-drawn-lost tally, standings and cross tables, files."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from teamplay.util.files import write_text_atomically


def points(scored: int, conceded: int) -> int:
    """Points for one match: 3 a win, 1 a draw, 0 a loss."""
    return 3 if scored > conceded else 1 if scored == conceded else 0


@dataclass
class Record:
    """Won, drawn and lost matches and goals, for one team (or one team against another)."""

    team: str = ""
    played: int = 0
    won: int = 0
    drawn: int = 0
    lost: int = 0
    goals_for: int = 0
    goals_against: int = 0

    @property
    def points(self) -> int:
        return 3 * self.won + self.drawn

    def add(self, scored: int, conceded: int) -> Record:
        self.played += 1
        self.goals_for += scored
        self.goals_against += conceded
        if scored > conceded:
            self.won += 1
        elif scored == conceded:
            self.drawn += 1
        else:
            self.lost += 1
        return self

    def as_dict(self) -> dict[str, Any]:
        return {
            "team": self.team,
            "played": self.played,
            "won": self.won,
            "drawn": self.drawn,
            "lost": self.lost,
            "goals_for": self.goals_for,
            "goals_against": self.goals_against,
            "points": self.points,
        }


def tally(scores: Iterable[tuple[int, int]], team: str = "") -> Record:
    """The record of (scored, conceded) pairs."""
    record = Record(team)
    for scored, conceded in scores:
        record.add(scored, conceded)
    return record


class Scored(Protocol):
    """What results need of a played match (tournament results carry these fields)."""

    @property
    def home_team(self) -> str: ...

    @property
    def away_team(self) -> str: ...

    @property
    def home_goals(self) -> int: ...

    @property
    def away_goals(self) -> int: ...


def standings(results: Iterable[Scored]) -> list[Record]:
    """Every team's record, best first: points, then goal difference, then goals scored."""
    table: dict[str, Record] = {}
    for r in results:
        table.setdefault(r.home_team, Record(r.home_team)).add(r.home_goals, r.away_goals)
        table.setdefault(r.away_team, Record(r.away_team)).add(r.away_goals, r.home_goals)
    return sorted(
        table.values(),
        key=lambda s: (-s.points, -(s.goals_for - s.goals_against), -s.goals_for, s.team),
    )


def cross_table(results: Sequence[Scored], names: Sequence[str]) -> list[list[str]]:
    """Rows and columns are teams; a cell is the row team's won-drawn-lost and goals against
    the column team, over all seeds and both sides."""
    cells: dict[tuple[str, str], Record] = {}
    for r in results:
        cells.setdefault((r.home_team, r.away_team), Record(r.home_team)).add(
            r.home_goals, r.away_goals
        )
        cells.setdefault((r.away_team, r.home_team), Record(r.away_team)).add(
            r.away_goals, r.home_goals
        )
    rows = [["", *names]]
    for a in names:
        row = [a]
        for b in names:
            s = cells.get((a, b))
            row.append(
                "—" if s is None else f"{s.won}-{s.drawn}-{s.lost} {s.goals_for}:{s.goals_against}"
            )
        rows.append(row)
    return rows


def format_table(rows: Sequence[Sequence[Any]]) -> str:
    """A plain-text table: the first row is the header, the first column left-aligned."""
    widths = [max(len(str(row[i])) for row in rows) for i in range(len(rows[0]))]
    lines = []
    for n, row in enumerate(rows):
        cells = [
            str(c).ljust(w) if i == 0 else str(c).rjust(w)
            for i, (c, w) in enumerate(zip(row, widths))
        ]
        lines.append("  ".join(cells).rstrip())
        if n == 0:
            lines.append("  ".join("-" * w for w in widths))
    return "\n".join(lines)


def markdown_table(rows: Sequence[Sequence[object]]) -> str:
    head, *body = rows
    lines = ["| " + " | ".join(map(str, head)) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(map(str, row)) + " |" for row in body]
    return "\n".join(lines)


def standings_rows(table: Sequence[Record]) -> list[list[Any]]:
    rows: list[list[Any]] = [["team", "P", "W", "D", "L", "GF", "GA", "Pts"]]
    for s in table:
        rows.append(
            [s.team, s.played, s.won, s.drawn, s.lost, s.goals_for, s.goals_against, s.points]
        )
    return rows


def csv_text(rows: Iterable[Sequence[Any]]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerows(rows)
    return buffer.getvalue()


def write_standings(folder: Path, table: Sequence[Record]) -> None:
    """standings.csv and standings.json in `folder`."""
    write_text_atomically(folder / "standings.csv", csv_text(standings_rows(table)))
    write_text_atomically(
        folder / "standings.json", json.dumps([s.as_dict() for s in table], indent=1)
    )
