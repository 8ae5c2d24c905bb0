"""Team files by name: the shipped strategies (`shipped.py`), and specs such as
`market-ql-grid=MODEL.npz`, resolved and compiled."""

from __future__ import annotations

from pathlib import Path

from teamplay.util.errors import Place, TeamplayError

from .compiled import CompiledTeam
from .load import load_strategy
from .pipeline import Overrides, compile_file
from .shipped import find_strategy, shipped_teams, strategies_folder

__all__ = [
    "canonical_spec",
    "find_strategy",
    "resolve_team",
    "shipped_teams",
    "split_spec",
    "strategies_folder",
    "team_params",
]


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


def resolve_team(spec: str, overrides: Overrides = ()) -> CompiledTeam:
    """A path or a shipped name, optionally `=MODEL.npz` for a learning team's model, with
    some params set to other values (`--set`)."""
    path, model = _resolve_spec(spec)
    return compile_file(path, model=model, overrides=overrides)


def team_params(spec: str) -> set[str]:
    """The params a team file (with what it extends) defines."""
    path, _ = _resolve_spec(spec)
    return set(load_strategy(path)[0].params)
