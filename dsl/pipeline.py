"""The language's pipeline in plain sight: load → parse → check → compile.

`check_file` loads a strategy file (the loader parses every formula) and checks it;
`compile_file` also compiles it into a playable team, or raises with every error rendered.
"""

from __future__ import annotations

from pathlib import Path

from teamplay.util.errors import StrategyError

from .check import DEFAULT_TEAM_SIZE, Checked, check
from .diagnostics import ERROR, render
from .load import load_strategy
from .runtime.team import CompiledTeam


def check_file(path: str | Path, team_size: int = DEFAULT_TEAM_SIZE) -> Checked:
    """Load and check; the result holds every diagnostic, sorted by position."""
    strategy, diagnostics = load_strategy(path)
    if any(d.code == "TP001" for d in diagnostics):
        return Checked(strategy, sorted(diagnostics, key=lambda d: d.sort_key()))
    checked = check(strategy, team_size)
    checked.diagnostics[:0] = diagnostics
    checked.diagnostics.sort(key=lambda d: d.sort_key())
    return checked


def compile_file(
    path: str | Path, team_size: int = DEFAULT_TEAM_SIZE, model: str | Path | None = None
) -> CompiledTeam:
    """Load, check and compile a strategy file (a path, or a shipped team's name); errors raise
    `StrategyError` with every one rendered.

    `model`: for a team with a `learn` step, the trained model to play with instead of the
    one its file names."""
    from .teams import find_strategy

    if not Path(path).exists():
        path = find_strategy(str(path))
    checked = check_file(path, team_size)
    errors = [d for d in checked.diagnostics if d.severity == ERROR]
    if errors:
        rendered = "\n".join(render(d, checked.strategy.sources) for d in errors)
        count = "1 error" if len(errors) == 1 else f"{len(errors)} errors"
        raise StrategyError(
            f"{path}: {count} (listed below; `teamplay lint {path}` shows warnings too)", rendered
        )
    return CompiledTeam(checked, model)
