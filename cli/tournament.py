"""`teamplay tournament TEAM...`: play every pairing; print the cross table and standings."""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from teamplay.util.errors import TeamplayError
from teamplay.util.files import cannot_write, check_output_folder
from teamplay.util.locks import locked
from teamplay.util.stopping import exit_status, stop_word
from teamplay.util.terminal import printable

from .common import (
    EXIT_OK,
    WORKERS,
    add_set_option,
    bounded,
    count,
    overrides,
    progress_bar,
    say,
    seconds,
)

if TYPE_CHECKING:
    from teamplay.apps.tournament import Fixture, FixtureResult, Journal


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    tour = commands.add_parser("tournament", help="play every pairing; print standings")
    tour.add_argument("teams", nargs="+", metavar="TEAM", help="strategy files or shipped names")
    tour.add_argument("--seeds", type=bounded("seeds"), default=3, help="seeds 1..N per pairing")
    tour.add_argument("--both-sides", action="store_true", help="each pairing from both ends")
    tour.add_argument(
        "--workers",
        type=bounded("workers"),
        default=WORKERS,
        help="processes (default: one per core)",
    )
    tour.add_argument("--duration", type=seconds, help="match length in seconds (default 600)")
    tour.add_argument("--rules", metavar="FILE", help="match file for every match")
    tour.add_argument("--json", action="store_true", help="print matches and standings as JSON")
    tour.add_argument(
        "--out",
        metavar="DIR",
        help="write matches.csv, standings and match JSON; each match is kept as it finishes",
    )
    tour.add_argument(
        "--resume", action="store_true", help="play only the matches --out DIR does not hold yet"
    )
    add_set_option(tour, "a team's name or file name")
    tour.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    from teamplay.apps import tournament as t
    from teamplay.dsl.teams import canonical_spec, split_spec
    from teamplay.engine.rules import MatchSetup, load_match_file

    paths = [canonical_spec(spec) for spec in args.teams]
    if len(set(paths)) < 2:
        raise TeamplayError("a tournament needs at least two different teams")
    labels = {
        path: (path, {spec, Path(split_spec(path)[0]).stem})
        for spec, path in zip(args.teams, paths)
    }
    sets = overrides(args.set, labels)
    # compile here, so errors show before any worker starts; forked workers reuse the cache
    names = [t.compiled(path, sets[path]).name for path in paths]
    if len(set(names)) != len(names):
        raise TeamplayError(f"two teams share a name: {', '.join(names)}")
    setup = load_match_file(args.rules) if args.rules else MatchSetup()
    rules = setup.rules if args.duration is None else setup.rules.replace(duration=args.duration)
    fixture_list = t.fixtures(paths, args.seeds, args.both_sides, rules, sets, setup.faults)
    if args.out is None:
        return _tournament(args, fixture_list, names)
    check_output_folder(args.out, "the results")
    with locked(args.out, "the results"):  # (a second run into the folder is refused)
        return _tournament(args, fixture_list, names)


def _tournament(args: argparse.Namespace, fixture_list: list[Fixture], names: list[str]) -> int:
    from teamplay.apps import results as r
    from teamplay.apps import tournament as t

    journal = _journal(args, fixture_list)
    started = time.perf_counter()
    played: list[t.FixtureResult] = []
    try:
        results = _play(args, fixture_list, journal, played.append)
    except KeyboardInterrupt as stop:
        say(_kept(stop, args, journal, len(played), len(fixture_list)))
        return exit_status(stop)
    wall = time.perf_counter() - started
    table = r.standings(results)
    failure = None
    if journal is not None:
        try:
            t.write_results(journal.folder, results, table, matches=False)
        except OSError as exc:  # the matches are kept: --resume writes the tables
            kept = f"all {count(len(results), 'match')} are kept in {journal.folder}/matches "
            failure = cannot_write(args.out, "the tables", exc, kept + "(run again with --resume)")
    if args.json:
        matches = [played.result | {"seed": played.fixture.seed} for played in results]
        print(json.dumps({"matches": matches, "standings": [s.as_dict() for s in table]}))
    else:
        print(r.format_table(_shown(r.cross_table(results, names))))
        print()
        print(r.format_table(_shown(r.standings_rows(table))))
        new = len(played)
        print(
            f"\n{count(new, 'match')} in {wall:.1f} s with {count(args.workers, 'worker')}"
            + (f" ({len(results) - new} more kept from before)" if len(results) > new else "")
        )
    if failure is not None:
        raise failure
    if args.out and not args.json:
        print(f"results written to {printable(args.out)}")
    return EXIT_OK


def _shown(rows: list[list[Any]]) -> list[list[Any]]:
    """A table's cells as a terminal shows them (team names escaped, `printable`)."""
    return [[printable(cell) if isinstance(cell, str) else cell for cell in row] for row in rows]


def _journal(args: argparse.Namespace, fixture_list: list[Fixture]) -> Journal | None:
    """The results folder as the tournament's checkpoint (None without --out)."""
    from teamplay.apps import tournament as t

    if args.out is None:
        if args.resume:
            raise TeamplayError("--resume continues the tournament in --out DIR: give --out")
        return None
    folder = check_output_folder(args.out, "the results")
    journal = t.Journal(folder, "continue with --resume")
    try:
        if args.resume:
            journal.resume(fixture_list, required=True)
        else:
            journal.start()
    except OSError as exc:
        raise cannot_write(folder, "the results", exc) from None
    return journal


def _play(
    args: argparse.Namespace,
    fixture_list: list[Fixture],
    journal: Journal | None,
    played: Callable[[FixtureResult], None],
) -> list[FixtureResult]:
    from teamplay.apps import tournament as t

    backend = t.LocalPool(args.workers)
    done = len(journal.done) if journal is not None else 0
    if args.quiet or args.json:
        return t.run(fixture_list, backend, played, journal)
    with progress_bar(total=len(fixture_list), initial=done, unit="match", leave=False) as bar:

        def progress(result: FixtureResult) -> None:
            played(result)
            home, away = printable(result.home_team), printable(result.away_team)
            bar.set_postfix_str(f"{home} {result.home_goals}:{result.away_goals} {away}")
            bar.update(1)

        return t.run(fixture_list, backend, progress, journal)


def _kept(stop: BaseException, args: argparse.Namespace, journal: Any, new: int, total: int) -> str:
    """The line an interrupted tournament ends with: what was kept, and how to continue."""
    head = f"teamplay: {stop_word(stop)}"
    if journal is None:
        return (
            f"{head}; {new} of {count(total, 'match')} played, none kept "
            "(with --out DIR each finished match is kept, and --resume continues)"
        )
    return (
        f"{head}; {len(journal.done)} of {count(total, 'match')} kept in {args.out} "
        "(continue with --resume)"
    )
