"""The decision trace of a replay, read back as typed records: the one reader `teamplay trace`,
the viewer and the Python API use.

`read_trace(path)` reads a replay (`engine/replay.py` checks the file, its frames and events)
and then every team description of its header and every decision record of its frames, field
by field, against the shapes the records declare (`runtime/records.py`): a record that is not
what a match writes is one `ReplayError` naming the file, the frame's line, the frame, the
robot and the field, never a traceback. Version 3 records are objects of named fields;
versions 1 and 2 wrote the same records as lists, in field order, and read into the same types.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import msgspec
import orjson

from teamplay.engine.replay import Replay, read_replay
from teamplay.util.errors import Place, ReplayError

from .kinds.base import KINDS, StepInfo
from .runtime.records import (
    FLAG,
    MILLI,
    MILLIS,
    PAIRS,
    PLAYER,
    PLAYERS,
    STEP,
    Milli,
    StepRecord,
    encode,
)

Sent = int | float | bool | str | None | list[Any]  # a broadcast value as the trace holds it
MAX_PLAYER = 63  # (player numbers the auction's bit sets can hold)


@dataclass(frozen=True, slots=True)
class TeamInfo:
    """A team's description in the header: what its trace's indexes point at."""

    team: str
    file: str
    roles: tuple[str, ...]
    steps: tuple[StepInfo, ...]
    branches: tuple[tuple[str, str, int], ...]  # (path, file, line)
    learn: tuple[str, ...] | None
    broadcast: tuple[str, ...]


@dataclass(frozen=True, slots=True)
class Decision:
    """A robot's decision record at one frame: its role (None: a team that is not a strategy
    file records only its broadcast), what each ranked assign step decided, the branch its
    command came from (-1: none), the learned action values (thousandths) and its broadcast."""

    role: int | None = None
    why: tuple[StepRecord, ...] = ()
    branch: int = -1
    values: tuple[Milli, ...] = ()
    sent: Mapping[str, Sent] | None = None  # None: it broadcast nothing


@dataclass(frozen=True)
class Trace:
    """A replay with its decision trace read: `teams` as [west, east] (None: not a strategy
    file) and, per frame, every robot's record (None: none yet, or stopped)."""

    replay: Replay
    teams: tuple[TeamInfo | None, TeamInfo | None]
    frames: tuple[tuple[Decision | None, ...], ...]

    def team_of(self, robot: int) -> TeamInfo | None:
        side = self.replay.robots[robot]["side"]
        return self.teams[0 if side == "west" else 1]


class _Bad(Exception):
    """A field that is not what a match writes: (where, what)."""

    def __init__(self, where: str, what: str):
        super().__init__(where, what)
        self.where, self.what = where, what


def read_trace(path: str | Path) -> Trace:
    """Read a replay and its decision trace; a ReplayError for anything a match does not write."""
    replay = read_replay(path)
    return decode(replay, str(path))


def decode(replay: Replay, name: str) -> Trace:
    """The decision trace of a replay read from the file `name`."""
    teams_raw = _plain_json(replay.header).get("teams", [None, None])
    teams: list[TeamInfo | None] = []
    for side, raw in zip(("west", "east"), teams_raw):
        try:
            teams.append(None if raw is None else _team(raw))
        except _Bad as bad:
            raise ReplayError(
                f"the header's team description of {side}, `{bad.where}`: {bad.what}",
                Place(name, 1, 1),
            ) from None
    pair = (teams[0], teams[1])
    robots = replay.robots
    described = [pair[0 if r["side"] == "west" else 1] for r in robots]
    current: list[Decision | None] = [None] * len(robots)
    out = []
    for number, frame in enumerate(replay.frames):
        changes = frame.get("trace")
        if changes:
            try:
                _apply(_raw_decoded(changes), current, described, replay.version >= 3)
            except _Bad as bad:
                raise ReplayError(
                    f"frame {number}, `trace{bad.where}`: {bad.what}", Place(name, number + 2, 1)
                ) from None
        out.append(tuple(current))
    return Trace(replay, pair, tuple(out))


# ------------------------------------------------------------------ the header


def _strings(value: Any, where: str) -> tuple[str, ...]:
    if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
        raise _Bad(where, "not a list of names")
    return tuple(value)


def _team(raw: Any) -> TeamInfo:
    if not isinstance(raw, dict):
        raise _Bad("teams", "not a mapping")
    roles = _strings(raw.get("roles", []), "roles")
    steps_raw = raw.get("steps", [])
    if not isinstance(steps_raw, list):
        raise _Bad("steps", "not a list of steps")
    steps = tuple(_step(s, f"steps[{k}]", len(roles)) for k, s in enumerate(steps_raw))
    branches_raw = raw.get("branches", [])
    if not isinstance(branches_raw, list):
        raise _Bad("branches", "not a list of [path, file, line]")
    branches = []
    for k, b in enumerate(branches_raw):
        if not (
            isinstance(b, list)
            and len(b) == 3
            and isinstance(b[0], str)
            and isinstance(b[1], str)
            and _whole(b[2])
        ):
            raise _Bad(f"branches[{k}]", "not [path, file, line]")
        branches.append((b[0], b[1], b[2]))
    learn = raw.get("learn")
    return TeamInfo(
        team=_text(raw.get("team", ""), "team"),
        file=_text(raw.get("file", ""), "file"),
        roles=roles,
        steps=steps,
        branches=tuple(branches),
        learn=None if learn is None else _strings(learn, "learn"),
        broadcast=_strings(raw.get("broadcast", []), "broadcast"),
    )


