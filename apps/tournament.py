"""Tournaments: every pairing over seeds 1..N, played in parallel, with standings 3-1-0.

A match is a pure function of its `Fixture` (two strategy files, the rules, the seed), so the
results are identical whatever the number of workers or the order they finish in. The backend
interface is one method, `map(fixtures) -> results in fixture order`; `LocalPool` uses
processes on this machine, and a cluster backend only has to do the same.

A fixture may carry a `probe`: something that watches the match as it is played (a recorder)
and summarises it, such as where the robots stood (`apps/cells.py`); its summary comes back
with the result.
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Protocol

from teamplay.dsl.pipeline import Overrides
from teamplay.dsl.teams import resolve_team
from teamplay.engine.match import Match, Recorder
from teamplay.engine.rules import Fault, Rules
from teamplay.util.files import write_text_atomically

from .pool import worker_pool
from .results import Record, csv_text, write_standings


class Probe(Protocol):
    """Watches one match: a recorder for it, and what it saw (picklable, like the fixture)."""

    def recorder(self, rules: Rules) -> Recorder: ...

    def summary(self, recorder: Any) -> Any:
        """What the recorder this probe made saw."""
        ...


@dataclass(frozen=True)
class Fixture:
    """One match to play: everything that decides its result."""

    index: int
    home: str  # strategy file path, or PATH=MODEL.npz for a learning team
    away: str
    seed: int
    rules: Rules = field(default_factory=Rules)
    faults: tuple[Fault, ...] = ()
    probe: Probe | None = None
    home_set: Overrides = ()  # params the home team plays with set to other values (`--set`)
    away_set: Overrides = ()


@dataclass(frozen=True)
class FixtureResult:
    """A played fixture: the teams' names, the score, the whole result, the probe's summary."""

    fixture: Fixture
    home_team: str
    away_team: str
    home_goals: int
    away_goals: int
    steps: int
    result: dict[str, Any]
    probed: Any = None


@lru_cache(maxsize=32)
def compiled(spec: str, overrides: Overrides = ()):
    """A strategy file (`PATH` or `PATH=MODEL.npz`, some params set to other values) compiled
    once per process (forked workers inherit the parent's)."""
    return resolve_team(spec, overrides)


def play_fixture(fixture: Fixture) -> FixtureResult:
    """Play one fixture (in whatever process runs it)."""
    home, away = compiled(fixture.home, fixture.home_set), compiled(fixture.away, fixture.away_set)
    recorder = None if fixture.probe is None else fixture.probe.recorder(fixture.rules)
    result = Match(
        home,
        away,
        rules=fixture.rules,
        seed=fixture.seed,
        faults=fixture.faults,
        recorder=recorder,
    ).run()
    return FixtureResult(
        fixture,
        result.home,
        result.away,
        result.home_goals,
        result.away_goals,
        result.steps,
        result.as_dict(),
        None if fixture.probe is None or recorder is None else fixture.probe.summary(recorder),
    )


class Backend(Protocol):
    def map(self, fixtures: Sequence[Fixture]) -> Iterator[FixtureResult]:
        """Play every fixture; yield the results in fixture order."""
        ...


class Serial:
    """Plays in this process, one after the other."""

    def map(self, fixtures: Sequence[Fixture]) -> Iterator[FixtureResult]:
        for fixture in fixtures:
            yield play_fixture(fixture)


class LocalPool:
    """Plays in `workers` processes on this machine."""

    def __init__(self, workers: int):
        self.workers = workers

    def map(self, fixtures: Sequence[Fixture]) -> Iterator[FixtureResult]:
        if self.workers <= 1 or len(fixtures) <= 1:
            yield from Serial().map(fixtures)
            return
        with worker_pool(self.workers) as pool:
            yield from pool.imap(play_fixture, fixtures, chunksize=1)


def fixtures(
    teams: Sequence[str],
    seeds: int,
    both_sides: bool,
    rules: Rules,
    sets: dict[str, Overrides] | None = None,
) -> list[Fixture]:
    """Every pairing of different teams (home first as listed; and reversed with both_sides);
    `sets` gives a team's params set to other values."""
    pairs = list(itertools.combinations(teams, 2))
    if both_sides:
        pairs += [(b, a) for a, b in pairs]
    sets = sets or {}
    out: list[Fixture] = []
    for home, away in pairs:
        for seed in range(1, seeds + 1):
            given = (sets.get(home, ()), sets.get(away, ()))
            out.append(
                Fixture(len(out), home, away, seed, rules, home_set=given[0], away_set=given[1])
            )
    return out


def _slug(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "-" for c in name)


def write_results(folder: Path, results: Sequence[FixtureResult], table: Sequence[Record]) -> None:
    """matches.csv and standings.csv/json, and one JSON file per match under matches/."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "matches").mkdir(exist_ok=True)
    rows: list[list[Any]] = [["match", "home", "away", "seed", "home_goals", "away_goals", "steps"]]
    for r in results:
        f = r.fixture
        rows.append(
            [f.index, r.home_team, r.away_team, f.seed, r.home_goals, r.away_goals, r.steps]
        )
        teams = f"{_slug(r.home_team)}-v-{_slug(r.away_team)}"
        name = f"{f.index:04d}-{teams}-seed{f.seed}"
        write_text_atomically(folder / "matches" / f"{name}.json", json.dumps(r.result, indent=1))
    write_text_atomically(folder / "matches.csv", csv_text(rows))
    write_standings(folder, table)


def run(
    fixture_list: Sequence[Fixture],
    backend: Backend,
    progress: Callable[[FixtureResult], None] | None = None,
) -> list[FixtureResult]:
    results = []
    for played in backend.map(fixture_list):
        results.append(played)
        if progress is not None:
            progress(played)
    return results
