"""Every error a user can cause, in one small hierarchy; each carries the place it is about.

A `TeamplayError` is rendered as one line (`path:line:column: message`) and makes the command
line exit 2; nothing below it is a traceback a user should see.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Place:
    """Where something is in a user's file: path, 1-based line and column (0 when unknown)."""

    path: str
    line: int = 0
    column: int = 0

    def __str__(self) -> str:
        if self.line:
            return f"{self.path}:{self.line}:{self.column}"
        return self.path


class TeamplayError(Exception):
    """Raised when user input (a file, a name, an option) cannot be used; rendered as one line."""

    def __init__(self, message: str, place: Place | None = None):
        super().__init__(message)
        self.message = message
        self.place = place

    def __str__(self) -> str:
        if self.place is None:
            return self.message
        return f"{self.place}: {self.message}"


class SourceError(TeamplayError):
    """Raised when a YAML file cannot be read or is not well-formed (encoding, syntax, limits);
    `hint` says what to do about it, when there is something to say."""

    def __init__(self, message: str, place: Place | None = None, hint: str | None = None):
        super().__init__(message, place)
        self.hint = hint

    def __str__(self) -> str:
        text = super().__str__()
        return text if self.hint is None else f"{text} ({self.hint})"


class MatchFileError(TeamplayError):
    """Raised when a match file names an unknown rule or gives a rule a value it cannot take;
    `problems` holds every one the file has (the command line prints a line each)."""

    def __init__(self, message: str, place: Place | None = None):
        super().__init__(message, place)
        self.problems: list[TeamplayError] = [self]

    @classmethod
    def of(cls, problems: list[MatchFileError]) -> MatchFileError:
        error = problems[0]
        error.problems = list(problems)
        return error


class ReplayError(TeamplayError):
    """Raised when a replay file is missing, truncated or not in the teamplay replay format."""


class ControllerError(TeamplayError):
    """Raised when a controller returns something that is not a command, or fails while stepping."""


class StrategyError(TeamplayError):
    """Raised when a strategy file with errors is played; carries the rendered diagnostics."""

    def __init__(self, message: str, rendered: str = "", place: Place | None = None):
        super().__init__(message, place)
        self.rendered = rendered

    def __str__(self) -> str:
        head = super().__str__()
        return f"{head}\n{self.rendered}" if self.rendered else head


class CompileError(TeamplayError):
    """Raised when a strategy cannot be made playable: errors, a base file, a missing model."""


class StrategyRuntimeError(TeamplayError):
    """Raised when a compiled formula fails while a match is played (names the file and line)."""


class ModelError(TeamplayError):
    """Raised when a model file cannot be read or does not fit the learner that loads it."""


class TrainingError(TeamplayError):
    """Raised when a training run cannot start or resume as asked."""


class OutputError(TeamplayError):
    """Raised when an output cannot be written (a missing or read-only folder, a folder where a
    file is meant, a name too long, a full disk); the message says what was kept, and where.

    The whole text is the message (no place), so that it crosses from a worker process intact."""


class ExperimentError(TeamplayError):
    """Raised when an experiment file cannot be read or names something that does not exist."""


class OptionError(TeamplayError, ValueError):
    """A bad option given from Python (the environment's, `teamplay.testing.play`'s): says
    which option, what it takes and what it got."""
