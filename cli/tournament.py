"""`teamplay tournament TEAM...`: play every pairing; print the cross table and standings."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from teamplay.util.errors import TeamplayError

from .common import (
    EXIT_OK,
    WORKERS,
    add_set_option,
    count,
    overrides,
    positive_int,
    progress_bar,
    seconds,
)


def register(commands) -> None:
    tour = commands.add_parser("tournament", help="play every pairing; print standings")
    tour.add_argument("teams", nargs="+", metavar="TEAM", help="strategy files or shipped names")
    tour.add_argument("--seeds", type=positive_int, default=3, help="seeds 1..N per pairing")
    tour.add_argument("--both-sides", action="store_true", help="each pairing from both ends")
    tour.add_argument(
        "--workers", type=positive_int, default=WORKERS, help="processes (default: one per core)"
    )
    tour.add_argument("--duration", type=seconds, help="match length in seconds (default 600)")
    tour.add_argument("--rules", metavar="FILE", help="match file for every match")
    tour.add_argument("--json", action="store_true", help="print matches and standings as JSON")
    tour.add_argument("--out", metavar="DIR", help="write matches.csv, standings and match JSON")
    add_set_option(tour, "a team's name or file name")
    tour.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    from teamplay.apps import results as r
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
    fixture_list = t.fixtures(paths, args.seeds, args.both_sides, rules, sets)
    backend = t.LocalPool(args.workers)
    started = time.perf_counter()
    if args.quiet or args.json:
        results = t.run(fixture_list, backend)
    else:
        with progress_bar(total=len(fixture_list), unit="match", leave=False) as bar:

            def progress(played):
                bar.set_postfix_str(
                    f"{played.home_team} {played.home_goals}:{played.away_goals} {played.away_team}"
                )
                bar.update(1)

            results = t.run(fixture_list, backend, progress)
    wall = time.perf_counter() - started
    table = r.standings(results)
    if args.out:
        t.write_results(Path(args.out), results, table)
    if args.json:
        matches = [played.result | {"seed": played.fixture.seed} for played in results]
        print(json.dumps({"matches": matches, "standings": [s.as_dict() for s in table]}))
        return EXIT_OK
    print(r.format_table(r.cross_table(results, names)))
    print()
    print(r.format_table(r.standings_rows(table)))
    print(f"\n{count(len(results), 'match')} in {wall:.1f} s with {count(args.workers, 'worker')}")
    if args.out:
        print(f"results written to {args.out}")
    return EXIT_OK
