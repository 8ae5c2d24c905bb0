"""`teamplay lint PATH...`: check strategy files (and scenario files, `*.scenario.yaml`, and
match files, `*.rules.yaml`) and report every problem."""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from teamplay.util.errors import MatchFileError, Place, SourceError, TeamplayError
from teamplay.util.terminal import printable

from .common import EXIT_FINDINGS, EXIT_OK, EXIT_USAGE, count

if TYPE_CHECKING:
    from teamplay.dsl.check import Checked
    from teamplay.dsl.diagnostics import Diagnostic


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    lint = commands.add_parser(
        "lint", help="check strategy, scenario and match files and report every problem"
    )
    lint.add_argument(
        "paths",
        nargs="+",
        metavar="PATH",
        help="strategy, scenario (*.scenario.yaml) or match (*.rules.yaml) files, or folders",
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
    seen: set[Diagnostic] = set()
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
                print(printable(render(d, checked.sources), lines=True))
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

    def __init__(self, diagnostics: list[Diagnostic], sources: Mapping[str, str]) -> None:
        self.diagnostics = diagnostics
        self.sources = sources


def _check(path: Path, check_strategy: Callable[[Path], Checked]) -> _Checked:
    from teamplay.apps.scenarios import check_file as check_scenarios
    from teamplay.apps.scenarios import is_scenario_file

    if is_scenario_file(path):
        checked = check_scenarios(path)
        return _Checked(checked.diagnostics, checked.sources)
    if path.name.endswith(MATCH_SUFFIXES):
        return _check_match_file(path)
    strategy = check_strategy(path)
    return _Checked(strategy.diagnostics, strategy.strategy.sources)


MATCH_SUFFIXES = (".rules.yaml", ".rules.yml")  # match files: rules and faults (`--rules`)


def _check_match_file(path: Path) -> _Checked:
    """A match file checked as `match --rules` reads it: TP001 when it cannot be read, TP002
    when it is not a mapping, and TP113 at each rule or fault it cannot take."""
    from teamplay.dsl.diagnostics import diagnostic
    from teamplay.dsl.nodes import Span
    from teamplay.engine.rules import match_setup
    from teamplay.util.yamlsource import YamlMap, load_yaml, read_text

    name = str(path)
    start = Place(name, 1, 1)
    try:
        text = read_text(path)
        data = load_yaml(text, name)
    except SourceError as exc:
        at = Span.at(exc.place or Place(name))
        return _Checked([diagnostic("TP001", exc.message, at, getattr(exc, "hint", None))], {})
    found = []
    if data is not None and not isinstance(data, YamlMap):
        message = "a match file is a mapping of rule names to values (and `faults`)"
        found.append(diagnostic("TP002", message, Span.at(start)))
    elif data is not None:
        try:
            match_setup(data)
        except MatchFileError as exc:
            for problem in exc.problems:
                found.append(diagnostic("TP113", problem.message, Span.at(problem.place or start)))
    return _Checked(found, {name: text})
