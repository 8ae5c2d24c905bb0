"""`teamplay train TEAM --against ...`: train a team's `learn` step; checkpointed, resumable."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from teamplay.util.errors import TeamplayError
from teamplay.util.files import check_output, check_output_folder
from teamplay.util.stopping import exit_status, stop_word

from .common import (
    EXIT_OK,
    add_set_option,
    count,
    overrides,
    positive_int,
    progress_bar,
    seconds,
    seed,
)

RECENT = 50  # the progress bar shows the points of the last this many matches

if TYPE_CHECKING:
    from teamplay.apps.training import TrainingMatch


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    train = commands.add_parser(
        "train",
        help="train a team's `learn` step against opponents; checkpointed, resumable",
        description="Play TEAM (a strategy file with a `learn` step) against each --against "
        "team in turn, learning as it goes. The model file is rewritten atomically every few "
        "matches with a training record; Ctrl-C keeps every finished match; --resume continues "
        "a run exactly where it stopped. The learning curve (points per 50 matches) is written "
        "beside the model as .curve.csv and .curve.png.",
    )
    train.add_argument("team", help="strategy file or shipped team name with a `learn` step")
    train.add_argument(
        "--against", nargs="+", required=True, metavar="TEAM", help="opponents, played in turn"
    )
    train.add_argument("--matches", type=positive_int, required=True, help="matches in all")
    train.add_argument("--seed", type=seed, default=0, help="random seed (default 0)")
    train.add_argument("--out", metavar="MODEL", help="model file (default: TEAM.npz here)")
    train.add_argument("--resume", action="store_true", help="continue the run saved in --out")
    train.add_argument("--duration", type=seconds, help="match length in seconds (default 600)")
    train.add_argument(
        "--checkpoint-every",
        type=positive_int,
        metavar="N",
        help="matches between checkpoints (default: a tenth of the run, at most 10, and at "
        "least once a minute)",
    )
    study = train.add_argument_group(
        "learning study",
        "--runs N: N independent runs (seeds SEED to SEED+N-1), each beside the same team "
        "untrained (its learn step choosing the market's role) on the same seeds, all watched; "
        "--out names a folder that gets every run's model, the learning curves as the mean "
        "with a 95%% band (study.csv, study.png), the diagnostics (diagnostics.csv and .png, "
        "per run RUN.diagnostics.csv and RUN.coverage.csv) and study.md",
    )
    study.add_argument("--runs", type=positive_int, help="independent training runs")
    study.add_argument(
        "--epoch", type=positive_int, default=50, help="matches per epoch (default 50)"
    )
    study.add_argument(
        "--no-baseline", action="store_true", help="skip the untrained baseline runs"
    )
    study.add_argument(
        "--workers", type=positive_int, default=1, help="processes for the runs (default 1)"
    )
    add_set_option(train, "the trained team's name, or an opponent's")
    train.add_argument("--quiet", action="store_true", help="no progress bar")


def _run(args: argparse.Namespace) -> int:
    from teamplay.apps.curve import curve_path, epochs
    from teamplay.apps.results import tally
    from teamplay.apps.training import Trainer
    from teamplay.dsl.teams import find_strategy, resolve_team, split_spec
    from teamplay.engine.rules import Rules

    if split_spec(args.team)[1] is not None:
        raise TeamplayError(
            f"train takes the team alone, not {args.team!r}: --out names the model "
            "(and --resume continues it)"
        )
    teams = {"team": (args.team, {args.team})}
    teams |= {f"against{i}": (spec, {spec}) for i, spec in enumerate(args.against)}
    sets = overrides(args.set, teams)
    team = resolve_team(args.team, sets["team"])
    opponents = [resolve_team(spec, sets[f"against{i}"]) for i, spec in enumerate(args.against)]
    stem = find_strategy(args.team).stem
    if args.runs is not None:
        return run_study(args, team.name, Path(args.out or stem + ".study"), sets)
    out = Path(args.out or stem + ".npz")
    check_output(out, "the model")
    check_output(curve_path(out), "the learning curve")
    rules = Rules() if args.duration is None else Rules(duration=args.duration)
    trainer = Trainer(team, opponents, out, args.seed, rules, args.resume, args.checkpoint_every)
    done = len(trainer.history)
    if done >= args.matches:
        print(f"{out} has {count(done, 'match')} already; ask for more with --matches")
        return EXIT_OK
    started = time.perf_counter()
    bar = None
    if not args.quiet:
        bar = progress_bar(total=args.matches, initial=done, unit="match", desc=team.name)

    def progress(played: TrainingMatch) -> None:
        if bar is None:
            return
        recent = trainer.history[-RECENT:]
        bar.set_postfix_str(
            f"{played.goals_for}:{played.goals_against} v {played.opponent}; "
            f"last {len(recent)}: {sum(p.points for p in recent)} pts"
        )
        bar.update(1)

    try:
        history = trainer.run(args.matches, progress)
    except KeyboardInterrupt as stop:
        if bar is not None:
            bar.close()
        kept = len(trainer.history)
        print(
            f"teamplay: {stop_word(stop)}; {count(kept, 'finished match')} kept in {out} "
            "(continue with --resume)",
            file=sys.stderr,
        )
        return exit_status(stop)
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - started
    record = tally((p.goals_for, p.goals_against) for p in history)
    print(
        f"{team.name}: {count(record.played, 'match')} ({record.played - done} now, in "
        f"{wall:.0f} s), won {record.won}, drawn {record.drawn}, lost {record.lost}"
    )
    curve = epochs(history)
    if curve:
        print("points per epoch of 50: " + ", ".join(str(e["points"]) for e in curve))
    csv_path = curve_path(out)
    png = csv_path.with_suffix(".png")
    print(
        f"model written to {out}; learning curve in {csv_path}"
        + (f" and {png}" if png.exists() else "")
    )
    return EXIT_OK


def run(args: argparse.Namespace) -> int:
    """The training, one at a time on a model file (a second run on it is one line, exit 2)."""
    from teamplay.dsl.teams import find_strategy, split_spec
    from teamplay.util.locks import locked

    if split_spec(args.team)[1] is not None:  # (refused there)
        return _run(args)
    stem = find_strategy(args.team).stem
    if args.runs is not None:  # a study: a folder of runs
        folder = check_output_folder(args.out or stem + ".study", "the study")
        with locked(folder, "the study"):
            return _run(args)
    out = Path(args.out) if args.out else Path(stem + ".npz")
    check_output(out, "the model")
    with locked(out, "the model", folder=False):
        return _run(args)


def run_study(args: argparse.Namespace, name: str, folder: Path, sets: dict[str, Any]) -> int:
    """`--runs N`: the learning study (apps/study.py)."""
    from teamplay.apps.study import StudyPlan, run_study, write_study
    from teamplay.engine.rules import Rules

    rules = Rules() if args.duration is None else Rules(duration=args.duration)
    plan = StudyPlan(
        team=args.team,
        opponents=tuple(args.against),
        runs=args.runs,
        matches=args.matches,
        seed=args.seed,
        out=folder,
        rules=rules,
        epoch=args.epoch,
        baseline=not args.no_baseline,
        workers=args.workers,
        sets=sets,
    )
    total = args.matches * len(plan.jobs())
    bar = None if args.quiet else progress_bar(total=total, unit="match", desc=f"{name} study")
    started = time.perf_counter()

    def progress(done: int) -> None:
        if bar is not None:
            bar.update(done - bar.n)

    try:
        run_study(plan, args.resume, progress)
    except KeyboardInterrupt as stop:
        if bar is not None:
            bar.close()
        print(
            f"teamplay: {stop_word(stop)}; every finished match is kept in {folder} "
            "(continue with --resume)",
            file=sys.stderr,
        )
        return exit_status(stop)
    finally:
        if bar is not None:
            bar.close()
    lines = write_study(plan)
    wall = time.perf_counter() - started
    print(f"{name}: {count(args.runs, 'run')} of {count(args.matches, 'match')} in {wall:.0f} s")
    for line in lines:
        print(line)
    print(f"study written to {folder}: study.md, study.csv, study.png, diagnostics.csv")
    return EXIT_OK
