"""Tuning a strategy's params on Optuna: `teamplay tune`.

The search space is the params of the team file that declare a `range` (all, or the named
ones). A trial sets them to the values the sampler proposes and plays `matches` matches against
every opponent from both ends, on the tuning seeds 1..matches (the same seeds in every trial),
through the tournament code; its score is the points a match (3 a win, 1 a draw) with the goal
difference a match as tie-break: the value the study maximises is

    points a match + atan(goal difference a match) / (pi * matches played)

whose second term is under half a point over the matches played, so it only orders trials of
equal points. A match is a pure function of its fixture, so a trial's value is a pure function
of its params.

The study lives in an SQLite file (Optuna's RDB storage): every finished trial is committed
when it ends, so Ctrl-C, SIGTERM or SIGKILL lose at most the trials in flight; the same command
continues the study; two processes on one file cooperate (each asks the storage for a trial
number, so no trial is played twice). The sampler is seeded per trial from (seed, trial
number), so the same seed gives the same study, resumed or not.
"""

from __future__ import annotations

import math
import os
import socket
import sqlite3
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

from teamplay.dsl.pipeline import Overrides
from teamplay.dsl.teams import canonical_spec, find_strategy, split_spec
from teamplay.engine.rules import Rules
from teamplay.util.errors import Place, TeamplayError
from teamplay.util.names import did_you_mean

from . import tournament as t
from .results import points

if TYPE_CHECKING:
    import optuna

SAMPLERS = ("tpe", "cmaes", "nsga2")
STUDY_NAME = "teamplay-tune"
MAX_MATCHES = 10_000  # tuning seeds are 1..matches; held-out seeds start above them
HELD_OUT_FIRST = MAX_MATCHES + 1
INSTALL = "pip install 'teamplay[tune]'"


def need_optuna() -> Any:
    """The optuna module, or one clear line saying how to install it."""
    try:
        import optuna
    except ImportError:
        raise TeamplayError(
            f"`teamplay tune` needs Optuna, which is not installed: {INSTALL}"
        ) from None
    optuna.logging.set_verbosity(optuna.logging.ERROR)  # (the command says what happens)
    return optuna


@dataclass(frozen=True)
class Space:
    """One param searched: its range, and the value the team file gives it."""

    name: str
    low: float
    high: float
    value: float
    unit: str | None = None
    doc: str = ""


def search_space(path: Path, names: Sequence[str]) -> list[Space]:
    """The params of a team file to search: those named (each must exist and have a range),
    or every param with a range; finite ranges only."""
    from teamplay.dsl.load import load_strategy

    strategy, _ = load_strategy(path)
    params = strategy.params
    for name in names:
        if name not in params:
            hint = did_you_mean(name, params) or f"its params: {', '.join(params) or 'none'}"
            raise TeamplayError(f"--params {name}: {path} has no param `{name}`; {hint}")
        if params[name].range is None:
            raise TeamplayError(
                f"param `{name}` has no `range`, so there is nothing to search: give it one "
                f"(`{name}: {{value: {params[name].value:g}, range: [low, high]}}`)",
                params[name].span.place,
            )
    chosen = list(dict.fromkeys(names)) or [n for n, p in params.items() if p.range is not None]
    if not chosen:
        raise TeamplayError(
            f"{path} has no param with a `range`: nothing to tune (a param is tunable as "
            "`name: {value: 1.0, range: [0, 5]}`)"
        )
    out = []
    for name in chosen:
        param = params[name]
        assert param.range is not None
        low, high = param.range
        if not (math.isfinite(low) and math.isfinite(high)) or low == high:
            raise TeamplayError(
                f"param `{name}`: range [{low:g}, {high:g}] cannot be searched: tuning needs "
                "finite bounds with low < high",
                param.span.place,
            )
        out.append(Space(name, low, high, param.value, param.unit, param.doc))
    return out


@dataclass(frozen=True)
class Setup:
    """Everything that decides a study's trials: what `--study FILE` holds and compares."""

    team: str  # the team file's path
    opponents: tuple[str, ...]  # canonical specs
    spaces: tuple[Space, ...]
    matches: int
    rules: Rules = field(default_factory=Rules)
    sampler: str = "tpe"
    seed: int = 0

    @property
    def seeds(self) -> range:
        """The tuning seeds: the same in every trial."""
        return range(1, self.matches + 1)

    def key(self) -> dict[str, Any]:
        """What a continued study must agree on (JSON)."""
        return {
            "team": str(Path(self.team).resolve()),
            "opponents": [canonical_key(o) for o in self.opponents],
            "params": {s.name: [s.low, s.high] for s in self.spaces},
            "matches": self.matches,
            "duration": self.rules.duration,
            "sampler": self.sampler,
            "seed": self.seed,
        }

    def fixtures(self, values: Overrides) -> list[tuple[t.Fixture, bool]]:
        """A trial's matches with the params set to `values`; each with True where the tuned
        team plays home (west)."""
        out: list[tuple[t.Fixture, bool]] = []
        for opponent in self.opponents:
            for home in (True, False):
                for seed in self.seeds:
                    pair = (self.team, opponent) if home else (opponent, self.team)
                    sets = (values, ()) if home else ((), values)
                    fixture = t.Fixture(
                        len(out), *pair, seed, self.rules, home_set=sets[0], away_set=sets[1]
                    )
                    out.append((fixture, home))
        return out


