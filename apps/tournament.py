"""Tournaments: every pairing over seeds 1..N, played in parallel, with standings 3-1-0.

A match is a pure function of its `Fixture` (two strategy files, the rules, the seed), so the
results are identical whatever the number of workers or the order they finish in. The backend
interface is one method, `map(fixtures) -> results in fixture order`; `LocalPool` uses
processes on this machine, and a cluster backend only has to do the same.
"""

from __future__ import annotations

import csv
import io
import itertools
import json
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Protocol

from teamplay.engine.match import Match
from teamplay.engine.rules import Fault, Rules
from teamplay.util.files import write_text_atomically


@dataclass(frozen=True)
class Fixture:
    """One match to play: everything that decides its result."""

    index: int
    home: str  # strategy file path, or PATH=MODEL.npz for a learning team
    away: str
    seed: int
    rules: Rules = field(default_factory=Rules)
    faults: tuple[Fault, ...] = ()
    watch: str | None = None  # "west"/"east": count that team's opponents in its 12 cells


class CellCounter:
    """A recorder that counts, every step, the robots of one team in each of the 12 cells
    (`cell(point)` of the language) as the other team sees the field."""

    def __init__(self, watch: str, rules: Rules):
        from teamplay.dsl.vocabulary import RUNTIME

        self.watch = watch  # the side from whose view cells are numbered; its opponents count
        self.counts = [0] * 12
        self._cell = RUNTIME["cell"]
        self._attack = 1.0 if watch == "west" else -1.0
        first = rules.team_size if watch == "west" else 0
        self._robots = range(first, first + rules.team_size)
        self._half = (rules.half_length, rules.half_width)

    def start(self, header) -> None:
        pass

    def frame(self, world, step, time, score, events) -> None:
        cell, attack, (hl, hw), counts = self._cell, self._attack, self._half, self.counts
        for i in self._robots:
            counts[int(cell(complex(world.x[i], world.y[i]), attack, hl, hw))] += 1

    def finish(self, result) -> None:
        pass

    def abort(self) -> None:
        pass


@dataclass(frozen=True)
class Played:
    fixture: Fixture
    home_team: str
    away_team: str
    home_goals: int
    away_goals: int
    steps: int
    result: dict[str, Any]
    cells: tuple[int, ...] | None = None  # with `Fixture.watch`: robot-steps in each cell


@lru_cache(maxsize=32)
def compiled(spec: str):
    """A strategy file (`PATH` or `PATH=MODEL.npz`) compiled once per process (forked workers
    inherit the parent's)."""
    from teamplay.dsl.teams import resolve_team

    return resolve_team(spec)


def play_fixture(fixture: Fixture) -> Played:
    """Play one fixture (in whatever process runs it)."""
    home, away = compiled(fixture.home), compiled(fixture.away)
    counter = CellCounter(fixture.watch, fixture.rules) if fixture.watch else None
    result = Match(
        home,
        away,
        rules=fixture.rules,
        seed=fixture.seed,
        faults=fixture.faults,
        recorder=counter,
    ).run()
    return Played(
        fixture,
        result.home,
        result.away,
        result.home_goals,
        result.away_goals,
        result.steps,
        result.as_dict(),
        None if counter is None else tuple(counter.counts),
    )


class Backend(Protocol):
    def map(self, fixtures: Sequence[Fixture]) -> Iterator[Played]:
        """Play every fixture; yield the results in fixture order."""
        ...


class Serial:
    """Plays in this process, one after the other."""

    def map(self, fixtures: Sequence[Fixture]) -> Iterator[Played]:
        for fixture in fixtures:
            yield play_fixture(fixture)


