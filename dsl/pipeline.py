"""The language's pipeline in plain sight: load → parse → check → compile.

`check_file` loads a strategy file (the loader parses every formula) and checks it;
`compile_file` also compiles it into a playable team, or raises with every error rendered.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from teamplay.util.errors import StrategyError, TeamplayError
from teamplay.util.names import did_you_mean

from .check import DEFAULT_TEAM_SIZE, Checked, check
from .compiled import CompiledTeam
from .diagnostics import ERROR, render
from .load import load_strategy
from .shipped import find_strategy
from .strategy import Strategy

Overrides = tuple[tuple[str, float], ...]  # (param, value), as `--set NAME=VALUE` gives them


def check_file(
    path: str | Path, team_size: int = DEFAULT_TEAM_SIZE, overrides: Overrides = ()
) -> Checked:
    """Load and check; the result holds every diagnostic, sorted by position. `overrides` set
    params to other values (each must be a param of the file, and within its range)."""
    strategy, diagnostics = load_strategy(path)
    if any(d.code == "TP001" for d in diagnostics):
        return Checked(strategy, sorted(diagnostics, key=lambda d: d.sort_key()))
    if overrides:
        strategy = with_params(strategy, overrides)
    checked = check(strategy, team_size)
    checked.diagnostics[:0] = diagnostics
    checked.diagnostics.sort(key=lambda d: d.sort_key())
    return checked


def with_params(strategy: Strategy, overrides: Overrides) -> Strategy:
    """The strategy with some params set to other values; a name that is not a param, or a
    value outside the param's range, is an error (one line: the command line said it)."""
    params = dict(strategy.params)
    for name, value in overrides:
        param = params.get(name)
        if param is None:
            hint = did_you_mean(name, params) or f"its params: {', '.join(params) or 'none'}"
            raise TeamplayError(
                f"--set {name}={value:g}: {strategy.path} has no param `{name}`; {hint}"
            )
        if param.range is not None and not param.range[0] <= value <= param.range[1]:
            low, high = param.range
            raise TeamplayError(
                f"--set {name}={value:g}: outside the range [{low:g}, {high:g}] that "
                f"{strategy.path} gives `{name}`"
            )
        params[name] = replace(param, value=float(value))
    return replace(strategy, params=params)


def compile_file(
    path: str | Path,
    team_size: int = DEFAULT_TEAM_SIZE,
    model: str | Path | None = None,
    overrides: Overrides = (),
) -> CompiledTeam:
    """Load, check and compile a strategy file (a path, or a shipped team's name); errors raise
    `StrategyError` with every one rendered.

    `model`: for a team with a `learn` step, the trained model to play with instead of the
    one its file names."""
    if not Path(path).exists():
        path = find_strategy(str(path))
    checked = check_file(path, team_size, overrides)
    errors = [d for d in checked.diagnostics if d.severity == ERROR]
    if errors:
        rendered = "\n".join(render(d, checked.strategy.sources) for d in errors)
        count = "1 error" if len(errors) == 1 else f"{len(errors)} errors"
        raise StrategyError(
            f"{path}: {count} (listed below; `teamplay lint {path}` shows warnings too)", rendered
        )
    return CompiledTeam(checked, model)
