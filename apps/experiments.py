"""Experiments as data: what `teamplay reproduce` trains and plays, read from an experiment file.

An experiment file (`experiments/paper.yaml` is the paper's; docs/learning.md has the format)
names the teams to train and against whom, the team to evaluate and its opponents, the match
counts and the seed, and optionally the published figures to print beside ours. Running one:

1. train each training team (side by side, one process each; resumable), unless
   `shipped_models` plays the models the teams' own files name;
2. play the evaluated team against each opponent: `matches` each, each seed from both ends,
   on a local pool of processes, counting the opponents' cells if asked;
3. write `report.md` (`apps/report.py`) with the table, the learning curve and the cells.

The experiment as data (`Experiment`, `Options`, `Plan`) is `plans.py`, which the report reads
too. Every step is seeded; the same command writes the same numbers.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from teamplay.dsl.teams import find_strategy, resolve_team
from teamplay.engine.rules import Rules
from teamplay.learn.qlambda import QLambda
from teamplay.util.errors import ExperimentError, Place
from teamplay.util.files import cannot_write, find_file, kept_elsewhere, shipped_files
from teamplay.util.names import did_you_mean
from teamplay.util.stopping import sigterm_finishes_work
from teamplay.util.yamlsource import YamlList, YamlMap, load_yaml_file

from . import tournament as t
from .cells import OpponentCells
from .curve import curve_path
from .plans import Experiment, Options, Plan, Published, spec_with_model
from .pool import worker_pool
from .report import write_report
from .training import Trainer, TrainingMatch

__all__ = [
    "Experiment",
    "ExperimentProgress",
    "Options",
    "Plan",
    "Published",
    "evaluation_fixtures",
    "evaluation_journal",
    "find_experiment",
    "load_experiment",
    "run",
    "shipped_models",
    "spec_with_model",
    "train_models",
    "training_history",
]

ExperimentProgress = Callable[[int, int], object]  # (what it returns is not used)


# ---------------------------------------------------------------------- experiment files

_SECTIONS = {"name", "description", "seed", "training", "evaluation", "published"}
_TRAINING = {"teams", "against", "matches"}
_EVALUATION = {"team", "against", "matches", "cells"}
_PUBLISHED = {"source", "table", "cells", "labels"}


def find_experiment(spec: str) -> Path:
    """A path to an experiment file, or the name of a shipped one (`paper`)."""
    return find_file(spec, shipped_files("teamplay.experiments"), "experiment")


class _Reader:
    def __init__(self, path: str):
        self.path = path

    def fail(self, message: str, place: Place) -> ExperimentError:
        return ExperimentError(message, place)

    def mapping(self, value: Any, place: Place, what: str, keys: set[str]) -> YamlMap:
        if not isinstance(value, YamlMap):
            raise self.fail(f"{what} must be a mapping", place)
        for key in value:
            if key not in keys:
                hint = did_you_mean(str(key), keys)
                raise self.fail(
                    f"unknown field `{key}` in {what}" + (f"; {hint}" if hint else ""),
                    value.key_place(key),
                )
        return value

    def names(self, data: YamlMap, key: str, what: str) -> tuple[str, ...]:
        value = data.get(key)
        if not isinstance(value, YamlList) or not all(isinstance(v, str) for v in value):
            raise self.fail(f"{what} `{key}` takes a list of team names", data.value_place(key))
        for index, name in enumerate(value):
            try:
                find_strategy(name)
            except Exception as exc:
                raise self.fail(
                    str(getattr(exc, "message", exc)), value.item_place(index)
                ) from None
        return tuple(value)

    def whole(self, data: YamlMap, key: str, what: str, default: int | None = None) -> int:
        value = data.get(key, default)
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise self.fail(
                f"{what} `{key}` must be a whole number, 1 or more", data.value_place(key)
            )
        return value


def load_experiment(path: str | Path) -> Experiment:
    """Read and check an experiment file; its problems are `ExperimentError`s at their place."""
    name = str(path)
    read = _Reader(name)
    data = read.mapping(load_yaml_file(path), Place(name, 1, 1), "an experiment file", _SECTIONS)
    seed = data.get("seed", 1)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise read.fail("`seed` must be a whole number, 0 or more", data.value_place("seed"))
    train: tuple[str, ...] = ()
    train_against: tuple[str, ...] = ()
    train_matches = 0
    if "training" in data:
        training = read.mapping(
            data["training"], data.value_place("training"), "`training`", _TRAINING
        )
        train = read.names(training, "teams", "training")
        train_against = read.names(training, "against", "training")
        train_matches = read.whole(training, "matches", "training")
    if "evaluation" not in data:
        raise read.fail("an experiment needs an `evaluation` section", data.place)
    evaluation = read.mapping(
        data["evaluation"], data.value_place("evaluation"), "`evaluation`", _EVALUATION
    )
    team = evaluation.get("team")
    if not isinstance(team, str):
        raise read.fail("`evaluation` needs `team`, a team name", evaluation.place)
    try:
        find_strategy(team)
    except Exception as exc:
        raise read.fail(str(getattr(exc, "message", exc)), evaluation.value_place("team")) from None
    cells = evaluation.get("cells", False)
    if not isinstance(cells, bool):
        raise read.fail("`cells` is true or false", evaluation.value_place("cells"))
    return Experiment(
        path=name,
        name=str(data.get("name", Path(name).stem)),
        description=str(data.get("description", "")),
        seed=seed,
        train=train,
        train_against=train_against,
        train_matches=train_matches,
        team=team,
        against=read.names(evaluation, "against", "evaluation"),
        matches=read.whole(evaluation, "matches", "evaluation"),
        cells=cells,
        published=_published(read, data),
    )


def _published(read: _Reader, data: YamlMap) -> Published:
    if "published" not in data:
        return Published()
    section = read.mapping(
        data["published"], data.value_place("published"), "`published`", _PUBLISHED
    )
    table: dict[str, tuple[int, ...]] = {}
    rows = section.get("table", YamlMap())
    if not isinstance(rows, YamlMap):
        raise read.fail(
            "`table` maps opponents to [P, W, D, L, GF, GA]", section.value_place("table")
        )
    for opponent, row in rows.items():
        if not (isinstance(row, list) and len(row) == 6 and all(type(v) is int for v in row)):
            raise read.fail(
                f"`{opponent}`: [played, won, drawn, lost, goals for, goals against]",
                rows.value_place(opponent),
            )
        table[str(opponent)] = tuple(row)
    cells = section.get("cells", [])
    ok = isinstance(cells, list) and all(
        isinstance(r, list) and all(isinstance(v, int | float) for v in r) for r in cells
    )
    if not ok:
        raise read.fail("`cells` takes rows of percentages", section.value_place("cells"))
    labels = section.get("labels", {})
    if not isinstance(labels, dict) or not all(isinstance(v, str) for v in labels.values()):
        raise read.fail(
            "`labels` maps table, curve and cells to names", section.value_place("labels")
        )
    return Published(
        source=str(section.get("source", "")),
        table=table,
        cells=tuple(tuple(float(v) for v in r) for r in cells),
        labels={str(k): v for k, v in labels.items()},
    )


# ---------------------------------------------------------------------- running


def _train_in_worker(job: tuple[str, str, tuple[str, ...], int, int, Rules]) -> None:
    """`_train_one` in a worker process: stopped (SIGTERM from the parent), it writes its
    checkpoint before it ends."""
    with sigterm_finishes_work():
        _train_one(job)


def _train_one(job: tuple[str, str, tuple[str, ...], int, int, Rules]) -> list[TrainingMatch]:
    """Train one team to the end (resuming a run this folder already holds)."""
    name, out, opponents, matches, seed, rules = job
    path = Path(out)
    trainer = Trainer(
        resolve_team(name),
        [resolve_team(o) for o in opponents],
        path,
        seed=seed,
        rules=rules,
        resume=path.exists(),
    )
    return trainer.run(matches)


def _trained_so_far(path: Path) -> int:
    """Matches in a model's checkpoint so far, from the curve beside it (cheap to read)."""
    try:
        lines = curve_path(path).read_text().splitlines()[1:]
    except OSError:
        return 0
    return sum(int(line.split(",")[1]) for line in lines if line)


