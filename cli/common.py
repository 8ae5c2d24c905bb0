"""What every command shares: argument types, exit codes, the progress bar, plural words."""

from __future__ import annotations

import argparse
import os
import sys
from typing import Any, NoReturn

EXIT_OK, EXIT_FINDINGS, EXIT_USAGE = 0, 1, 2
WORKERS = os.cpu_count() or 1


class UsageError(Exception):
    """Raised by the parser for a bad command line; `main` prints it as one line, exit 2."""


class Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # argparse's own usage errors: one line
        self.print_usage(sys.stderr)
        raise UsageError(message)


def seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be more than 0 seconds, got {text}")
    return value


def seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more, got {value}")
    return value


def positive_int(text: str) -> int:
    value = seed(text)
    if value < 1:
        raise argparse.ArgumentTypeError("must be 1 or more")
    return value


def count(n: int, word: str) -> str:
    """`1 goal`, `2 goals`, `3 matches`."""
    if n == 1:
        return f"1 {word}"
    return f"{n} {word}es" if word.endswith(("s", "sh", "ch", "x")) else f"{n} {word}s"


def say(text: str) -> None:
    print(text, file=sys.stderr)


def progress_bar(**options: Any):
    """A tqdm progress bar on stderr."""
    from tqdm import tqdm

    return tqdm(file=sys.stderr, **options)
