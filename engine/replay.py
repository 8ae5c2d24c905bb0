"""Replay files: a match frame by frame as JSON Lines, readable by any tool (docs/engine.md).

Version 2 (written): line 1 is the header (format, version, seed, teams, rules, the robot
roster, and each team's description of its decisions); then one line per frame, frame 0 the
world before the first move, frame i the world after step i - 1: `{"t", "ball", "robots",
"score"}` with `"events"` when the step had any and `"trace"` when a robot's decision record
changed (only what changed, robot by robot); the last line is `{"result": ...}`. A path ending
in `.gz` is gzip-compressed. The file is written to a temporary name and moved into place when
the match ends, so an interrupted match never leaves a half-written replay under its name.

Version 1 files (one frame per step, after it, without a trace) still load.
"""

from __future__ import annotations

import gzip
import math
import os
import queue
import threading
import zlib
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any, cast

import orjson

from teamplay.util.errors import MatchFileError, Place, ReplayError
from teamplay.util.files import ordinary_mode, temporary_beside
from teamplay.util.numbers import milli

from .match import MatchResult, Note
from .protocol import Event
from .rules import SIDES, Rules, validate_rules
from .world import World

FORMAT = "teamplay-replay"
VERSION = 3  # 3: a decision record's `why` entries are objects of named fields
READS = (1, 2, 3)
_DIGITS = 5  # 10 micrometres and 10 microradians: far below anything a robot can sense
MAX_BYTES = 128 << 20  # what a replay may hold, uncompressed: a traced 10-minute match is ~20 MB
MAX_LINE = 4 << 20  # one frame
COMPRESSION = 3  # gzip level: a fifth of level 9's time for a tenth more bytes
BATCH = 256  # lines written to the file at a time


def _number(value: float, digits: int = 6) -> float | None:
    """A float for JSON: rounded; None for inf and nan (JSON has neither)."""
    return round(value, digits) if math.isfinite(value) else None


def _plain(value: Any) -> Any:
    """A trace value as JSON: tuples as lists, floats in thousandths (`milli`)."""
    if type(value) is float:
        return milli(value)
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    return value


class _Output:
    """Text out to a temporary file, gzip-compressed for `.gz` (mtime 0: same bytes every run),
    a batch of lines at a time. Compressing and writing happen on a thread of their own (zlib
    lets go of the interpreter while it works), in order, so the match goes on meanwhile; an
    error there (a full disk) is raised here, at the next batch or at the close."""

    def __init__(self, path: Path):
        fd, self.temp = temporary_beside(path)
        self.raw = os.fdopen(fd, "wb")
        self.gz = (
            gzip.GzipFile(fileobj=self.raw, mode="wb", mtime=0, compresslevel=COMPRESSION)
            if path.suffix == ".gz"
            else None
        )
        self.lines: list[bytes] = []
        self._queue: queue.Queue[bytes | None] = queue.Queue(maxsize=4)
        self._failed: BaseException | None = None
        self._thread = threading.Thread(target=self._drain, daemon=True)
        self._thread.start()

    def _drain(self) -> None:
        sink = self.gz or self.raw
        while (chunk := self._queue.get()) is not None:
            if self._failed is None:
                try:
                    sink.write(chunk)
                except BaseException as exc:  # kept for the writer to raise
                    self._failed = exc

    def write(self, line: bytes) -> None:
        self.lines.append(line)
        if len(self.lines) >= BATCH:
            self.flush()

    def flush(self) -> None:
        if self._failed is not None:
            raise self._failed
        self._queue.put(b"".join(self.lines))
        self.lines.clear()

    def close(self) -> None:
        try:
            self.flush()
        finally:
            self._queue.put(None)
            self._thread.join()
            try:
                if self.gz is not None:
                    self.gz.close()
            finally:
                self.raw.close()
        if self._failed is not None:
            raise self._failed


def _sent(message: Any) -> Any:
    """A broadcast as the trace holds it: numbers in thousandths, booleans as they are; what
    the assignment sends of its own (keys starting with `@`: the claimed role, sensed
    distances) is left out, the record's role says the claim."""
    if not isinstance(message, dict):
        return _plain(message)
    return {
        str(k): milli(v) if type(v) is float else _plain(v)
        for k, v in message.items()
        if not (isinstance(k, str) and k.startswith("@"))
    }


