"""A scenario file as the loader reads it: frozen nodes with the places of what they say."""

from __future__ import annotations

from dataclasses import dataclass, field

from teamplay.dsl.nodes import Span
from teamplay.dsl.strategy import Formula
from teamplay.engine.rules import Fault, Rules

KINDS = ("eventually", "always", "never", "at_end")


@dataclass(frozen=True)
class Placement:
    """A robot or the ball put somewhere before play, as if the team under test attacked east
    (turned 180° when it plays from the east end); heading 0 faces the opponents' goal."""

    x: float
    y: float
    span: Span
    heading: float | None = None  # a robot's; None: facing the opponents' goal
    vx: float = 0.0  # the ball's velocity
    vy: float = 0.0


@dataclass(frozen=True)
class Expectation:
    """What must hold: `eventually` (within `within` s), `always` or `never` (between `after`
    and `until`), or `at_end`, of a formula over the true state of the field."""

    kind: str
    formula: Formula
    span: Span
    within: float | None = None
    after: float = 0.0
    until: float | None = None

    def describe(self) -> str:
        window = ""
        if self.kind == "eventually" and self.within is not None:
            window = f" within {self.within:g} s"
        elif self.kind in ("always", "never") and (self.after or self.until is not None):
            window = f" from {self.after:g} s" + (
                f" to {self.until:g} s" if self.until is not None else ""
            )
        word = "at the end" if self.kind == "at_end" else self.kind
        return f"{word}{window}: {self.formula.text}"


@dataclass(frozen=True)
class Scenario:
    """One situation to play and what the team under test should do in it."""

    name: str
    path: str
    span: Span
    team: str  # a strategy file or a shipped name, as written
    opponent: str
    side: str = "west"
    team_set: tuple[tuple[str, float], ...] = ()
    opponent_set: tuple[tuple[str, float], ...] = ()
    rules: Rules = field(default_factory=Rules)
    faults: tuple[Fault, ...] = ()
    ball: Placement | None = None
    home: tuple[tuple[int, Placement], ...] = ()  # the team under test's robots, by player
    away: tuple[tuple[int, Placement], ...] = ()
    seeds: tuple[int, ...] = (1,)
    rate: float = 1.0  # the share of the seeds in which every expectation must hold
    each_seed: bool = False  # a test item per seed (pytest)
    expect: tuple[Expectation, ...] = ()
    doc: str = ""
    roles: tuple[str, ...] = ()  # the team under test's roles (role names in formulas)
    places: tuple[tuple[str, Span], ...] = ()  # where `team`, `opponent` are written

    @property
    def line(self) -> int:
        return self.span.line
