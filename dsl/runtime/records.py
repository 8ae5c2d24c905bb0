"""The decision records an assign step writes into the trace: one named, typed record per kind.

A record is a frozen dataclass; in the trace it is the object of its fields, in order
(`{"step": 0, "winners": [2], ...}`): `encode` gives that form, and the auction, which runs
every step for every robot, builds it directly with `encoded` from the same field names (its
C twin is handed them: `FIELDS`), so that the match compares and writes plain mappings.
`dsl/trace.py` reads the trace back into these types, checked field by field against the
shapes given here, for `teamplay trace`, the viewer and the Python API. Numbers that are keys,
costs or distances are thousandths (`milli`: an int, None for an infinite one).

Each kind of assign step names its record in its registry entry (`dsl/kinds/`); `player`,
`rest` and `learn` steps rank nothing and write none.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field, fields
from typing import Any, Final

Milli = int | None  # thousandths; None: infinite or unknown

# the shape of a field, as the reader checks it (dsl/trace.py)
STEP: Final = "step"  # an index into the team's assign steps
PLAYER: Final = "player"  # a player number, or -1 for none
PLAYERS: Final = "players"  # player numbers
MILLI: Final = "milli"  # thousandths, or null
MILLIS: Final = "millis"  # a list of them
FLAG: Final = "flag"  # true or false
PAIRS: Final = "pairs"  # [[whole number, whole number], ...]


def _shape(kind: str, doc: str) -> dict[str, str]:
    return {"shape": kind, "doc": doc}


@dataclass(frozen=True, slots=True)
class RankedRecord:
    """What a `closest` or `lowest` step decided: the winners and their keys as this robot
    ranked them (a last winner's with the hysteresis margin off), the best robot that did not
    win and its key, this robot's own key, the last winners the margin favoured, the margin,
    and whether the keys were sensed distances to the fallback point (no teammate heard)."""

    step: int = field(metadata=_shape(STEP, "the step's index in `steps`"))
    winners: tuple[int, ...] = field(metadata=_shape(PLAYERS, "the winners' player numbers"))
    keys: tuple[Milli, ...] = field(metadata=_shape(MILLIS, "the winners' keys, in order"))
    rival: int = field(metadata=_shape(PLAYER, "the best robot that did not win (-1: none)"))
    rival_key: Milli = field(metadata=_shape(MILLI, "its key"))
    mine: Milli = field(metadata=_shape(MILLI, "this robot's own key"))
    held: tuple[int, ...] = field(metadata=_shape(PLAYERS, "last step's winners (the margin's)"))
    margin: Milli = field(metadata=_shape(MILLI, "the hysteresis margin"))
    sensed: bool = field(metadata=_shape(FLAG, "the keys were sensed distances (fallback)"))

    @property
    def outcome(self) -> tuple[int, ...]:
        """What the step gave: its winners."""
        return self.winners


@dataclass(frozen=True, slots=True)
class OptimalRecord:
    """What an `optimal` step decided: each role given, to whom, and this robot's costs."""

    step: int = field(metadata=_shape(STEP, "the step's index in `steps`"))
    given: tuple[tuple[int, int], ...] = field(
        metadata=_shape(PAIRS, "[role, player] of each role given (role: index into `roles`)")
    )
    costs: tuple[Milli, ...] = field(metadata=_shape(MILLIS, "this robot's cost of each role"))

    @property
    def outcome(self) -> tuple[tuple[int, int], ...]:
        """What the step gave: each role, to whom."""
        return self.given


@dataclass(frozen=True, slots=True)
class MatchRecord:
    """What a `match` step decided: each winner and the robot it was matched to, and this
    robot's distance to each target's point, by player number (null: not a target)."""

    step: int = field(metadata=_shape(STEP, "the step's index in `steps`"))
    pairs: tuple[tuple[int, int], ...] = field(
        metadata=_shape(PAIRS, "[player, target] of each winner, in player order")
    )
    distances: tuple[Milli, ...] = field(
        metadata=_shape(MILLIS, "this robot's distance to each target's point, by player number")
    )

    @property
    def outcome(self) -> tuple[tuple[int, int], ...]:
        """What the step gave: each winner with its target."""
        return self.pairs


StepRecord = RankedRecord | OptimalRecord | MatchRecord
RECORDS: tuple[type[StepRecord], ...] = (RankedRecord, OptimalRecord, MatchRecord)

Encoded = dict[str, Any]  # a record as the trace holds it: {field: value}, in field order


def names_of(record: type[StepRecord]) -> tuple[str, ...]:
    return tuple(f.name for f in fields(record))


FIELDS: dict[type[StepRecord], tuple[str, ...]] = {r: names_of(r) for r in RECORDS}


def encoded(record: type[StepRecord], values: Iterable[Any]) -> Encoded:
    """The trace's form of a record of this type with these values, in field order."""
    return dict(zip(FIELDS[record], values))


def encode(record: StepRecord) -> Encoded:
    """A record as the trace holds it."""
    return encoded(type(record), (getattr(record, name) for name in FIELDS[type(record)]))


def decoded(entry: Encoded) -> StepRecord:
    """A record the auction built (`encoded`), as its type; its field names say which."""
    for record, names in FIELDS.items():
        if tuple(entry) == names:
            return record(**entry)
    raise ValueError(f"no decision record has the fields {tuple(entry)}")
