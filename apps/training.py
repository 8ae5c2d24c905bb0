"""Training a team with a `learn` step: `teamplay train`.

Match i of a run is against opponent i mod n (the `--against` list in turn); the learning team
plays west in the first round of opponents, east in the next, and so on, and match i has its
own seed drawn from (seed, i). The robots share one learner (weights and index table) across
all matches, each robot with its own traces.

The model file is the checkpoint: every `checkpoint_every` matches (by default a tenth of the
run, at most 10 matches, and at least once a minute) it is rewritten atomically with the
weights and a training record (the options, and each match's opponent, side and score).
Ctrl-C, SIGTERM (or any failure) undoes the match in progress and writes what the finished
ones taught. When the model cannot be written (a full disk), it is written to a folder of its
own under the temporary folder instead and the error names it. `resume`
reads the record and plays on from the next match; since a match depends only on the weights
before it and its own seed, a resumed run ends with the same bytes as an uninterrupted one.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from teamplay.dsl.compiled import CompiledTeam
from teamplay.engine.match import Match
from teamplay.engine.rules import Rules
from teamplay.learn.qlambda import QLambda
from teamplay.util.errors import OutputError, Place, TrainingError
from teamplay.util.files import cannot_write, interrupts_deferred, kept_elsewhere

from .curve import curve_path, write_curve
from .results import points
from .watch import WatchedTeam

CHECKPOINT_MATCHES = 10  # the most matches between two checkpoints, by default
CHECKPOINT_SECONDS = 60.0  # ... and the longest time


def match_seed(seed: int, index: int) -> int:
    """The seed of match `index` of a run with `seed`: independent streams for every match."""
    return int(np.random.SeedSequence([seed, index]).generate_state(1, np.uint64)[0] >> 1)


@dataclass(frozen=True)
class TrainingMatch:
    """One training match, from the learning team's side."""

    index: int
    opponent: str
    side: str  # "west" or "east"
    goals_for: int
    goals_against: int

    @property
    def points(self) -> int:
        return points(self.goals_for, self.goals_against)

    def as_list(self) -> list[Any]:
        return [self.opponent, self.side, self.goals_for, self.goals_against]