def canonical_key(spec: str) -> str:
    name, model = split_spec(spec)
    path = str(Path(name).resolve())
    return path if model is None else f"{path}={Path(model).resolve()}"


@dataclass(frozen=True)
class Score:
    """A team's matches, from its side: what a trial is worth."""

    played: int
    won: int
    drawn: int
    lost: int
    goals_for: int
    goals_against: int

    @property
    def points(self) -> float:
        """Points a match."""
        return (3 * self.won + self.drawn) / self.played if self.played else 0.0

    @property
    def goal_difference(self) -> float:
        """Goal difference a match."""
        return (self.goals_for - self.goals_against) / self.played if self.played else 0.0

    @property
    def value(self) -> float:
        """Points a match, the goal difference breaking ties (see the module doc)."""
        if not self.played:
            return 0.0
        return self.points + math.atan(self.goal_difference) / (math.pi * self.played)

    def attrs(self) -> dict[str, int]:
        return {
            "played": self.played,
            "won": self.won,
            "drawn": self.drawn,
            "lost": self.lost,
            "goals_for": self.goals_for,
            "goals_against": self.goals_against,
        }

    @staticmethod
    def of(pairs: Sequence[tuple[int, int]]) -> Score:
        """The score of (scored, conceded) pairs."""
        won = sum(1 for a, b in pairs if points(a, b) == 3)
        drawn = sum(1 for a, b in pairs if a == b)
        return Score(
            len(pairs),
            won,
            drawn,
            len(pairs) - won - drawn,
            sum(a for a, _ in pairs),
            sum(b for _, b in pairs),
        )


def score(results: Sequence[t.FixtureResult], homes: Sequence[bool]) -> Score:
    """The tuned team's score over a trial's results (`homes`: where it played home)."""
    return Score.of(
        [
            (r.home_goals, r.away_goals) if home else (r.away_goals, r.home_goals)
            for r, home in zip(results, homes)
        ]
    )


# -- the study file ---------------------------------------------------------------------------


def check_study_file(path: Path) -> None:
    """An existing study file must be an SQLite database (a readable one); else one line."""
    if not path.exists():
        if not path.parent.is_dir():
            raise TeamplayError("cannot write the study: no such folder", Place(str(path.parent)))
        return
    if path.is_dir():
        raise TeamplayError("the study file is a folder", Place(str(path)))
    try:
        with path.open("rb") as handle:
            head = handle.read(16)
    except OSError as exc:
        raise TeamplayError(
            f"cannot read the study file: {exc.strerror}", Place(str(path))
        ) from None
    if head and head != b"SQLite format 3\x00":
        raise TeamplayError(
            "not a study file (not an SQLite database): give another --study FILE",
            Place(str(path)),
        )
    if head:
        problem = _sqlite_problem(path)
        if problem:
            raise TeamplayError(f"the study file is unreadable: {problem}", Place(str(path)))


# the tables of Optuna's storage (a file another process is making holds some of them)
OPTUNA_TABLES = {
    "alembic_version",
    "version_info",
    "studies",
    "study_directions",
    "study_user_attributes",
    "study_system_attributes",
    "trials",
    "trial_params",
    "trial_values",
    "trial_intermediate_values",
    "trial_user_attributes",
    "trial_system_attributes",
    "trial_heartbeats",
}


def _sqlite_problem(path: Path) -> str | None:
    try:
        connection = sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=60)
        try:
            check = connection.execute("PRAGMA quick_check").fetchone()
            tables = {row[0] for row in connection.execute("SELECT name FROM sqlite_master")}
        finally:
            connection.close()
    except sqlite3.Error as exc:
        return str(exc)
    if check is None or check[0] != "ok":
        return f"the database is damaged ({check[0] if check else 'no answer'})"
    if tables and "studies" not in tables and not tables <= OPTUNA_TABLES:
        return "an SQLite database that holds no Optuna study"
    return None


