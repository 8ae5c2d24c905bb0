"""The replay format, described once: each version's records as typed msgspec Structs, which
msgspec's validating decoder reads a line into (or refuses, saying the field).

`engine/replay.py` reads a file line by line through these types, so every reader (`trace`,
`view`, `render`, `teamplay.read_replay`, the environment) gets records the writer could have
written. A record is typed (`frame.ball`, `header.teams[0].roles`) and also reads as the JSON
mapping it came from (`frame["ball"]`, `frame.get("events", [])`, `"trace" in frame`), for code
written against the plain JSON. docs/engine.md lists the same fields (tests/engine/
test_replay_schema.py checks that the two agree); CHANGELOG.md says what changed between
versions.

Version 1: header (format, version, seed, home, away, rules, robots), one frame per step after
it (`step`, `t`, ...), events, the result line. Version 2: frame 0 is the kick-off formation,
frames lose `step`, the header gains `teams` (each team's description of its decisions) and a
frame gains `trace`: robot key -> that robot's changed decision record, kept here as raw JSON
(`msgspec.Raw`) for the language's trace reader to decode (`Replay.decisions()`). Version 3:
the same lines; each decision record's `why` entries are objects of named fields (the language's
record types, `teamplay.dsl.runtime.records`) where version 2 wrote positional lists.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Annotated, Any, Literal

import msgspec
from msgspec import UNSET, Meta, Raw, UnsetType

FORMAT = "teamplay-replay"

# bounds a value the writer could have written stays within (positions: `MAX_COORDINATE` of
# engine/rules.py, the farthest point a match file may name)
Coordinate = Annotated[float, Meta(ge=-1000.0, le=1000.0)]
Seconds = Annotated[float, Meta(ge=0.0, le=1e6)]
Whole = Annotated[int, Meta(ge=0, le=1_000_000)]
Player = Annotated[int, Meta(ge=0, le=10)]  # a team has at most 11 robots (engine/rules.py)
Seed = Annotated[int, Meta(ge=0)]  # (at most 2**64 - 1: msgspec reads no larger integer)
Side = Literal["west", "east"]
Point = Annotated[list[Coordinate], Meta(min_length=2, max_length=2)]
Pose = Annotated[list[Coordinate], Meta(min_length=3, max_length=3)]
Score = Annotated[list[Whole], Meta(min_length=2, max_length=2)]
Name = Annotated[str, Meta(max_length=4096)]
# a robot's place in the roster, as a frame's trace names it: ASCII digits, no leading zero
RobotKey = Annotated[str, Meta(pattern="^(0|[1-9][0-9]?)$")]


_NAMES: dict[type, dict[str, str]] = {}


class Record(msgspec.Struct, kw_only=True, forbid_unknown_fields=True, omit_defaults=True):
    """A record of the file, typed, that also reads as the JSON mapping it came from: an
    optional field the file left out is not `in` it, and `get` gives the default for it (the
    empty `events` and `trace` of a frame read as empty)."""

    @classmethod
    def _json_names(cls) -> dict[str, str]:
        """JSON name -> attribute (they differ where a name is a Python keyword: `from`)."""
        names = _NAMES.get(cls)
        if names is None:
            names = _NAMES[cls] = dict(zip(cls.__struct_encode_fields__, cls.__struct_fields__))
        return names

    def _value(self, key: str) -> Any:
        config = self.__struct_config__
        if key == config.tag_field and config.tag is not None:
            return config.tag
        attribute = self._json_names().get(key)
        if attribute is None:
            return UNSET
        return getattr(self, attribute)

    def __getitem__(self, key: str) -> Any:
        value = self._value(key)
        if value is UNSET:
            raise KeyError(key)
        return value

    def get(self, key: str, default: Any = None) -> Any:
        value = self._value(key)
        return default if value is UNSET else value

    def __contains__(self, key: object) -> bool:
        return isinstance(key, str) and self._value(key) is not UNSET

    def keys(self) -> list[str]:
        config = self.__struct_config__
        tag = [config.tag_field] if config.tag_field and config.tag is not None else []
        return tag + [k for k in self._json_names() if k in self]

    def __iter__(self) -> Iterator[str]:
        return iter(self.keys())

    def __len__(self) -> int:
        return len(self.keys())

    def items(self) -> list[tuple[str, Any]]:
        return [(k, self[k]) for k in self.keys()]

    def values(self) -> list[Any]:
        return [self[k] for k in self.keys()]

    def __or__(self, other: Mapping[str, Any]) -> dict[str, Any]:
        return {**self.to_json(), **other}

    def to_json(self) -> dict[str, Any]:
        """The record as the plain JSON mapping it was read from."""
        out: dict[str, Any] = msgspec.json.decode(msgspec.json.encode(self))
        return out


# what reads as a record: one of these, or the plain JSON mapping (a hand-made header)
JsonLike = Record | Mapping[str, Any]


# ------------------------------------------------------------------ the header


class Envelope(msgspec.Struct):
    """What line 1 says of itself, read before its version's header: checked by the reader
    (`format` first: a file that is not a replay is told so, whatever else it holds)."""

    format: Any = None
    version: Any = None


class RulesRecord(Record, kw_only=True, forbid_unknown_fields=False):
    """The match's rules (`engine.rules.Rules`, each field; the ranges are checked there). Rules
    added after format 1 take their default when a file lacks them; a rule this teamplay does
    not know is ignored."""

    field_length: float
    field_width: float
    goal_width: float
    goal_depth: float
    corner_centre: Annotated[list[float], Meta(min_length=2, max_length=2)]
    corner_radius: float
    robot_radius: float
    ball_radius: float
    robot_speed: float
    robot_turn_rate: float
    kick_speed: float
    kick_spot_radius: float
    kick_noise: float
    push_turn: float = 0.0
    ball_braking: float
    step: float
    duration: float
    noise: float
    message_loss: float
    free_ball_time: float
    free_ball_distance: float
    free_ball_clearance: float = 0.25
    free_ball_spot: str = "quarter"
    shot_clock: float
    first_kickoff: str
    kickoff_positions: Annotated[list[Point], Meta(min_length=1, max_length=11)]
    receiving_positions: Annotated[list[Point], Meta(min_length=1, max_length=11)]


class RobotEntry(Record):
    """One robot of the roster, in the order every frame lists them."""

    team: Name
    side: Side
    player: Player


class StepRecord(Record):
    """One assign step of a team, as its description in the header gives it."""

    kind: Name
    roles: list[Name]
    at: Name
    count: Annotated[int, Meta(ge=1, le=11)] | UnsetType = UNSET
    by: Name | list[Name] | UnsetType = UNSET
    to: Name | UnsetType = UNSET


Branch = tuple[Name, Name, Annotated[int, Meta(ge=0, le=10_000_000)]]  # [path, file, line]


class TeamRecord(Record):
    """A strategy file's description of its decisions, so its trace can be read."""

    team: Name
    file: Name
    roles: list[Name]
    steps: list[StepRecord]
    branches: list[Branch]
    learn: list[Name] | None = None
    broadcast: list[Name] = []


