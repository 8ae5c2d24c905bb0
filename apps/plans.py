"""An experiment as data: what its file says (`Experiment`, `Published`), how the command runs
it (`Options`) and both together (`Plan`), which the runner (`experiments.py`) and the report
(`report.py`) both read; neither imports the other's half back."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from teamplay.dsl.teams import find_strategy
from teamplay.engine.rules import Rules


@dataclass(frozen=True)
class Published:
    """Figures from the publication an experiment reproduces, printed beside ours."""

    source: str = ""
    table: dict[str, tuple[int, ...]] = field(default_factory=dict)  # P W D L GF GA by opponent
    cells: tuple[tuple[float, ...], ...] = ()
    labels: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Experiment:
    """What an experiment file says (see the module docstring)."""

    path: str
    name: str
    description: str
    seed: int
    train: tuple[str, ...]  # teams to train
    train_against: tuple[str, ...]
    train_matches: int
    team: str  # the team evaluated
    against: tuple[str, ...]
    matches: int  # per opponent
    cells: bool
    published: Published


@dataclass(frozen=True)
class Options:
    """How to run an experiment; None keeps the experiment file's value."""

    out: Path
    spec: str = "paper"  # the experiment as the command named it, for the report
    train_matches: int | None = None
    matches: int | None = None
    seed: int | None = None
    workers: int = 2
    duration: float | None = None
    shipped_models: bool = False


@dataclass(frozen=True)
class Plan:
    """An experiment with the command line's overrides applied."""

    experiment: Experiment
    options: Options
    seed: int
    train_matches: int
    matches: int
    rules: Rules

    @classmethod
    def of(cls, experiment: Experiment, options: Options) -> Plan:
        rules = Rules() if options.duration is None else Rules(duration=options.duration)
        return cls(
            experiment,
            options,
            experiment.seed if options.seed is None else options.seed,
            options.train_matches or experiment.train_matches,
            options.matches or experiment.matches,
            rules,
        )


def spec_with_model(name: str, models: dict[str, Path]) -> str:
    path = str(find_strategy(name))
    return f"{path}={models[name]}" if name in models else path