def _text(value: Any, where: str) -> str:
    if not isinstance(value, str):
        raise _Bad(where, "not text")
    return value


def _step(raw: Any, where: str, roles: int) -> StepInfo:
    if not isinstance(raw, dict):
        raise _Bad(where, "not a mapping")
    kind = raw.get("kind")
    if kind == "players":  # (what a step of `players:` was once called)
        kind = "player"
    if kind not in KINDS:
        raise _Bad(f"{where}.kind", f"{kind!r} is not a kind of step ({', '.join(KINDS)})")
    count = raw.get("count")
    if count is not None and not _whole(count):
        raise _Bad(f"{where}.count", "not a whole number")
    by = raw.get("by")
    if isinstance(by, list):
        by = _strings(by, f"{where}.by")
    elif by is not None and not isinstance(by, str):
        raise _Bad(f"{where}.by", "not a name or a list of names")
    to = raw.get("to")
    if to is not None and not isinstance(to, str):
        raise _Bad(f"{where}.to", "not text")
    return StepInfo(
        kind=kind,
        roles=_strings(raw.get("roles", []), f"{where}.roles"),
        at=_text(raw.get("at", ""), f"{where}.at"),
        count=count,
        by=by,
        to=to,
    )


# ------------------------------------------------------------------ the records

_FIELDS = ("role", "why", "branch", "values", "sent")


def _apply(
    changes: Any, current: list[Decision | None], teams: Sequence[TeamInfo | None], named: bool
) -> None:
    if not isinstance(changes, dict):
        raise _Bad("", "not a mapping of robots to records")
    for key, change in changes.items():
        if not (isinstance(key, str) and key.isascii() and key.isdigit()):
            raise _Bad(f"[{key!r}]", "not a robot's number")
        i = int(key)
        if i >= len(current):
            raise _Bad(f"[{key!r}]", f"the header lists {len(current)} robots")
        if not isinstance(change, dict):
            raise _Bad(f"[{key!r}]", "not a mapping of fields")
        if change.get("stopped") is True and len(change) == 1:
            current[i] = None
            continue
        try:
            current[i] = _decision(change, current[i], teams[i], named)
        except _Bad as bad:
            raise _Bad(f"[{key!r}].{bad.where}", bad.what) from None


def _decision(
    change: dict[str, Any], before: Decision | None, team: TeamInfo | None, named: bool
) -> Decision:
    unknown = [k for k in change if k not in _FIELDS]
    if unknown:
        raise _Bad(str(unknown[0]), f"not a field of a decision record ({', '.join(_FIELDS)})")
    fields: dict[str, Any] = {}
    if "role" in change:
        role = change["role"]
        roles = len(team.roles) if team is not None else None
        if not _whole(role) or (roles is not None and role >= roles):
            raise _Bad("role", f"not one of the team's {roles} roles")
        fields["role"] = role
    if "branch" in change:
        branch = change["branch"]
        count = len(team.branches) if team is not None else None
        if not (_int(branch) and branch >= -1 and (count is None or branch < count)):
            raise _Bad("branch", "not one of the team's branches (or -1)")
        fields["branch"] = branch
    if "values" in change:
        fields["values"] = _millis(change["values"], "values")
    if "sent" in change:
        fields["sent"] = _sent(change["sent"])
    if "why" in change:
        why = change["why"]
        if not isinstance(why, list):
            raise _Bad("why", "not a list of step records")
        if team is None:
            if why:
                raise _Bad("why", "step records for a team the header does not describe")
            fields["why"] = ()
        else:
            fields["why"] = tuple(_record(e, f"why[{k}]", team, named) for k, e in enumerate(why))
    return dataclasses.replace(before or Decision(), **fields)


def _sent(value: Any) -> dict[str, Sent] | None:
    if value is None:
        return None
    if not isinstance(value, dict):
        raise _Bad("sent", "not a mapping of broadcast names to values")
    for k, v in value.items():
        if not _plain(v):
            raise _Bad(f"sent.{k}", "not a number, a flag or a list of them")
    return dict(value)


def _plain(value: Any, depth: int = 0) -> bool:
    if value is None or isinstance(value, bool | int | float | str):
        return True
    return isinstance(value, list) and depth < 4 and all(_plain(v, depth + 1) for v in value)