class HeaderV1(Record):
    """Line 1 of a version 1 file."""

    format: Literal["teamplay-replay"]
    version: Literal[1]
    seed: Seed
    home: Name
    away: Name
    rules: RulesRecord
    robots: Annotated[list[RobotEntry], Meta(min_length=1, max_length=22)]
    teams: tuple[None, None] = (None, None)  # (none: version 1 has no trace)


class HeaderV2(Record):
    """Line 1 of a version 2 file: version 1's and each team's description (null for a team
    that is not a strategy file, or a match recorded without its trace)."""

    format: Literal["teamplay-replay"]
    version: Literal[2]
    seed: Seed
    home: Name
    away: Name
    rules: RulesRecord
    robots: Annotated[list[RobotEntry], Meta(min_length=1, max_length=22)]
    teams: tuple[TeamRecord | None, TeamRecord | None]


class HeaderV3(HeaderV2):
    """Line 1 of a version 3 file: version 2's; what changes is what its frames' decision
    records hold (each `why` entry an object of named fields, the language's record types)."""

    version: Literal[3]  # type: ignore[assignment]


Header = HeaderV1 | HeaderV2 | HeaderV3


# ------------------------------------------------------------------ events


class EventRecord(Record, tag_field="kind", gc=False):
    """What the referee or the match saw in a step (`kind` tells which)."""

    step: Annotated[int, Meta(ge=0, le=100_000_000)]
    time: Seconds


