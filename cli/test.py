"""`teamplay test PATH...`: play scenario files and say which expectations held."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from teamplay.util.errors import OutputError, TeamplayError
from teamplay.util.files import check_output_folder
from teamplay.util.stopping import exit_status, stop_word
from teamplay.util.terminal import printable

from .common import EXIT_FINDINGS, EXIT_OK, EXIT_USAGE, WORKERS, bounded, count, say

if TYPE_CHECKING:
    from teamplay.apps.scenarios.runner import Outcome


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    test = commands.add_parser(
        "test",
        help="play scenario files (*.scenario.yaml) and check their expectations",
        description="Play every scenario of the files (folders are searched for "
        "*.scenario.yaml) over its seeds and check what it expects of the team under test. "
        "Exit 0 when every scenario passes, 1 when one fails (with what failed, when, the "
        "values involved and a replay of the failing run), 2 for a file that does not check. "
        "The outcome is the same whatever the number of workers. pytest collects the same files "
        "(docs/testing.md).",
    )
    test.add_argument("paths", nargs="+", metavar="PATH", help="scenario files or folders")
    test.add_argument("-k", dest="keyword", help="only scenarios whose name contains this")
    test.add_argument("--workers", type=bounded("workers"), default=WORKERS, help="processes")
    test.add_argument("--format", choices=("text", "json"), default="text")
    test.add_argument(
        "--failures",
        metavar="DIR",
        help="where replays of failing runs go (default teamplay-failures/); checked before "
        "anything is played when given",
    )


def scenario_files(paths: list[str]) -> list[Path]:
    from teamplay.apps.scenarios import is_scenario_file

    files: list[Path] = []
    for spec in paths:
        path = Path(spec)
        if path.is_dir():
            files += sorted(p for p in path.rglob("*.scenario.yaml"))
        elif path.is_file() and is_scenario_file(path):
            files.append(path)
        elif path.is_file():
            raise TeamplayError(f"{spec} is not a scenario file (*.scenario.yaml)")
        else:
            raise TeamplayError(f"no such file or folder: {spec}")
    if not files:
        raise TeamplayError(f"no scenario files (*.scenario.yaml) under {' '.join(paths)}")
    return files


def run(args: argparse.Namespace) -> int:
    from teamplay.apps.scenarios import check_file, report, summary_line
    from teamplay.apps.scenarios.runner import record_failures, run_many
    from teamplay.dsl.diagnostics import render

    scenarios = []
    bad = False
    for path in scenario_files(args.paths):
        checked = check_file(path)
        for d in checked.diagnostics:
            print(printable(render(d, checked.sources), lines=True))
        bad |= not checked.ok
        scenarios += [s for s in checked.scenarios if not args.keyword or args.keyword in s.name]
    if bad:
        print("the scenario files have errors: nothing was played")
        return EXIT_USAGE
    folder = Path(args.failures or "teamplay-failures")
    if args.failures:  # (the default is only written to when a scenario fails)
        check_output_folder(folder, "the replays of failing runs")
    try:
        outcomes = run_many(scenarios, args.workers)
    except KeyboardInterrupt as stop:
        say(f"teamplay: {stop_word(stop)}; no outcome kept (run the same command again)")
        return exit_status(stop)
    failed = [o for o in outcomes if not o.passed]
    unwritten = None
    try:
        record_failures(failed, folder)
    except OutputError as exc:  # the outcomes are shown all the same, then the error
        unwritten = exc
    if args.format == "json":
        print(json.dumps([_as_dict(o) for o in outcomes], indent=2))
        if unwritten is not None:
            raise unwritten
        return EXIT_FINDINGS if failed else EXIT_OK
    for outcome in outcomes:
        print(printable(summary_line(outcome)))
    for outcome in failed:
        print()
        print(printable(report(outcome), lines=True))
    passed = len(outcomes) - len(failed)
    print(f"\n{count(len(outcomes), 'scenario')}: {passed} passed, {len(failed)} failed")
    if unwritten is not None:
        raise unwritten
    return EXIT_FINDINGS if failed else EXIT_OK


def _as_dict(outcome: Outcome) -> dict[str, Any]:
    s = outcome.scenario
    return {
        "file": s.path,
        "line": s.line,
        "name": s.name,
        "passed": outcome.passed,
        "rate": outcome.rate,
        "needs": s.rate,
        "seeds": [
            {
                "seed": seed.seed,
                "passed": seed.passed,
                "goals": list(seed.goals),
                "replay": seed.replay,
                "failed": [
                    {"expectation": v.expectation.describe(), "at": v.at}
                    for v in seed.verdicts
                    if not v.held
                ],
            }
            for seed in outcome.seeds
        ],
    }