class ReplayWriter:
    """Records a match to `path` (see the module docstring for the format); `trace=False`
    leaves the decision trace out (and the controllers untraced)."""

    def __init__(self, path: str | Path, trace: bool = True):
        self.path = Path(path)
        if not self.path.parent.exists():
            raise ReplayError("folder does not exist", Place(str(self.path.parent)))
        self.wants_notes = trace
        self._out: _Output | None = None
        self._last: list[Note | None] = []
        self._keys: list[str] = []

    def start(self, header: dict[str, Any], world: World) -> None:
        self._out = _Output(self.path)
        self._write({"format": FORMAT, "version": VERSION, **header})
        self._last = [None] * world.count
        self._keys = [str(i) for i in range(world.count)]
        self._write(self._state(world, 0.0, [0, 0]))

    def frame(
        self,
        world: World,
        step: int,
        time: float,
        score: Sequence[int],
        events: list[Event],
        notes: list[Note | None],
    ) -> None:
        record = self._state(world, (step + 1) * world.rules.step, score)
        if events:
            record["events"] = [e.as_dict() for e in events]
        changes = self._changes(notes)
        if changes:
            record["trace"] = changes
        self._write(record)

    def _state(self, world: World, t: float, score: Sequence[int]) -> dict[str, Any]:
        robots = [
            [round(x, _DIGITS), round(y, _DIGITS), round(h, _DIGITS)]
            for x, y, h in zip(world.x, world.y, world.heading)
        ]
        return {
            "t": round(t, 6),
            "ball": [round(world.ball_x, _DIGITS), round(world.ball_y, _DIGITS)],
            "robots": robots,
            "score": list(score),
        }

    def _changes(self, notes: list[Note | None]) -> dict[str, dict[str, Any]]:
        """Each robot's record where it differs from the last one written: only the fields
        that changed (a robot that stopped is recorded as {"stopped": true})."""
        out = {}
        last, keys = self._last, self._keys
        for i, note in enumerate(notes):
            before = last[i]
            if note == before:
                continue
            last[i] = note
            if note is None:
                out[keys[i]] = {"stopped": True}
                continue
            explained, sent = note
            changed: dict[str, Any] = {}
            if explained is not None:
                was = before[0] if before is not None else None
                role, why, branch, values = explained
                if was is None:
                    changed.update(role=role, why=why, branch=branch, values=_plain(values))
                else:
                    if role != was[0]:
                        changed["role"] = role
                    if why != was[1]:
                        changed["why"] = why  # (as the auction writes it: JSON already)
                    if branch != was[2]:
                        changed["branch"] = branch
                    if values != was[3]:
                        changed["values"] = _plain(values)
            if before is None or sent != before[1]:
                changed["sent"] = _sent(sent)
            out[keys[i]] = changed
        return out

    def finish(self, result: MatchResult) -> None:
        summary = result.as_dict()
        summary.pop("events")
        self._write({"result": summary})
        out = self._started()
        out.close()
        os.chmod(out.temp, ordinary_mode())
        os.replace(out.temp, self.path)
        self._out = None

    def abort(self) -> None:
        """Drop the half-written file (an interrupted or failed match)."""
        out, self._out = self._out, None
        if out is not None:
            try:
                out.close()
            except OSError:  # (a full disk: the file is dropped all the same)
                pass
            finally:
                Path(out.temp).unlink(missing_ok=True)

    def _started(self) -> _Output:
        if self._out is None:
            raise RuntimeError("the replay was not started")
        return self._out

    def _write(self, record: dict[str, Any]) -> None:
        self._started().write(orjson.dumps(record, option=orjson.OPT_APPEND_NEWLINE))


# ------------------------------------------------------------------ reading


@dataclass(frozen=True)
class Replay:
    """A replay file read back: its header, its frames (each with `t`) and its result."""

    header: dict[str, Any]
    frames: list[dict[str, Any]]
    result: dict[str, Any] | None

    @property
    def version(self) -> int:
        return int(self.header["version"])

    @property
    def robots(self) -> list[dict[str, Any]]:
        return self.header["robots"]

    @property
    def rules(self) -> dict[str, Any]:
        return self.header["rules"]

    @property
    def traced(self) -> bool:
        return any("trace" in frame for frame in self.frames)

    def decisions(self) -> Iterator[list[dict[str, Any] | None]]:
        """Each frame's decision record of every robot (what the trace's changes add up to);
        None for a robot with no record yet, or one that has stopped."""
        current: list[dict[str, Any] | None] = [None] * len(self.robots)
        for frame in self.frames:
            for key, change in frame.get("trace", {}).items():
                i = int(key)
                if change.get("stopped"):
                    current[i] = None
                else:
                    current[i] = {**(current[i] or {}), **change}
            yield list(current)


