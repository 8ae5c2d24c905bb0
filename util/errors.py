"""Errors of teamplay. Every error a user can cause is a `TeamplayError` and carries its place."""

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
    """Raised when a YAML file cannot be read or is not well-formed (encoding, syntax, limits)."""


class MatchFileError(TeamplayError):
    """Raised when a match file names an unknown rule or gives a rule a value it cannot take."""


class ReplayError(TeamplayError):
    """Raised when a replay file is missing, truncated or not in the teamplay replay format."""


class ControllerError(TeamplayError):
    """Raised when a controller returns something that is not a command, or fails while stepping."""