class Trainer:
    """Plays a learning team against its opponents, learning as it goes; see the module doc."""

    def __init__(
        self,
        team: CompiledTeam,
        opponents: Sequence[CompiledTeam],
        out: str | Path,
        seed: int = 0,
        rules: Rules | None = None,
        resume: bool = False,
        checkpoint_every: int | None = None,
        watch: bool = False,
        baseline: bool = False,
    ):
        if team.learn_step is None:
            raise TrainingError(f"{team.path} has no `learn` step: there is nothing to train")
        if not opponents:
            raise TrainingError("training needs at least one opponent (--against TEAM)")
        self.team = team
        self.opponents = list(opponents)
        self.out = Path(out)
        self.seed = seed
        self.rules = rules or Rules()
        self.checkpoint_every = checkpoint_every
        self.baseline = baseline
        # diagnostics (apps/watch.py): a row per match, and each state value's tile counts
        self.watched = WatchedTeam(team, self.rules, baseline) if watch or baseline else None
        self.diagnostics: list[list[float]] = []
        self.coverage: list[list[int]] = []
        self.history: list[TrainingMatch] = []
        record = self._record()
        if resume:
            if not self.out.exists():
                raise TrainingError(
                    "nothing to resume: no model file here yet (drop --resume to start)",
                    Place(str(self.out)),
                )
            learner = QLambda.load(self.out)
            self._check_resumable(learner, record)
            self.history = [
                TrainingMatch(i, o, side, gf, ga)
                for i, (o, side, gf, ga) in enumerate(learner.extra["training"]["history"])
            ]
            if self.watched is not None:
                self._resume_watch(learner.extra["training"])
        else:
            if self.out.exists():
                raise TrainingError(
                    "a model file is already here: pass --resume to continue training it, or "
                    "choose another --out",
                    Place(str(self.out)),
                )
            if not self.out.parent.exists():
                raise TrainingError(f"folder {str(self.out.parent)!r} does not exist")
            learner = team.new_learner(self.rules)
        self.learner = learner
        team.learner = learner
        team.training = not baseline  # the baseline plays the market's roles and learns nothing

    def _record(self) -> dict[str, Any]:
        record: dict[str, Any] = {
            "team": self.team.name,
            "opponents": [o.name for o in self.opponents],
            "seed": self.seed,
            "duration": self.rules.duration,
        }
        if self.baseline:
            record["baseline"] = True
        return record

    def _resume_watch(self, saved: dict[str, Any]) -> None:
        rows, coverage = saved.get("diagnostics"), saved.get("coverage")
        if not isinstance(rows, list) or len(rows) != len(self.history):
            raise TrainingError(
                "this model's training record has no diagnostics for every match: resume it "
                "as it was started",
                Place(str(self.out)),
            )
        self.diagnostics = [list(r) for r in rows]
        self.coverage = [list(c) for c in coverage] if isinstance(coverage, list) else []

    def _check_resumable(self, learner: QLambda, record: dict[str, Any]) -> None:
        saved = learner.extra.get("training")
        if not isinstance(saved, dict) or "history" not in saved:
            raise TrainingError("this model has no training record to resume", Place(str(self.out)))
        if bool(saved.get("baseline", False)) != self.baseline:
            kind = "an untrained baseline" if self.baseline else "a training run"
            raise TrainingError(
                f"this file is not {kind}: resume it as it was started", Place(str(self.out))
            )
        for key, value in record.items():
            if saved.get(key) != value:
                raise TrainingError(
                    f"this model was trained with {key} {saved.get(key)!r}, not {value!r}: "
                    "resume with the same options",
                    Place(str(self.out)),
                )
        misfit = self.team.misfit(learner, self.rules)
        if misfit is not None:
            raise TrainingError(misfit, Place(str(self.out)))

    # ------------------------------------------------------------------ running

    def fixture(self, index: int) -> tuple[CompiledTeam, str]:
        opponent = self.opponents[index % len(self.opponents)]
        side = "west" if (index // len(self.opponents)) % 2 == 0 else "east"
        return opponent, side

    def play(self, index: int) -> TrainingMatch:
        opponent, side = self.fixture(index)
        ours: Any = self.team
        if self.watched is not None:
            watch = self.watched.new_match()
            ours = self.watched
        home, away = (ours, opponent) if side == "west" else (opponent, ours)
        result = Match(home, away, rules=self.rules, seed=match_seed(self.seed, index)).run()
        if self.watched is not None:
            self.diagnostics.append(watch.row())
            counts = [t.tolist() for t in watch.tiles]
            if not self.coverage:
                self.coverage = counts
            else:
                self.coverage = [
                    [a + b for a, b in zip(x, y)] for x, y in zip(self.coverage, counts)
                ]
        scored, conceded = (
            (result.home_goals, result.away_goals)
            if side == "west"
            else (result.away_goals, result.home_goals)
        )
        return TrainingMatch(index, opponent.name, side, scored, conceded)

    def every(self, matches: int) -> int:
        """Matches between checkpoints: as asked, else a tenth of the run (at most 10)."""
        if self.checkpoint_every is not None:
            return max(1, self.checkpoint_every)
        return max(1, min(CHECKPOINT_MATCHES, matches // 10))

    def run(
        self, matches: int, progress: Callable[[TrainingMatch], None] | None = None
    ) -> list[TrainingMatch]:
        """Play on until `matches` have been played in all; returns the whole history."""
        snapshot = self.learner.snapshot()
        since, every, last = 0, self.every(matches), time.monotonic()
        try:
            while len(self.history) < matches:
                played = self.play(len(self.history))
                self.history.append(played)
                snapshot = self.learner.snapshot()
                since += 1
                due = (
                    self.checkpoint_every is None and time.monotonic() - last >= CHECKPOINT_SECONDS
                )
                if since >= every or due:
                    self.checkpoint()
                    since, last = 0, time.monotonic()
                if progress is not None:
                    progress(played)
        except OutputError:  # the checkpoint could not be written: it was, elsewhere
            raise
        except BaseException:  # Ctrl-C, or a strategy failing mid-match: keep what was learned
            self.learner.restore(snapshot)  # undo the match that was cut short
            self.checkpoint()
            raise
        if since or not self.out.exists():
            self.checkpoint()
        return self.history

    def checkpoint(self) -> None:
        """The model with its training record, and the learning curve beside it; a Ctrl-C
        or SIGTERM while they are written waits until they are. When they cannot be written
        they are written to a folder of their own (`kept_elsewhere`), and the `OutputError`
        says where."""
        with interrupts_deferred():
            record = {**self._record(), "history": [p.as_list() for p in self.history]}
            if self.watched is not None:
                record["diagnostics"] = self.diagnostics[: len(self.history)]
                record["coverage"] = self.coverage
            self.learner.extra = {"training": record}
            try:
                self._save(self.out)
            except OSError as exc:
                raise self._kept_elsewhere(exc) from None

    def _save(self, out: Path) -> None:
        self.learner.save(out)
        write_curve(self.history, curve_path(out))

    def _kept_elsewhere(self, exc: OSError) -> OutputError:
        done = len(self.history)
        finished = f"the model of {done} finished match" + ("" if done == 1 else "es")
        try:
            folder = kept_elsewhere(self.out.stem)
            self._save(folder / self.out.name)
        except OSError:
            return cannot_write(self.out, "the model", exc, f"{finished} could not be kept")
        again = f"move it to {self.out} to continue"
        return cannot_write(
            self.out, "the model", exc, f"{finished} was written to {folder} instead ({again})"
        )
