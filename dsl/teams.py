"""Team files by name: the shipped strategies, and specs such as `market-ql-grid=MODEL.npz`."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from teamplay.util.errors import Place, TeamplayError
from teamplay.util.files import find_file, shipped_files

from .pipeline import Overrides, compile_file
from .runtime.team import CompiledTeam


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
    from .load import load_strategy

    path, _ = _resolve_spec(spec)
    return set(load_strategy(path)[0].params)