def open_study(path: Path, setup: Setup) -> optuna.Study:
    """The study in `path` (made if new), checked to be the same study `setup` describes."""
    library = need_optuna()
    check_study_file(path)
    import sqlalchemy

    storage = None
    for attempt in range(10):  # (two processes making the tables at once: one waits)
        try:
            storage = library.storages.RDBStorage(
                f"sqlite:///{path}", engine_kwargs={"connect_args": {"timeout": 60}}
            )
            study = library.create_study(
                study_name=STUDY_NAME,
                storage=storage,
                direction="maximize",
                load_if_exists=True,
                sampler=per_trial_sampler(setup.sampler, setup.seed),
            )
            break
        except (sqlalchemy.exc.OperationalError, sqlalchemy.exc.IntegrityError) as exc:
            # (another process making the same tables: its rows or its lock are met here)
            if storage is not None:
                storage.engine.dispose()
            if attempt == 9:
                raise TeamplayError(
                    f"the study file is unreadable: {exc.orig}", Place(str(path))
                ) from None
            time.sleep(0.2 * (attempt + 1))
        except (sqlalchemy.exc.SQLAlchemyError, RuntimeError, ValueError) as exc:
            raise TeamplayError(f"the study file is unreadable: {exc}", Place(str(path))) from None
    _same_study(study, setup, path)
    return cast("optuna.Study", study)


def close_study(study: optuna.Study) -> None:
    """Let go of the study file's connections (a long-lived process opens many studies)."""
    storage = getattr(study._storage, "_backend", study._storage)
    engine = getattr(storage, "engine", None)
    if engine is not None:
        engine.dispose()


def _same_study(study: optuna.Study, setup: Setup, path: Path) -> None:
    key = setup.key()
    held = study.user_attrs.get("setup")
    if held is None:
        study.set_user_attr("setup", key)
        return
    differs = [name for name in key if held.get(name) != key[name]]
    if differs:
        raise TeamplayError(
            f"holds a study with other {', '.join(differs)} than asked "
            f"(it was {', '.join(f'{n} {held.get(n)}' for n in differs)}): give the same "
            "options to continue it, or another --study FILE",
            Place(str(path)),
        )


def _sampler(name: str, seed: int) -> Any:
    optuna = need_optuna()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # (Optuna's "experimental" notes)
        if name == "cmaes":
            return optuna.samplers.CmaEsSampler(seed=seed, warn_independent_sampling=False)
        if name == "nsga2":
            return optuna.samplers.NSGAIISampler(seed=seed)
        return optuna.samplers.TPESampler(seed=seed, constant_liar=True)


def trial_seed(seed: int, number: int) -> int:
    """The sampler's seed for trial `number` of a study with `seed`."""
    import numpy as np

    return int(np.random.SeedSequence([seed, number]).generate_state(1, np.uint32)[0])


def per_trial_sampler(name: str, seed: int) -> Any:
    """A sampler made afresh for each trial, seeded from (seed, trial number): what trial n
    proposes depends only on the seed, n and the finished trials before it, not on how many
    processes ran them or whether the study was stopped and continued. (Optuna's samplers
    keep what they learn in the storage, so a fresh one loses nothing.)"""
    need_optuna()
    from optuna.samplers import BaseSampler

    class PerTrial(BaseSampler):
        def __init__(self) -> None:
            self.inner = _sampler(name, seed)

        def before_trial(self, study: Any, trial: Any) -> None:
            self.inner = _sampler(name, trial_seed(seed, trial.number))
            self.inner.before_trial(study, trial)

        def infer_relative_search_space(self, study: Any, trial: Any) -> Any:
            return self.inner.infer_relative_search_space(study, trial)

        def sample_relative(self, study: Any, trial: Any, space: Any) -> Any:
            return self.inner.sample_relative(study, trial, space)

        def sample_independent(self, study: Any, trial: Any, param: str, dist: Any) -> Any:
            return self.inner.sample_independent(study, trial, param, dist)

        def after_trial(self, study: Any, trial: Any, state: Any, values: Any) -> None:
            self.inner.after_trial(study, trial, state, values)

    return PerTrial()


# -- running trials ---------------------------------------------------------------------------

HOST = socket.gethostname()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def fail_dead_trials(study: optuna.Study) -> int:
    """Mark FAIL the running trials whose process (on this machine) is gone: a run killed
    (SIGKILL, a power cut) leaves its trial in flight. Returns how many."""
    optuna = need_optuna()
    running = optuna.trial.TrialState.RUNNING
    failed = 0
    for trial in study.get_trials(deepcopy=False, states=(running,)):
        owner = trial.system_attrs.get("teamplay:owner")
        if not owner or owner[0] != HOST or _alive(int(owner[1])):
            continue
        try:
            study._storage.set_trial_state_values(trial._trial_id, optuna.trial.TrialState.FAIL)
            failed += 1
        except (RuntimeError, optuna.exceptions.UpdateFinishedTrialError):
            pass  # (another process got there first)
    return failed


