"""The pytest plugin (registered by entry point, so no conftest is needed): every
`*.scenario.yaml` file is collected, one test per scenario (per seed with `each_seed: true`);
a failure says the scenario's file:line, the expectation, the seed, when it failed or the rate
it reached, the values involved, and where the replay (and viewer page) of the failing run is.
The `play` fixture is `teamplay.testing.play`."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest


def pytest_addoption(parser: Any) -> None:
    group = parser.getgroup("teamplay")
    group.addoption(
        "--teamplay-failures",
        default="teamplay-failures",
        help="folder for replays of failing scenario runs (default: teamplay-failures/)",
    )
    group.addoption(
        "--teamplay-workers", type=int, default=1, help="processes per scenario's seeds"
    )


def pytest_collect_file(file_path: Path, parent: Any) -> Any:
    if file_path.name.endswith(".scenario.yaml"):
        return ScenarioFile.from_parent(parent, path=file_path)
    return None


def pytest_collection_modifyitems(session: Any, config: Any, items: list[Any]) -> None:
    """Before anything is played: the folder for the replays of failing runs takes files (one
    line and a usage error if not), when a scenario is to be played."""
    from teamplay.util.errors import OutputError
    from teamplay.util.files import check_output_folder
    from teamplay.util.terminal import printable

    if not any(isinstance(item, ScenarioItem) for item in items):
        return
    try:
        check_output_folder(config.option.teamplay_failures, "the replays of failing runs")
    except OutputError as exc:
        raise pytest.UsageError(f"--teamplay-failures: {printable(exc)}") from None


def item_name(name: str) -> str:
    """A scenario's name as its test's name: shown escaped (`printable`), and with no `::`,
    which would split the test's node id (`a::b` is `a: :b`, selected by that id)."""
    from teamplay.util.terminal import printable

    shown = printable(name)
    while "::" in shown:
        shown = shown.replace("::", ": :")
    return shown


class ScenarioFailure(Exception):
    """A scenario did not hold; its message is the report."""


class ScenarioFile(pytest.File):
    def collect(self) -> Iterator[pytest.Item]:
        from teamplay.apps.scenarios import check_file
        from teamplay.dsl.diagnostics import render
        from teamplay.util.terminal import printable

        checked = check_file(self.path)
        if not checked.ok:
            text = "\n".join(render(d, checked.sources) for d in checked.diagnostics)
            text = printable(text, lines=True)
            yield BadFile.from_parent(self, name="(the file does not check)", text=text)
            return
        for scenario in checked.scenarios:
            if scenario.each_seed:
                for seed in scenario.seeds:
                    name = f"{item_name(scenario.name)} [seed {seed}]"
                    yield ScenarioItem.from_parent(
                        self, name=name, scenario=scenario, seeds=(seed,)
                    )
            else:
                yield ScenarioItem.from_parent(
                    self, name=item_name(scenario.name), scenario=scenario, seeds=None
                )


class BadFile(pytest.Item):
    def __init__(self, *, text: str, **kwargs: Any):
        super().__init__(**kwargs)
        self.text = text

    def runtest(self) -> None:
        raise ScenarioFailure(self.text)

    def repr_failure(self, excinfo: Any, style: Any = None) -> Any:
        return str(excinfo.value)

    def reportinfo(self) -> tuple[Any, int, str]:
        return self.path, 0, "scenario file"


class ScenarioItem(pytest.Item):
    def __init__(self, *, scenario: Any, seeds: Any, **kwargs: Any):
        super().__init__(**kwargs)
        self.scenario = scenario
        self.seeds = seeds

    def runtest(self) -> None:
        from teamplay.apps.scenarios import report
        from teamplay.apps.scenarios.runner import record_failures, run_many
        from teamplay.util.errors import OutputError
        from teamplay.util.terminal import printable

        options = self.config.option
        folder = Path(options.teamplay_failures)
        seeds = None if self.seeds is None else {self.scenario.name: self.seeds}
        outcome = run_many([self.scenario], options.teamplay_workers, None, seeds)[0]
        if outcome.passed:
            return
        unwritten = ""
        try:
            record_failures([outcome], folder)
        except OutputError as exc:  # (the folder changed since the start): said, not raised
            unwritten = f"\n{exc}"
        raise ScenarioFailure(printable(report(outcome) + unwritten, lines=True))

    def repr_failure(self, excinfo: Any, style: Any = None) -> Any:
        if isinstance(excinfo.value, ScenarioFailure):
            return str(excinfo.value)
        return super().repr_failure(excinfo)

    def reportinfo(self) -> tuple[Any, int, str]:
        return self.path, self.scenario.line - 1, f"scenario: {item_name(self.scenario.name)}"


@pytest.fixture
def play() -> Any:
    """`teamplay.testing.play`: play a situation and read what happened."""
    from teamplay.testing import play as play_situation

    return play_situation
