"""From a file name or a shipped team's name to a playable team: load → check → compile."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from teamplay.util.errors import Place, StrategyError, TeamplayError
from teamplay.util.names import did_you_mean

from .checker import Checked, check
from .compiler import CompiledTeam, compile_strategy
from .diagnostics import ERROR, render
from .loader import load_strategy


def strategies_folder() -> Path:
    return Path(str(resources.files("teamplay.strategies")))


def shipped_teams() -> dict[str, Path]:
    """Every shipped team file by name (file stem); files under `base/` are building blocks."""
    folder = strategies_folder()
    return {p.stem: p for p in sorted(folder.glob("*.yaml"))}


def find_strategy(spec: str) -> Path:
    """A path to a strategy file, or the name of a shipped one."""
    path = Path(spec)
    if path.suffix in (".yaml", ".yml") or path.exists():
        if not path.exists():
            raise TeamplayError("no such strategy file", Place(spec))
        return path
    shipped = shipped_teams()
    if spec in shipped:
        return shipped[spec]
    close = did_you_mean(spec, shipped)
    hint = f"; {close}" if close else ""
    raise TeamplayError(
        f"no strategy file or shipped team named {spec!r}{hint} (shipped: {', '.join(shipped)})"
    )


def check_file(path: str | Path, team_size: int = 5) -> Checked:
    """Load and check; the result holds every diagnostic, sorted by position."""
    strategy, diagnostics = load_strategy(path)
    if any(d.code == "TP001" for d in diagnostics):
        return Checked(strategy, sorted(diagnostics, key=lambda d: d.sort_key()))
    checked = check(strategy, team_size)
    checked.diagnostics[:0] = diagnostics
    checked.diagnostics.sort(key=lambda d: d.sort_key())
    return checked


def compile_file(
    path: str | Path, team_size: int = 5, model: str | Path | None = None
) -> CompiledTeam:
    """Load, check and compile a strategy file; errors raise `StrategyError`.

    `model`: for a team with a `learn` step, the trained model to play with instead of the
    one its file names."""
    checked = check_file(path, team_size)
    errors = [d for d in checked.diagnostics if d.severity == ERROR]
    if errors:
        rendered = "\n".join(render(d, checked.strategy.sources) for d in errors)
        count = "1 error" if len(errors) == 1 else f"{len(errors)} errors"
        raise StrategyError(
            f"{path}: {count} (listed below; `teamplay lint {path}` shows warnings too)", rendered
        )
    return compile_strategy(checked, model)


def split_spec(spec: str) -> tuple[str, str | None]:
    """`TEAM=MODEL.npz` names a learning team and the model to play it with."""
    team, sep, model = spec.rpartition("=")
    if sep and team and model.endswith(".npz"):
        return team, model
    return spec, None


def _resolve_spec(spec: str) -> tuple[Path, str | None]:
    """The strategy file and the model file (if any) a spec names; both must exist."""
    name, model = split_spec(spec)
    path = find_strategy(name)
    if model is not None and not Path(model).exists():
        raise TeamplayError("no such model file", Place(model))
    return path, model


def canonical_spec(spec: str) -> str:
    """A team spec with the shipped name or path resolved: `PATH` or `PATH=MODEL.npz`."""
    path, model = _resolve_spec(spec)
    return str(path) if model is None else f"{path}={model}"


def resolve_team(spec: str) -> CompiledTeam:
    """A path or a shipped name, optionally `=MODEL.npz` for a learning team's model."""
    path, model = _resolve_spec(spec)
    return compile_file(path, model=model)