def _lines(path: Path) -> Iterator[bytes]:
    """The file's lines, with limits: the whole (uncompressed) and each line."""
    total = 0
    with open(path, "rb") as raw:
        handle: IO[bytes] = raw
        if path.suffix == ".gz":
            handle = cast(IO[bytes], gzip.GzipFile(fileobj=raw))
        while True:
            line = handle.readline(MAX_LINE + 1)
            if not line:
                return
            total += len(line)
            if len(line) > MAX_LINE:
                raise ReplayError(f"a line longer than {MAX_LINE} bytes", Place(str(path)))
            if total > MAX_BYTES:
                raise ReplayError(f"more than {MAX_BYTES} bytes uncompressed", Place(str(path)))
            yield line


def read_replay(path: str | Path) -> Replay:
    """Read a replay file (version 1 or 2), with a clear error for anything that is not one."""
    path = Path(path)
    name = str(path)
    records: list[Any] = []
    shape: tuple = (0, 0, ())  # robots a frame has, frames at most, roles and branches a robot has
    try:
        for number, line in enumerate(_lines(path), start=1):
            try:
                record = orjson.loads(line)
            except orjson.JSONDecodeError as exc:
                raise ReplayError(f"not JSON: {exc.msg}", Place(name, number, exc.colno)) from None
            if number == 1:
                shape = _header(record, Place(name, 1, 1))
            else:
                _check_frame(record, number, shape, name)
            records.append(record)
    except FileNotFoundError:
        raise ReplayError("no such file", Place(name)) from None
    except (OSError, UnicodeDecodeError, EOFError, gzip.BadGzipFile, zlib.error) as exc:
        raise ReplayError(f"cannot read replay: {exc}", Place(name)) from None
    if not records:
        raise ReplayError("empty file, not a replay", Place(name))
    header = records[0]
    result = None
    if len(records) > 1 and isinstance(records[-1], dict) and "result" in records[-1]:
        result = records.pop()["result"]
        if not isinstance(result, dict):
            raise ReplayError("the result is not a mapping", Place(name, len(records) + 1, 1))
    frames = records[1:]
    for number, frame in enumerate(frames, start=2):
        if "result" in frame and len(frame) == 1:  # (one `_check_frame` let by as the last)
            raise ReplayError("a result line that is not the last line", Place(name, number, 1))
    return Replay(header=header, frames=frames, result=result)


def _check_frame(record: Any, number: int, shape: tuple, name: str) -> None:
    """A frame as it is read, against the header (so that a hostile file stops at the first
    record that is not what the writer writes, and at most the rules' steps are read)."""
    if isinstance(record, dict) and "result" in record and len(record) == 1:
        return  # (the last line; anything after it is a frame, and fails)
    robots, frames, limits = shape
    if number - 1 > frames:
        raise ReplayError(
            f"more frames than the match's {frames - 1} steps", Place(name, number, 1)
        )
    problem = _frame_problem(record, robots) or _trace_problem(record.get("trace", {}), limits)
    if problem is not None:
        raise ReplayError(f"a frame {problem}", Place(name, number, 1))