class Kickoff(EventRecord, tag="kickoff", gc=False):
    side: Side


class Goal(EventRecord, tag="goal", gc=False):
    side: Side
    score: Score
    by: Player | None | UnsetType = UNSET
    by_side: Side | UnsetType = UNSET  # (format 2)
    own_goal: bool | UnsetType = UNSET
    ball: Point | UnsetType = UNSET  # where it crossed the line (format 2)


class Kick(EventRecord, tag="kick", gc=False):
    side: Side
    player: Player


class Pass(EventRecord, tag="pass", gc=False):
    side: Side
    player: Player
    to: Player


class FreeBall(EventRecord, tag="free_ball", gc=False):
    source: Point = msgspec.field(name="from")
    to: Point
    cleared: list[tuple[Side, Player]] | UnsetType = UNSET  # the robots moved off the spot


class ShotClock(EventRecord, tag="shot_clock", gc=False):
    to: Point
    source: Point | UnsetType = msgspec.field(name="from", default=UNSET)  # (format 2)


class FaultEvent(EventRecord, tag="fault", gc=False):
    side: Side
    player: Player
    fault: Literal["stop", "mute"]


Event = Kickoff | Goal | Kick | Pass | FreeBall | ShotClock | FaultEvent
EVENTS: tuple[type[EventRecord], ...] = (Kickoff, Goal, Kick, Pass, FreeBall, ShotClock, FaultEvent)


# ------------------------------------------------------------------ frames and the result


class FrameV1(Record, gc=False):
    """A frame of a version 1 file: the world after step `step`."""

    step: Annotated[int, Meta(ge=0, le=100_000_000)]
    t: Seconds
    ball: Point
    robots: list[Pose]
    score: Score
    events: list[Event] = []


class FrameV2(Record, gc=False):
    """A frame of a version 2 file: frame 0 the kick-off formation, frame i the world after step
    i - 1; `trace` holds each robot's decision record where it changed (raw JSON: the
    language's trace reader decodes it)."""

    t: Seconds
    ball: Point
    robots: list[Pose]
    score: Score
    events: list[Event] = []
    trace: dict[RobotKey, Raw] = {}


Frame = FrameV1 | FrameV2


class SideResult(Record):
    team: Name
    side: Side
    goals: Whole


class ResultRecord(Record):
    """The last line's `result`: the score and how long the match ran."""

    home: SideResult
    away: SideResult
    seed: Seed
    steps: Annotated[int, Meta(ge=0, le=100_000_000)]
    sim_seconds: Seconds


class ResultLine(Record):
    result: ResultRecord


# version -> (header, frame) types; READS lists the versions this teamplay reads
SCHEMAS: dict[int, tuple[type[Record], type[Record]]] = {
    1: (HeaderV1, FrameV1),
    2: (HeaderV2, FrameV2),
    3: (HeaderV3, FrameV2),  # (frames as version 2's: what changes is inside their records)
}


# ------------------------------------------------------------------ decision records


_RECORD = msgspec.json.Decoder()  # (any JSON: a decision record, as the trace holds it)


def record_problem(raw: msgspec.Raw, limits: tuple[int, int] | None) -> str | None:
    """What is wrong with one robot's decision record (its changed fields) in a version 2
    frame, or None: a mapping whose `role` and `branch` are whole numbers its team has (-1: no
    branch), whose `why` and `values` are lists (`sent` is whatever the robot broadcast).
    `limits` is (roles, branches) of the robot's team, None when it is not described."""
    try:
        change = _RECORD.decode(raw)
    except msgspec.DecodeError as exc:
        return f"not JSON: {exc}"
    except RecursionError:
        return "nested too deeply"
    if not isinstance(change, dict):
        return "not a mapping of a decision record's fields"
    if change.get("stopped") is True and len(change) == 1:
        return None
    unknown = sorted(set(change) - RECORD_FIELDS)
    if unknown:
        return f"a field `{unknown[0]}` a decision record does not have"
    role, branch = change.get("role", 0), change.get("branch", 0)
    if not (_whole(role) and isinstance(branch, int) and not isinstance(branch, bool)):
        return "its role or branch is not a whole number"
    if branch < -1:
        return f"branch {branch}: -1 (none) or an index into the team's branches"
    if limits is not None:
        roles, branches = limits
        if "role" in change and role >= roles or "branch" in change and branch >= branches:
            return "it names a role or branch its team does not have"
    for key in ("why", "values"):
        if not isinstance(change.get(key, []), list):
            return f"its `{key}` is not a list"
    return None


