"""`teamplay lint PATH...`: check strategy files (and scenario files, `*.scenario.yaml`) and
report every problem."""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path

from teamplay.util.errors import TeamplayError

from .common import EXIT_FINDINGS, EXIT_OK, EXIT_USAGE, count


def register(commands) -> None:
    lint = commands.add_parser(
        "lint", help="check strategy and scenario files and report every problem"
    )
    lint.add_argument(
        "paths", nargs="+", metavar="PATH", help="strategy or scenario files, or folders"
    )
    lint.add_argument("--format", choices=("text", "json"), default="text")
    lint.add_argument("--no-warnings", action="store_true", help="report errors only")


def targets(paths: Sequence[str]) -> list[Path]:
    """The files to lint: files as given, folders searched for *.yaml, shipped names found."""
    from teamplay.dsl.teams import find_strategy

    files: list[Path] = []
    for spec in paths:
        path = Path(spec)
        if path.is_dir():
            found = sorted(p for p in path.rglob("*.y*ml") if p.suffix in (".yaml", ".yml"))
            files.extend(found)
        elif path.exists():
            files.append(path)
        else:
            files.append(find_strategy(spec))
    return files


def run(args: argparse.Namespace) -> int:
    from teamplay.dsl.diagnostics import ERROR, render
    from teamplay.dsl.pipeline import check_file

    files = targets(args.paths)
    if not files:
        raise TeamplayError(f"no strategy files (*.yaml) under {' '.join(args.paths)}")
    results = []
    seen: set = set()
    unreadable = False
    for path in files:
        checked = _check(path, check_file)
        diagnostics = []
        for d in checked.diagnostics:
            if args.no_warnings and d.severity != ERROR:
                continue
            if d in seen:  # a base file's problem, already reported for the base itself
                continue
            seen.add(d)
            diagnostics.append(d)
        unreadable |= any(d.code == "TP001" for d in diagnostics)
        results.append((path, checked, diagnostics))
    errors = sum(d.severity == ERROR for _, _, ds in results for d in ds)
    warnings = sum(d.severity != ERROR for _, _, ds in results for d in ds)
    if args.format == "json":
        print(
            json.dumps(
                {
                    "files": [str(p) for p, _, _ in results],
                    "errors": errors,
                    "warnings": warnings,
                    "diagnostics": [d.as_dict() for _, _, ds in results for d in ds],
                },
                indent=2,
            )
        )
    else:
        for _, checked, diagnostics in results:
            for d in diagnostics:
                print(render(d, checked.sources))
        files_text = count(len(results), "file")
        if errors or warnings:
            print(f"{files_text}: {count(errors, 'error')}, {count(warnings, 'warning')}")
        else:
            print(f"{files_text} checked: no problems")
    if unreadable and errors == sum(d.code == "TP001" for _, _, ds in results for d in ds):
        return EXIT_USAGE  # nothing but unreadable input
    return EXIT_FINDINGS if errors else EXIT_OK


class _Checked:
    """A checked file of either kind: its diagnostics and the sources to quote."""

    def __init__(self, diagnostics, sources):
        self.diagnostics = diagnostics
        self.sources = sources


def _check(path: Path, check_strategy) -> _Checked:
    from teamplay.apps.scenarios import check_file as check_scenarios
    from teamplay.apps.scenarios import is_scenario_file

    if is_scenario_file(path):
        checked = check_scenarios(path)
        return _Checked(checked.diagnostics, checked.sources)
    strategy = check_strategy(path)
    return _Checked(strategy.diagnostics, strategy.strategy.sources)
