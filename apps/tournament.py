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

import dataclasses
import hashlib
import itertools
import json
import shutil
from collections.abc import Callable, Iterator, Sequence
from contextlib import suppress
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Protocol

from teamplay.dsl.compiled import CompiledTeam
from teamplay.dsl.pipeline import Overrides
from teamplay.dsl.teams import find_strategy, resolve_team, split_spec
from teamplay.engine.match import Match, Recorder
from teamplay.engine.rules import Fault, Rules
from teamplay.util.errors import Place, TeamplayError
from teamplay.util.files import cannot_write, write_text_atomically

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
def compiled(spec: str, overrides: Overrides = ()) -> CompiledTeam:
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
    """Plays in `workers` processes on this machine; results come as matches end, in any
    order (`run` puts them in fixture order)."""

    def __init__(self, workers: int):
        self.workers = workers

    def map(self, fixtures: Sequence[Fixture]) -> Iterator[FixtureResult]:
        if self.workers <= 1 or len(fixtures) <= 1:
            yield from Serial().map(fixtures)
            return
        with worker_pool(self.workers) as pool:  # (as they finish: each is kept at once)
            yield from pool.imap_unordered(play_fixture, fixtures, chunksize=1)


def fixtures(
    teams: Sequence[str],
    seeds: int,
    both_sides: bool,
    rules: Rules,
    sets: dict[str, Overrides] | None = None,
    faults: tuple[Fault, ...] = (),
) -> list[Fixture]:
    """Every pairing of different teams (home first as listed; and reversed with both_sides);
    `sets` gives a team's params set to other values; `faults` (a match file's) are injected
    into every match."""
    pairs = list(itertools.combinations(teams, 2))
    if both_sides:
        pairs += [(b, a) for a, b in pairs]
    sets = sets or {}
    out: list[Fixture] = []
    for home, away in pairs:
        for seed in range(1, seeds + 1):
            given = (sets.get(home, ()), sets.get(away, ()))
            out.append(
                Fixture(
                    len(out),
                    home,
                    away,
                    seed,
                    rules,
                    faults,
                    home_set=given[0],
                    away_set=given[1],
                )
            )
    return out


def _slug(name: str) -> str:
    """A team's name in a file name: letters, digits, - and _; at most 80 bytes, so that any
    two names and a seed make a file name every file system takes."""
    slug = "".join(c if c.isalnum() or c in "-_" else "-" for c in name)
    while len(slug.encode()) > 80:
        slug = slug[:-1]
    return slug


def match_file(played: FixtureResult) -> str:
    """`matches/0003-home-v-away-seed2.json`: a match's file in a results folder."""
    f = played.fixture
    teams = f"{_slug(played.home_team)}-v-{_slug(played.away_team)}"
    return f"matches/{f.index:04d}-{teams}-seed{f.seed}.json"


def write_results(
    folder: Path,
    results: Sequence[FixtureResult],
    table: Sequence[Record],
    matches: bool = True,
) -> None:
    """matches.csv and standings.csv/json, and (unless a `Journal` wrote them as they were
    played: `matches=False`) one JSON file per match under matches/."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "matches").mkdir(exist_ok=True)
    rows: list[list[Any]] = [["match", "home", "away", "seed", "home_goals", "away_goals", "steps"]]
    for r in results:
        f = r.fixture
        rows.append(
            [f.index, r.home_team, r.away_team, f.seed, r.home_goals, r.away_goals, r.steps]
        )
        if matches:
            write_text_atomically(folder / match_file(r), json.dumps(r.result, indent=1))
    write_text_atomically(folder / "matches.csv", csv_text(rows))
    write_standings(folder, table)


def fixture_key(fixture: Fixture) -> Any:
    """Everything that decides a fixture's result, as JSON (what a resumed run compares)."""
    key = {
        "index": fixture.index,
        "home": fixture.home,
        "away": fixture.away,
        "seed": fixture.seed,
        "rules": fixture.rules.as_dict(),
        "faults": [dataclasses.asdict(f) for f in fixture.faults],
        "probe": repr(fixture.probe),
        "home_set": fixture.home_set,
        "away_set": fixture.away_set,
        "files": [_digest(spec) for spec in (fixture.home, fixture.away)],
    }
    return json.loads(json.dumps(key))


def _digest(spec: str) -> list[str]:
    """What decides how a spec plays besides the fixture: every file its strategy reads (the
    files it extends too), the model it plays, and the code that plays it, so that an edited
    base file, a model trained further or another version of teamplay plays the match again."""
    name, model = split_spec(spec)
    files = [_file_digest(path) for path in _strategy_files(find_strategy(name))]
    return [*files, _file_digest(Path(model)) if model else "", _code_digest()]


_FILES: dict[str, tuple[tuple[str, tuple[int, int] | None], ...]] = {}


def _stat(path: str) -> tuple[int, int] | None:
    try:
        stat = Path(path).stat()
    except OSError:
        return None
    return stat.st_mtime_ns, stat.st_size