@dataclass
class Tally:
    """The study's trials by state, as this process last saw them (running: those a `tune`
    process runs)."""

    complete: int = 0
    running: int = 0
    failed: int = 0


def tally(study: optuna.Study) -> Tally:
    optuna = need_optuna()
    state = optuna.trial.TrialState
    found = Tally()
    for trial in study.get_trials(deepcopy=False):
        if trial.state == state.COMPLETE:
            found.complete += 1
        elif trial.state == state.RUNNING and trial.system_attrs.get("teamplay:owner"):
            found.running += 1  # (one no `tune` made is not waited for)
        elif trial.state == state.FAIL:
            found.failed += 1
    return found


def best_trial(study: optuna.Study) -> Any:
    """The best finished trial (the lowest number among equals), or None."""
    optuna = need_optuna()
    done = study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
    if not done:
        return None
    return max(done, key=lambda trial: (trial.value, -trial.number))


class Tuner:
    """Runs trials of one study until it holds `trials` finished ones (counting those of any
    other process on the same file); see the module doc."""

    def __init__(self, study: optuna.Study, setup: Setup, workers: int):
        self.study = study
        self.setup = setup
        self.workers = workers
        self.new = 0  # trials this process finished

    def run(
        self,
        trials: int,
        started: Callable[[int], None] | None = None,
        played: Callable[[t.FixtureResult], None] | None = None,
        finished: Callable[[Any], None] | None = None,
    ) -> None:
        """Play trials until `trials` are finished; `started(number)`, `played(match)` and
        `finished(frozen trial)` report progress. An interrupt fails the trial in flight
        (every finished one is kept) and is raised again."""
        while True:
            fail_dead_trials(self.study)
            seen = tally(self.study)
            if seen.complete >= trials:
                return
            if seen.complete + seen.running >= trials:  # the others' trials in flight
                time.sleep(0.5)
                continue
            trial = self._ask()
            if started is not None:
                started(trial.number)
            frozen = self._play(trial, played)
            self.new += 1
            if finished is not None:
                finished(frozen)

    def _ask(self) -> Any:
        """`study.ask()`, the trial made with its owner (this process) in one transaction:
        a process killed at any moment leaves no running trial that names no owner."""
        optuna = need_optuna()
        from datetime import datetime

        template = optuna.trial.FrozenTrial(
            number=0,
            state=optuna.trial.TrialState.RUNNING,
            value=None,
            datetime_start=datetime.now(),
            datetime_complete=None,
            params={},
            distributions={},
            user_attrs={"seeds": [1, self.setup.matches]},
            system_attrs={"teamplay:owner": [HOST, os.getpid()]},
            intermediate_values={},
            trial_id=0,
        )
        trial_id = self.study._storage.create_new_trial(self.study._study_id, template)
        self.study._thread_local.cached_all_trials = None  # (as ask does: the latest trials)
        return optuna.Trial(self.study, trial_id)

    def _play(self, trial: Any, played: Callable[[t.FixtureResult], None] | None) -> Any:
        optuna = need_optuna()
        from teamplay.util.files import interrupts_deferred

        values = tuple(
            (s.name, trial.suggest_float(s.name, s.low, s.high)) for s in self.setup.spaces
        )
        try:
            fixtures = self.setup.fixtures(values)
            t.compiled(self.setup.team, values)  # (here, so that forked workers have it)
            results = t.run([f for f, _ in fixtures], t.LocalPool(self.workers), played)
            got = score(results, [home for _, home in fixtures])
        except BaseException:
            with interrupts_deferred():
                self.study.tell(trial, state=optuna.trial.TrialState.FAIL)
            raise
        with interrupts_deferred():
            for name, value in got.attrs().items():
                trial.set_user_attr(name, value)
            return self.study.tell(trial, got.value)


@contextmanager
def quiet_optuna() -> Iterator[None]:
    """Optuna's experimental and deprecation notes are not the user's to act on."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        yield


def team_path(spec: str) -> Path:
    """The team file to tune: a path or a shipped name, without a model."""
    if split_spec(spec)[1] is not None:
        raise TeamplayError(
            f"tune takes a team file alone, not {spec!r}: its params are tuned, not a model"
        )
    return find_strategy(spec)


def opponent_specs(specs: Sequence[str]) -> tuple[str, ...]:
    return tuple(canonical_spec(spec) for spec in specs)