def train_models(
    plan: Plan, say: Callable[[str], None], progress: ExperimentProgress | None = None
) -> dict[str, Path]:
    """Train every training team, side by side on up to two workers; `progress(done, total)`
    is called as checkpoints land. Returns each team's model file."""
    e = plan.experiment
    models = plan.options.out / "models"
    models.mkdir(parents=True, exist_ok=True)
    paths = {name: models / f"{name}.npz" for name in e.train}
    jobs = [
        (name, str(paths[name]), e.train_against, plan.train_matches, plan.seed, plan.rules)
        for name in e.train
    ]
    say(
        f"training {' and '.join(e.train)}: {plan.train_matches} matches each against "
        f"{', '.join(e.train_against)} (checkpoints in {models}; run again to resume)"
    )
    total = plan.train_matches * len(e.train)

    def report() -> None:
        if progress is not None:
            progress(sum(_trained_so_far(p) for p in paths.values()), total)

    workers = min(plan.options.workers, len(jobs), 2)
    report()  # (what an earlier run kept: a resumed bar counts only new matches)
    if workers >= 2:
        with worker_pool(workers) as pool:
            pending = pool.map_async(_train_in_worker, jobs, chunksize=1)
            while not pending.ready():
                pending.wait(2.0)
                report()
            pending.get()
            report()
    else:
        for job in jobs:
            _train_one(job)
            report()
    return paths