def _record(raw: Any, where: str, team: TeamInfo, named: bool) -> StepRecord:
    """One `why` entry: an object of named fields (version 3) or a list of them in order
    (versions 1 and 2)."""
    if named and isinstance(raw, dict):
        index = raw.get("step")
    elif not named and isinstance(raw, list) and raw:
        index = raw[0]
    else:
        shape = "an object of its fields" if named else "a list of its fields"
        raise _Bad(where, f"not a step record ({shape})")
    if not (isinstance(index, int) and _whole(index) and index < len(team.steps)):
        raise _Bad(f"{where}.step", f"not one of the team's {len(team.steps)} steps")
    step = team.steps[index]
    record = KINDS[step.kind].record
    if record is None:
        raise _Bad(where, f"a `{step.kind}` step ranks nothing and writes no record")
    names = [f.name for f in dataclasses.fields(record)]
    if isinstance(raw, dict):
        if set(raw) != set(names):
            missing = [n for n in names if n not in raw] or [k for k in raw if k not in names]
            raise _Bad(where, f"a `{step.kind}` record has {', '.join(names)}: not {missing[0]!r}")
        values = [raw[n] for n in names]
    else:
        if len(raw) != len(names):
            raise _Bad(where, f"a `{step.kind}` record has {len(names)} fields, not {len(raw)}")
        values = list(raw)
    shapes = [f.metadata["shape"] for f in dataclasses.fields(record)]
    return record(*(_shaped(v, s, f"{where}.{n}") for v, s, n in zip(values, shapes, names)))


def _int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _whole(value: Any) -> bool:
    return _int(value) and value >= 0


def _player(value: Any) -> bool:
    return _int(value) and -1 <= value <= MAX_PLAYER


def _millis(value: Any, where: str) -> tuple[Milli, ...]:
    if not (isinstance(value, list) and all(v is None or _int(v) for v in value)):
        raise _Bad(where, "not a list of thousandths (whole numbers or null)")
    return tuple(value)


def _shaped(value: Any, shape: str, where: str) -> Any:
    if shape == STEP:
        return value  # (checked first: it says which record this is)
    if shape == PLAYER:
        if not _player(value):
            raise _Bad(where, "not a player number (or -1)")
        return value
    if shape == PLAYERS:
        if not (isinstance(value, list) and all(_whole(v) and v <= MAX_PLAYER for v in value)):
            raise _Bad(where, "not a list of player numbers")
        return tuple(value)
    if shape == MILLI:
        if not (value is None or _int(value)):
            raise _Bad(where, "not thousandths (a whole number or null)")
        return value
    if shape == MILLIS:
        return _millis(value, where)
    if shape == FLAG:
        if not isinstance(value, bool):
            raise _Bad(where, "not true or false")
        return value
    if shape == PAIRS:
        if not (
            isinstance(value, list)
            and all(isinstance(p, list) and len(p) == 2 and all(map(_whole, p)) for p in value)
        ):
            raise _Bad(where, "not a list of [whole number, whole number] pairs")
        return tuple((p[0], p[1]) for p in value)
    raise AssertionError(f"no shape {shape!r}")


def text(record: StepRecord, team: TeamInfo, player: int) -> str:
    """A step record in words, as its kind says it (`teamplay trace`)."""
    step = team.steps[record.step]
    phrase = KINDS[step.kind].text
    return "" if phrase is None else phrase(record, step, team.roles, player)


def as_version(trace: Trace, version: int = 3) -> Iterator[bytes]:
    """The replay's lines, one at a time, with its records as version 3 writes them (an older
    file's `why` lists as objects of named fields, from the records read), for readers that
    know only the current records (the viewer's page)."""
    replay = trace.replay
    yield orjson.dumps({**_plain_json(replay.header), "version": version}) + b"\n"
    for typed, records in zip(replay.frames, trace.frames):
        frame = _plain_json(typed)
        changes = frame.get("trace")
        if changes:
            rewritten = {}
            for key, change in changes.items():
                record = records[int(key)]
                if "why" in change and record is not None:
                    change = {**change, "why": [encode(r) for r in record.why]}
                rewritten[key] = change
            frame = {**frame, "trace": rewritten}
        yield orjson.dumps(frame) + b"\n"
    if replay.result is not None:
        yield orjson.dumps({"result": _plain_json(replay.result)}) + b"\n"


def _plain_json(record: Any) -> dict[str, Any]:
    """A replay's record (the reader's typed record, or a plain mapping) as plain JSON."""
    to_json = getattr(record, "to_json", None)
    return dict(record) if to_json is None else dict(to_json())


def _raw_decoded(changes: Any) -> Any:
    """A frame's trace with each robot's record as JSON values (the reader keeps them raw)."""
    if not isinstance(changes, Mapping):
        return changes
    return {
        key: msgspec.json.decode(change) if isinstance(change, msgspec.Raw) else change
        for key, change in changes.items()
    }