def _strategy_files(path: Path) -> list[str]:
    """The files a strategy reads, bases first; known again without loading while none of them
    has changed (a changed `extends` changes a file)."""
    known = _FILES.get(str(path))
    if known is None or any(_stat(f) != stat for f, stat in known):
        from teamplay.dsl.load import load_strategy

        strategy, _ = load_strategy(path)
        files = strategy.files or (str(path),)
        known = _FILES[str(path)] = tuple((f, _stat(f)) for f in files)
    return [f for f, _ in known]


def _file_digest(path: str | Path) -> str:
    stat = _stat(str(path))
    return "" if stat is None else _digest_of(str(path), *stat)


@lru_cache(maxsize=256)
def _digest_of(path: str, mtime: int, size: int) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@lru_cache(maxsize=1)
def _code_digest() -> str:
    """The engine's, the language's and the learners' code (and the version installed)."""
    from importlib import metadata

    root = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    with suppress(metadata.PackageNotFoundError):  # (run from a source tree)
        digest.update(metadata.version("teamplay").encode())
    for layer in ("util", "engine", "learn", "dsl"):
        for source in sorted((root / layer).rglob("*")):
            if source.suffix in (".py", ".c", ".lark"):
                digest.update(str(source.relative_to(root)).encode())
                digest.update(source.read_bytes())
    return digest.hexdigest()


class Journal:
    """A results folder as the checkpoint of the matches played into it: each finished match is
    written to `matches/` the moment it comes in, then a note of what was asked of it (and its
    probe's summary) to `.teamplay-progress/`. A resumed run takes every match whose note
    matches its fixture and plays only the others; since a match is a pure function of its
    fixture, the folder ends with the same bytes as an uninterrupted run's. `again` says how
    to continue."""

    def __init__(self, folder: Path, again: str):
        self.folder = folder
        self.again = again
        self.done: dict[int, FixtureResult] = {}
        self.notes = folder / ".teamplay-progress"

    def start(self) -> None:
        """A fresh run: what an earlier run left here is no longer taken."""
        shutil.rmtree(self.notes, ignore_errors=True)
        self.notes.mkdir(parents=True, exist_ok=True)
        (self.folder / "matches").mkdir(exist_ok=True)

    def resume(self, fixture_list: Sequence[Fixture], required: bool = False) -> int:
        """Take the finished matches of these fixtures; returns how many there were."""
        if required and not self.notes.is_dir():
            raise TeamplayError(
                "nothing to resume: no tournament was played here yet (drop --resume to start)",
                Place(str(self.folder)),
            )
        for fixture in fixture_list:
            played = self._read(fixture)
            if played is not None:
                self.done[fixture.index] = played
        self.notes.mkdir(parents=True, exist_ok=True)
        (self.folder / "matches").mkdir(exist_ok=True)
        return len(self.done)

    def _read(self, fixture: Fixture) -> FixtureResult | None:
        try:
            note = json.loads((self.notes / f"{fixture.index:04d}.json").read_text())
            if note["fixture"] != fixture_key(fixture):
                return None
            result = json.loads((self.folder / note["file"]).read_text())
            probed = note["probed"]
            return FixtureResult(
                fixture,
                result["home"]["team"],
                result["away"]["team"],
                result["home"]["goals"],
                result["away"]["goals"],
                result["steps"],
                result,
                tuple(probed) if isinstance(probed, list) else probed,
            )
        except (OSError, ValueError, KeyError, TypeError):  # not played, or cut short: again
            return None

    def record(self, played: FixtureResult) -> None:
        """Keep a finished match; a failure to write is one clear line saying what is kept."""
        name = match_file(played)
        note = {"fixture": fixture_key(played.fixture), "file": name, "probed": played.probed}
        try:
            write_text_atomically(self.folder / name, json.dumps(played.result, indent=1))
            index = played.fixture.index
            write_text_atomically(self.notes / f"{index:04d}.json", json.dumps(note))
        except OSError as exc:
            kept = f"{len(self.done)} finished matches are kept in {self.folder} ({self.again})"
            raise cannot_write(self.folder / name, "a match's result", exc, kept) from None
        self.done[played.fixture.index] = played


def run(
    fixture_list: Sequence[Fixture],
    backend: Backend,
    progress: Callable[[FixtureResult], object] | None = None,
    journal: Journal | None = None,
) -> list[FixtureResult]:
    """Every fixture's result, in fixture order; with a `journal`, the matches it already holds
    are taken from it and each new one is kept in it as it comes in."""
    results = dict(journal.done) if journal is not None else {}
    todo = [f for f in fixture_list if f.index not in results]
    for played in backend.map(todo):
        if journal is not None:
            journal.record(played)
        results[played.fixture.index] = played
        if progress is not None:
            progress(played)
    return [results[f.index] for f in fixture_list]