def shipped_models(experiment: Experiment) -> dict[str, Path]:
    """The models the training teams' own files name (shipped with teamplay for the paper)."""
    out = {}
    for name in experiment.train:
        path = resolve_team(name).model_path
        if path is None:
            raise ExperimentError(f"`{name}` names no model file to play", Place(experiment.path))
        out[name] = path
    return out


def evaluation_fixtures(plan: Plan, models: dict[str, Path]) -> list[t.Fixture]:
    """The evaluated team against each opponent: each seed from both ends, seeds counted from
    seed·1000 + 1; with `cells`, the opponents' cells are counted from the team's end."""
    e = plan.experiment
    team = spec_with_model(e.team, models)
    out: list[t.Fixture] = []
    for name in e.against:
        opponent = spec_with_model(name, models)
        for k in range(plan.matches):
            seed = plan.seed * 1000 + k // 2 + 1
            west = k % 2 == 0
            probe = OpponentCells("west" if west else "east") if e.cells else None
            home, away = (team, opponent) if west else (opponent, team)
            out.append(t.Fixture(len(out), home, away, seed, plan.rules, probe=probe))
    return out


def training_history(model: Path) -> list[TrainingMatch]:
    """A model's training record, match by match (empty when it holds none)."""
    record = QLambda.load(model).extra.get("training", {}).get("history", [])
    return [TrainingMatch(i, o, side, gf, ga) for i, (o, side, gf, ga) in enumerate(record)]


def run(
    experiment: Experiment,
    options: Options,
    say: Callable[[str], None],
    progress: Callable[[t.FixtureResult], object] | None = None,
    training_progress: ExperimentProgress | None = None,
    evaluating: ExperimentProgress | None = None,
) -> Path:
    """Train (or take the shipped models), evaluate, and write the report; returns its path.
    `evaluating(kept, total)` is called as the evaluation starts: `kept` of its `total` matches
    were finished by an earlier, interrupted run."""
    plan = Plan.of(experiment, options)
    options.out.mkdir(parents=True, exist_ok=True)
    minutes: dict[str, float] = {}
    started = time.perf_counter()
    if options.shipped_models or not experiment.train:
        models = shipped_models(experiment)
    else:
        models = train_models(plan, say, training_progress)
        minutes["training"] = (time.perf_counter() - started) / 60
    fixtures = evaluation_fixtures(plan, models)
    journal = evaluation_journal(options.out, fixtures)
    kept = f" ({len(journal.done)} kept from before)" if journal.done else ""
    say(f"evaluating: {len(fixtures)} matches on {options.workers} workers{kept}")
    if evaluating is not None:
        evaluating(len(journal.done), len(fixtures))
    begun = time.perf_counter()
    results = t.run(fixtures, t.LocalPool(options.workers), progress, journal)
    minutes["evaluation"] = (time.perf_counter() - begun) / 60
    minutes["in all"] = (time.perf_counter() - started) / 60
    history = training_history(models[experiment.team]) if experiment.team in models else []
    try:
        return write_report(plan, models, results, history, minutes)
    except OSError as exc:  # the work is done: the report goes elsewhere
        return _report_elsewhere(plan, models, results, history, minutes, exc)


def evaluation_journal(out: Path, fixtures: list[t.Fixture]) -> t.Journal:
    """DIR/evaluation as the checkpoint of the evaluation: a run of the same command takes
    the matches an interrupted one finished."""
    journal = t.Journal(out / "evaluation", "run the same command again to continue")
    journal.resume(fixtures)
    return journal


def _report_elsewhere(
    plan: Plan,
    models: dict[str, Path],
    results: list[t.FixtureResult],
    history: list[TrainingMatch],
    minutes: dict[str, float],
    exc: OSError,
) -> Path:
    out = plan.options.out
    try:
        folder = kept_elsewhere("report")
        write_report(plan, models, results, history, minutes, folder)
    except OSError:
        kept = f"the models and matches are kept in {out} (run the same command again)"
        raise cannot_write(out, "the report", exc, kept) from None
    raise cannot_write(out, "the report", exc, f"it was written to {folder} instead") from None