RECORD_FIELDS = frozenset(("role", "why", "branch", "values", "sent"))


def _whole(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


# ------------------------------------------------------------------ the schema as text


def _type_text(info: Any) -> str:
    """A msgspec type as docs/engine.md shows it."""
    from msgspec import inspect as mi

    def shown(value: Any) -> str:
        return "…" if value is None else f"{value:,}" if isinstance(value, int) else f"{value:g}"

    def bounds(lo: Any, hi: Any) -> str:
        return "" if lo is None and hi is None else f" {shown(lo)} to {shown(hi)}"

    if isinstance(info, mi.IntType):
        return "int" + bounds(info.ge, info.le)
    if isinstance(info, mi.FloatType):
        return "number" + bounds(info.ge, info.le)
    if isinstance(info, mi.StrType):
        if info.pattern:
            return "string `" + info.pattern.replace("|", "\\|") + "`"
        return "string" if info.max_length is None else f"string (≤ {info.max_length:,})"
    if isinstance(info, mi.BoolType):
        return "bool"
    if isinstance(info, mi.NoneType):
        return "null"
    if isinstance(info, mi.LiteralType):
        return " or ".join(f"`{msgspec.json.encode(v).decode()}`" for v in info.values)
    if isinstance(info, mi.ListType):
        size = ""
        if info.min_length is not None and info.min_length == info.max_length:
            size = f"{info.min_length} "
        elif info.min_length is not None or info.max_length is not None:
            size = f"{info.min_length or 0} to {info.max_length or '…'} "
        return f"[{size}{_type_text(info.item_type)}]"
    if isinstance(info, mi.TupleType):
        return "[" + ", ".join(_type_text(t) for t in info.item_types) + "]"
    if isinstance(info, mi.DictType):
        return f"{{{_type_text(info.key_type)}: {_type_text(info.value_type)}}}"
    if isinstance(info, mi.RawType):
        return "any JSON (a decision record)"
    if isinstance(info, mi.StructType):
        return f"`{info.cls.__name__}`"
    if isinstance(info, mi.UnionType):
        if all(isinstance(t, mi.StructType) and t.tag for t in info.types):
            return "an event (by `kind`)"
        return " or ".join(_type_text(t) for t in info.types)
    return type(info).__name__


def markdown() -> str:
    """Every record of every version as tables (docs/engine.md holds this text, between
    `<!-- replay schema -->` marks; tests/engine/test_replay_schema.py checks it)."""
    from msgspec import inspect as mi

    records: list[type[msgspec.Struct]] = [
        HeaderV1,
        HeaderV2,
        HeaderV3,
        RulesRecord,
        RobotEntry,
        TeamRecord,
        StepRecord,
        FrameV1,
        FrameV2,
        *EVENTS,
        ResultLine,
        ResultRecord,
        SideResult,
    ]
    out = []
    for record in records:
        info = mi.type_info(record)
        assert isinstance(info, mi.StructType)
        name = record.__name__ + (f" (`kind`: `{info.tag}`)" if info.tag else "")
        doc = " ".join((record.__doc__ or "").split())
        if record is RulesRecord:
            out.append(f"**{name}**: {doc}\n")
            continue
        out.append(f"**{name}**: {doc}\n\n| field | type | |\n|---|---|---|")
        for field in info.fields:
            out.append(
                f"| `{field.encode_name}` | {_type_text(field.type)} | "
                f"{'required' if field.required else 'optional'} |"
            )
        out.append("")
    return "\n".join(out).rstrip() + "\n"
