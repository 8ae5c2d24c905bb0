"""`teamplay tune TEAM --against OPP...`: search a team's params on Optuna; write TUNED.yaml."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

from teamplay.util.files import cannot_write, check_output, check_output_folder
from teamplay.util.stopping import exit_status, stop_word

from .common import (
    EXIT_OK,
    WORKERS,
    count,
    positive_int,
    progress_bar,
    say,
    seconds,
    seed,
)


def _held_out(text: str) -> int:
    value = seed(text)
    if value > 10_000:
        raise argparse.ArgumentTypeError("must be at most 10000")
    return value


def register(commands: Any) -> None:
    tune = commands.add_parser(
        "tune",
        help="search a team's params (those with a `range`) on Optuna; write the tuned file",
        description="Each trial sets TEAM's params to the values the sampler proposes and plays "
        "--matches seeds against every --against team from both ends (the same seeds in every "
        "trial), scored by points a match with goal difference as tie-break. The study is kept "
        "in --study FILE (SQLite): every finished trial is kept when it ends, the same command "
        "continues it, and two processes on one file share the work. Then TUNED.yaml (which "
        "extends TEAM) and a report beside it: the best trial, the history, the params' "
        "importances, and the tuned team on held-out seeds. Needs the `tune` extra.",
    )
    tune.add_argument("team", help="strategy file or shipped team name")
    tune.add_argument(
        "--against", nargs="+", required=True, metavar="OPP", help="opponents of every trial"
    )
    tune.add_argument(
        "--params",
        nargs="+",
        default=[],
        metavar="NAME",
        help="params to search (default: all with a range)",
    )
    tune.add_argument("--trials", type=positive_int, default=30, help="trials in all (default 30)")
    tune.add_argument(
        "--matches",
        type=_held_out,
        default=2,
        help="tuning seeds 1..M per opponent and end in every trial (default 2)",
    )
    tune.add_argument("--duration", type=seconds, help="match length in seconds (default 600)")
    tune.add_argument("--sampler", choices=("tpe", "cmaes", "nsga2"), default="tpe")
    tune.add_argument(
        "--workers", type=positive_int, default=WORKERS, help="processes (default: one per core)"
    )
    tune.add_argument("--study", metavar="FILE", help="the study (default: TEAM.tune.db here)")
    tune.add_argument(
        "--out", metavar="TUNED.yaml", help="the tuned team file (default: TEAM-tuned.yaml)"
    )
    tune.add_argument("--seed", type=seed, default=0, help="the sampler's seed (default 0)")
    tune.add_argument(
        "--held-out",
        type=_held_out,
        default=5,
        metavar="N",
        help="held-out seeds per match-up and end for the report (default 5; 0: none)",
    )
    tune.add_argument("--quiet", action="store_true", help="no progress bar")


def _paths(args: argparse.Namespace, team: Path) -> tuple[Path, Path, Path]:
    """The tuned file, its report folder and the study file."""
    from teamplay.dsl.teams import shipped_teams

    shipped = team.resolve() in {p.resolve() for p in shipped_teams().values()}
    folder = Path(".") if shipped else team.parent
    out = Path(args.out) if args.out else folder / f"{team.stem}-tuned.yaml"
    report = out.with_name(out.name.removesuffix(".yaml") + "-report")
    study = Path(args.study) if args.study else Path(f"{team.stem}.tune.db")
    return out, report, study


def run(args: argparse.Namespace) -> int:
    from teamplay.apps import tournament as t
    from teamplay.apps import tuning, tuning_report
    from teamplay.apps.tuning_report import rules_for

    tuning.need_optuna()
    team = tuning.team_path(args.team)
    spaces = tuning.search_space(team, args.params)
    setup = tuning.Setup(
        str(team),
        tuning.opponent_specs(args.against),
        tuple(spaces),
        args.matches,
        rules_for(args.duration),
        args.sampler,
        args.seed,
    )
    name = t.compiled(setup.team).name  # (errors show before any trial starts)
    for opponent in setup.opponents:
        t.compiled(opponent)
    out, report, study_file = _paths(args, team)
    tuning_report.extends_name(team, out)
    check_output(out, "the tuned team")
    check_output_folder(report, "the report")
    study = tuning.open_study(study_file, setup)
    try:
        return _study(args, setup, study, (team, out, report, study_file), name)
    finally:
        tuning.close_study(study)


def _study(
    args: argparse.Namespace, setup: Any, study: Any, paths: tuple[Path, ...], name: str
) -> int:
    from teamplay.apps import tuning

    team, out, report, study_file = paths
    tuner = tuning.Tuner(study, setup, args.workers)
    started = time.perf_counter()
    try:
        _tune(args, tuner)
    except KeyboardInterrupt as stop:
        kept = tuning.tally(study).complete
        say(
            f"teamplay: {stop_word(stop)}; {count(kept, 'finished trial')} kept in "
            f"{study_file} (the same command continues)"
        )
        return exit_status(stop)
    wall = time.perf_counter() - started
    best = tuning.best_trial(study)
    seen = tuning.tally(study)
    print(
        f"{name}: {count(seen.complete, 'trial')} in {study_file} ({tuner.new} now, in "
        f"{wall:.0f} s); best #{best.number}: {_best_words(best)}"
    )
    _write_tuned(setup, team, out, best, study_file, name)
    return _report(args, setup, study, out, report, study_file)


def _tune(args: argparse.Namespace, tuner: Any) -> None:
    from teamplay.apps import tuning

    seen = tuning.tally(tuner.study)
    if seen.complete >= args.trials:
        return
    if args.quiet:
        tuner.run(args.trials)
        return
    total = args.trials
    with progress_bar(total=total, initial=min(seen.complete, total), unit="trial") as bar:
        state = {"trial": -1, "matches": 0}
        per_trial = len(tuner.setup.fixtures(()))

        def show() -> None:
            best = tuning.best_trial(tuner.study)
            head = f"trial {state['trial']}: {state['matches']}/{per_trial} matches"
            bar.set_postfix_str(
                head + (f"; best #{best.number} {_best_words(best)}" if best else "")
            )

        def started(number: int) -> None:
            state["trial"], state["matches"] = number, 0
            show()

        def played(_: Any) -> None:
            state["matches"] += 1
            show()

        def finished(_: Any) -> None:
            bar.n = min(tuning.tally(tuner.study).complete, total)
            show()

        tuner.run(args.trials, started, played, finished)
        bar.n = min(tuning.tally(tuner.study).complete, total)
        bar.refresh()


def _best_words(best: Any) -> str:
    a = best.user_attrs
    played = a["played"]
    pts = (3 * a["won"] + a["drawn"]) / played
    gd = (a["goals_for"] - a["goals_against"]) / played
    return f"{pts:.2f} pts/match, {gd:+.2f} goals/match"


def _write_tuned(setup: Any, team: Path, out: Path, best: Any, study_file: Path, name: str) -> None:
    from teamplay.apps import tuning_report
    from teamplay.apps.tuning_report import seed_words
    from teamplay.util.files import write_text_atomically

    note = (
        f"{name} tuned by `teamplay tune` (study {study_file.name}, trial #{best.number}: "
        f"{_best_words(best)}\nover {seed_words(setup.seeds)} from both ends against "
        f"{', '.join(Path(o).stem for o in setup.opponents)})"
    )
    values = {s.name: best.params[s.name] for s in setup.spaces}
    text = tuning_report.tuned_text(team, out, name, setup.spaces, values, note)
    try:
        write_text_atomically(out, text)
    except OSError as exc:
        raise cannot_write(
            out, "the tuned team", exc, f"the study is kept in {study_file}"
        ) from None
    print(f"tuned team written to {out}")


def _report(
    args: argparse.Namespace, setup: Any, study: Any, out: Path, report: Path, study_file: Path
) -> int:
    from teamplay.apps import tuning_report as tr

    seeds = tr.held_out_seeds(args.held_out)
    rows: list[Any] = []
    if args.held_out:
        try:
            rows = _evaluate(args, setup, out, seeds)
        except KeyboardInterrupt as stop:
            say(
                f"teamplay: {stop_word(stop)} in the held-out matches; {out} is written and the "
                f"study kept in {study_file} (the same command plays them again)"
            )
            return exit_status(stop)
        from teamplay.apps.results import format_table

        print(format_table([tr.ROW_HEADER] + [tr.row_cells(row) for row in rows]))
    try:
        written = tr.write_report(report, study, setup, out, rows, study_file)
    except OSError as exc:
        raise cannot_write(report, "the report", exc, f"{out} is written") from None
    print(f"report written to {written}")
    return EXIT_OK


def _evaluate(args: argparse.Namespace, setup: Any, out: Path, seeds: range) -> list[Any]:
    from teamplay.apps import tuning_report as tr

    if args.quiet:
        return tr.evaluate(setup, out, seeds, args.workers)
    from teamplay.apps.tuning import canonical_key

    others = sum(1 for o in setup.opponents if canonical_key(o) != canonical_key(setup.team))
    total = 2 * len(seeds) * (1 + 2 * others)
    with progress_bar(total=total, unit="match", desc="held-out", leave=False) as bar:

        def played(_: object) -> None:
            bar.update(1)

        return tr.evaluate(setup, out, seeds, args.workers, played)