def ignore_interrupts() -> None:
    """In a worker: Ctrl-C is the parent's to handle, so it can cancel cleanly."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


class LocalPool:
    """Plays in `workers` processes on this machine."""

    def __init__(self, workers: int):
        self.workers = workers

    def map(self, fixtures: Sequence[Fixture]) -> Iterator[Played]:
        if self.workers <= 1 or len(fixtures) <= 1:
            yield from Serial().map(fixtures)
            return
        import multiprocessing

        pool = multiprocessing.Pool(self.workers, initializer=ignore_interrupts)
        try:
            yield from pool.imap(play_fixture, fixtures, chunksize=1)
        except BaseException:
            pool.terminate()  # Ctrl-C or a failure: stop the workers now, matches and all
            raise
        else:
            pool.close()
        finally:
            pool.join()


def fixtures(teams: Sequence[str], seeds: int, both_sides: bool, rules: Rules) -> list[Fixture]:
    """Every pairing of different teams (home first as listed; and reversed with both_sides)."""
    pairs = list(itertools.combinations(teams, 2))
    if both_sides:
        pairs += [(b, a) for a, b in pairs]
    out = []
    for home, away in pairs:
        for seed in range(1, seeds + 1):
            out.append(Fixture(len(out), home, away, seed, rules))
    return out


@dataclass
class Standing:
    team: str
    played: int = 0
    won: int = 0
    drawn: int = 0
    lost: int = 0
    goals_for: int = 0
    goals_against: int = 0

    @property
    def points(self) -> int:
        return 3 * self.won + self.drawn

    def add(self, scored: int, conceded: int) -> None:
        self.played += 1
        self.goals_for += scored
        self.goals_against += conceded
        if scored > conceded:
            self.won += 1
        elif scored == conceded:
            self.drawn += 1
        else:
            self.lost += 1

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


def standings(results: Iterable[Played]) -> list[Standing]:
    table: dict[str, Standing] = {}
    for r in results:
        table.setdefault(r.home_team, Standing(r.home_team)).add(r.home_goals, r.away_goals)
        table.setdefault(r.away_team, Standing(r.away_team)).add(r.away_goals, r.home_goals)
    return sorted(
        table.values(),
        key=lambda s: (-s.points, -(s.goals_for - s.goals_against), -s.goals_for, s.team),
    )


def cross_table(results: Sequence[Played], names: Sequence[str]) -> list[list[str]]:
    """Rows and columns are teams; a cell is the row team's won-drawn-lost and goals against
    the column team, over all seeds and both sides."""
    cells: dict[tuple[str, str], Standing] = {}
    for r in results:
        cells.setdefault((r.home_team, r.away_team), Standing(r.home_team)).add(
            r.home_goals, r.away_goals
        )
        cells.setdefault((r.away_team, r.home_team), Standing(r.away_team)).add(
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


def standings_rows(table: Sequence[Standing]) -> list[list[Any]]:
    rows: list[list[Any]] = [["team", "P", "W", "D", "L", "GF", "GA", "Pts"]]
    for s in table:
        rows.append(
            [s.team, s.played, s.won, s.drawn, s.lost, s.goals_for, s.goals_against, s.points]
        )
    return rows


def _slug(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "-" for c in name)


def write_results(folder: Path, results: Sequence[Played], table: Sequence[Standing]) -> None:
    """matches.csv and standings.csv/json, and one JSON file per match under matches/."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "matches").mkdir(exist_ok=True)
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(["match", "home", "away", "seed", "home_goals", "away_goals", "steps"])
    for r in results:
        writer.writerow(
            [
                r.fixture.index,
                r.home_team,
                r.away_team,
                r.fixture.seed,
                r.home_goals,
                r.away_goals,
                r.steps,
            ]
        )
        teams = f"{_slug(r.home_team)}-v-{_slug(r.away_team)}"
        name = f"{r.fixture.index:04d}-{teams}-seed{r.fixture.seed}"
        write_text_atomically(folder / "matches" / f"{name}.json", json.dumps(r.result, indent=1))
    write_text_atomically(folder / "matches.csv", buffer.getvalue())
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    for row in standings_rows(table):
        writer.writerow(row)
    write_text_atomically(folder / "standings.csv", buffer.getvalue())
    write_text_atomically(
        folder / "standings.json", json.dumps([s.as_dict() for s in table], indent=1)
    )


def run(
    fixture_list: Sequence[Fixture],
    backend: Backend,
    progress: Callable[[Played], None] | None = None,
) -> list[Played]:
    results = []
    for played in backend.map(fixture_list):
        results.append(played)
        if progress is not None:
            progress(played)
    return results
