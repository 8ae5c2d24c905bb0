"""The shipped team files by name: where they are and which one a name means (a leaf: it
imports nothing of the language)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from teamplay.util.errors import TeamplayError
from teamplay.util.files import find_file, shipped_files


def strategies_folder() -> Path:
    return Path(str(resources.files("teamplay.strategies")))


def shipped_teams() -> dict[str, Path]:
    """Every shipped team file by name (file stem); files under `base/` are building blocks."""
    return shipped_files("teamplay.strategies")


def find_strategy(spec: str) -> Path:
    """A path to a strategy file, or the name of a shipped team."""
    try:
        return find_file(spec, shipped_teams(), "strategy", "team")
    except OSError as exc:  # a name the system cannot look up (too long, say)
        shown = spec if len(spec) <= 40 else f"{spec[:30]}… ({len(spec)} characters)"
        raise TeamplayError(
            f"no strategy file or shipped team named {shown!r}: {exc.strerror}"
        ) from None