def _header(header: Any, place: Place) -> tuple:
    """(robots a frame has, frames the match makes at most, (roles, branches) of each robot's
    team) of a valid header."""
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise ReplayError(f"not a {FORMAT} file (line 1 has no matching `format`)", place)
    if header.get("version") not in READS:
        raise ReplayError(
            f"replay version {header.get('version')!r}; this teamplay reads versions "
            f"{', '.join(map(str, READS))}",
            place,
        )
    rules = header.get("rules")
    if not isinstance(rules, dict):
        raise ReplayError("the header has no `rules`", place)
    known = {k: v for k, v in rules.items() if k in Rules.__dataclass_fields__}
    for key, value in known.items():
        kind = type(getattr(Rules(), key))
        plain = not isinstance(value, bool) and isinstance(value, int | float | str | list)
        if not plain or (kind is float and not isinstance(value, int | float)):
            raise ReplayError(f"the header's rule `{key}` is {value!r}", place)
    try:
        made = Rules(**{k: _tupled(v) for k, v in known.items()})
        validate_rules(made)
    except (MatchFileError, TypeError, ValueError) as exc:
        raise ReplayError(f"the header's rules: {exc}", place) from None
    robots = header.get("robots")
    if not isinstance(robots, list) or not 1 <= len(robots) <= 2 * made.team_size:
        raise ReplayError(
            f"the header needs `robots`: a list of up to {2 * made.team_size} robots", place
        )
    if not all(
        isinstance(r, dict) and r.get("side") in SIDES and _whole(r.get("player")) for r in robots
    ):
        raise ReplayError("each of the header's `robots` is {side, player, ...}", place)
    teams = header.get("teams", [None, None])
    if not (isinstance(teams, list) and len(teams) == 2 and all(map(_team_ok, teams))):
        raise ReplayError("the header's `teams` is not two team descriptions", place)
    described = [teams[SIDES.index(r["side"])] or {} for r in robots]
    limits = tuple(
        (len(t.get("roles", [])), len(t.get("branches", [])), bool(t)) for t in described
    )
    return len(robots), made.steps + 1, limits


def _whole(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


def _team_ok(team: Any) -> bool:
    """A team's description in the header, as the trace reads it (None: no strategy file)."""
    if team is None:
        return True
    if not isinstance(team, dict):
        return False
    roles, branches = team.get("roles", []), team.get("branches", [])
    return (
        isinstance(roles, list)
        and all(isinstance(r, str) for r in roles)
        and isinstance(branches, list)
        and isinstance(team.get("steps", []), list)
        and isinstance(team.get("learn") or [], list)
    )


def _tupled(value: Any) -> Any:
    return tuple(_tupled(v) for v in value) if isinstance(value, list) else value


def _finite(value: Any, limit: float = 1e6) -> bool:
    return (
        isinstance(value, int | float)
        and not isinstance(value, bool)
        and -limit <= value <= limit  # (False for nan)
    )


def _frame_problem(frame: Any, robots: int) -> str | None:
    """What is wrong with a frame, or None."""
    if not isinstance(frame, dict) or not {"t", "ball", "robots"} <= frame.keys():
        return "needs `t`, `ball` and `robots`"
    if not _finite(frame["t"]) or frame["t"] < 0:
        return "needs `t`, a time in seconds"
    ball = frame["ball"]
    if not (isinstance(ball, list) and len(ball) == 2 and all(_finite(v, 1e3) for v in ball)):
        return "needs `ball` as [x, y], each within 1000 m"
    placed = frame["robots"]
    if not isinstance(placed, list) or len(placed) != robots:
        return f"needs `robots`: {robots} of them"
    for pose in placed:
        if not (isinstance(pose, list) and len(pose) == 3 and all(_finite(v, 1e3) for v in pose)):
            return "needs each robot as [x, y, heading], each within 1000"
    score = frame.get("score", [0, 0])
    if not (isinstance(score, list) and len(score) == 2 and all(_finite(v) for v in score)):
        return "has a `score` that is not [home, away]"
    if not isinstance(frame.get("events", []), list):
        return "has `events` that are not a list"
    return None


def _trace_problem(trace: Any, limits: tuple) -> str | None:
    """What is wrong with a frame's decision records, or None: a mapping of robot numbers to
    records whose role and branch are whole numbers (-1: no branch) and whose lists are lists."""
    if not isinstance(trace, dict):
        return "has a `trace` that is not a mapping"
    for key, change in trace.items():
        if not (
            key.isascii() and key.isdigit() and int(key) < len(limits) and isinstance(change, dict)
        ):
            return f"has a `trace` record for robot {key!r}, which the header does not list"
        roles, branches, described = limits[int(key)]
        role, branch = change.get("role", 0), change.get("branch", 0)
        if not (_whole(role) and isinstance(branch, int) and not isinstance(branch, bool)):
            return "has a `trace` record whose role or branch is not a whole number"
        if described and (
            "role" in change and role >= roles or "branch" in change and branch >= branches
        ):
            return "has a `trace` record naming a role or branch its team does not have"
        if branch < -1 or not all(isinstance(change.get(k, []), list) for k in ("why", "values")):
            return "has a `trace` record that is not what the match writes"
    return None
