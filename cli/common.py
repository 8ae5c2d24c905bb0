"""What every command shares: argument types, exit codes, the progress bar, plural words."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, NoReturn

from teamplay.util.terminal import printable

EXIT_OK, EXIT_FINDINGS, EXIT_USAGE = 0, 1, 2
INF = float("inf")
WORKERS = os.cpu_count() or 1

if TYPE_CHECKING:
    from tqdm import tqdm


class UsageError(Exception):
    """Raised by the parser for a bad command line; `main` prints it as one line, exit 2."""


class Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # argparse's own usage errors: one line
        self.print_usage(sys.stderr)
        raise UsageError(message)


def seconds(text: str) -> float:
    """A match's length (`--duration`): a number in the range of the rule `duration`."""
    from teamplay.engine.rules import RANGES

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    allowed = RANGES["duration"]
    if not allowed.contains(value):
        raise argparse.ArgumentTypeError(
            f"must be more than 0 and at most {allowed.high:g} seconds, got {text}"
        )
    return value


def _whole(text: str) -> int:
    digits = len(text.strip().lstrip("+-"))
    if digits > 30:  # (refused before a long conversion)
        raise argparse.ArgumentTypeError(f"must be at most 30 digits long, got {digits}")
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None


def bounded(name: str) -> Callable[[str], int]:
    """The argument type of a whole-number option in the range `OPTION_RANGES[name]`
    (engine/rules.py: with the rules' ranges, in docs/engine.md)."""
    from teamplay.engine.rules import OPTION_RANGES

    allowed = OPTION_RANGES[name]

    def parse(text: str) -> int:
        value = _whole(text)
        if not allowed.contains(value):
            low, high = int(allowed.low), int(allowed.high)
            raise argparse.ArgumentTypeError(f"must be {low} to {high:,}, got {value}")
        return value

    parse.__name__ = name  # (argparse names the type in its messages)
    return parse


def seed(text: str) -> int:
    """A random seed: a whole number from 0 to 2**53 - 1 (`OPTION_RANGES["seed"]`)."""
    return bounded("seed")(text)


def positive_int(text: str) -> int:
    value = _whole(text)
    if value < 1:
        raise argparse.ArgumentTypeError("must be 1 or more")
    return value


def count(n: int, word: str) -> str:
    """`1 goal`, `2 goals`, `3 matches`."""
    if n == 1:
        return f"1 {word}"
    return f"{n} {word}es" if word.endswith(("s", "sh", "ch", "x")) else f"{n} {word}s"


def say(text: str) -> None:
    """A line for the user on stderr (names in it shown escaped, `printable`)."""
    print(printable(text, lines=True), file=sys.stderr)


def progress_bar(**options: Any) -> tqdm[NoReturn]:
    """A tqdm progress bar on stderr (its description shown escaped: it may name a team)."""
    from tqdm import tqdm

    if "desc" in options:
        options["desc"] = printable(options["desc"])
    return tqdm(file=sys.stderr, **options)


def setting(text: str) -> tuple[str | None, str, float]:
    """`--set [TEAM.]NAME=VALUE`: (the team it is for, or None; the param; its value)."""
    target, _, value = text.partition("=")
    team, _, name = target.rpartition(".")
    try:
        number = float(value)
    except ValueError:
        number = float("nan")
    if "=" not in text or not name.isidentifier() or number != number or abs(number) == INF:
        raise argparse.ArgumentTypeError(
            f"expected NAME=NUMBER or TEAM.NAME=NUMBER (such as mu3=6 or home.mu3=6), got {text!r}"
        )
    return (team or None), name, number


def add_set_option(parser: argparse.ArgumentParser, teams: str) -> None:
    parser.add_argument(
        "--set",
        action="append",
        type=setting,
        default=[],
        metavar="[TEAM.]NAME=VALUE",
        help=f"play with a param set to another value (repeatable); TEAM is {teams}; without "
        "it, every team that has the param",
    )


def overrides(
    sets: list[tuple[str | None, str, float]], teams: dict[str, tuple[str, set[str]]]
) -> dict[str, tuple[tuple[str, float], ...]]:
    """The `--set` values for each team: `teams` maps a key (home, away, or a spec) to the
    team's spec and the names that address it (home, away, its file or shipped name). A team
    or a param that no team has is an error."""
    from teamplay.dsl.teams import team_params
    from teamplay.util.errors import TeamplayError
    from teamplay.util.names import did_you_mean

    out: dict[str, list[tuple[str, float]]] = {key: [] for key in teams}
    known = sorted({name for _, names in teams.values() for name in names})
    for team, name, value in sets:
        if team is not None:
            keys = [key for key, (_, names) in teams.items() if team in names]
            if not keys:
                hint = did_you_mean(team, known) or f"the teams are {', '.join(known)}"
                raise TeamplayError(f"--set {team}.{name}: no team is called `{team}`; {hint}")
            missing = [teams[k][0] for k in keys if name not in team_params(teams[k][0])]
            if missing:
                raise TeamplayError(f"--set {team}.{name}: {missing[0]} has no param `{name}`")
        else:
            keys = [key for key, (spec, _) in teams.items() if name in team_params(spec)]
            if not keys:
                raise TeamplayError(f"--set {name}={value:g}: no team here has a param `{name}`")
        for key in keys:
            out[key].append((name, value))
    return {key: tuple(values) for key, values in out.items()}
