"""Replay files: a match frame by frame as JSON Lines, readable by any tool (docs/engine.md).

Version 2 (written): line 1 is the header (format, version, seed, teams, rules, the robot
roster, and each team's description of its decisions); then one line per frame, frame 0 the
world before the first move, frame i the world after step i - 1: `{"t", "ball", "robots",
"score"}` with `"events"` when the step had any and `"trace"` when a robot's decision record
changed (only what changed, robot by robot); the last line is `{"result": ...}`. A path ending
in `.gz` is gzip-compressed. The file is written to a temporary name and moved into place when
the match ends, so an interrupted match never leaves a half-written replay under its name.

Version 1 files (one frame per step, after it, without a trace) still load.

Reading: `read_replay` reads every line through the format's schema (`replay_schema.py`, the
typed records of each version), with limits on bytes, lines and the records kept (MAX_CELLS),
so every reader gets records the writer could have written, or one ReplayError naming the
file, the line, the frame and the field.
"""

from __future__ import annotations

import gzip
import os
import queue
import re
import threading
import zlib
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any, TypeVar, cast

import msgspec
import orjson

from teamplay.util.errors import MatchFileError, Place, ReplayError
from teamplay.util.files import ordinary_mode, temporary_beside
from teamplay.util.numbers import milli

from .match import MatchResult, Note
from .protocol import Event
from .replay_schema import (
    FORMAT,
    SCHEMAS,
    Envelope,
    Frame,
    FrameV2,
    Header,
    ResultLine,
    ResultRecord,
    RobotEntry,
    RulesRecord,
    record_problem,
)
from .rules import SIDES, Rules, validate_rules
from .world import World

VERSION = 3  # 3: a decision record's `why` entries are objects of named fields
READS = (1, 2, 3)
_DIGITS = 5  # 10 micrometres and 10 microradians: far below anything a robot can sense
MAX_BYTES = 128 << 20  # what a replay may hold, uncompressed: a traced 10-minute match is ~20 MB
MAX_LINE = 4 << 20  # one frame
# what a replay may hold, read, in cells of about 200 bytes of records each: a robot's pose in
# a frame is a cell, a frame's own time, ball and score FRAME_COST more, an event one, a trace
# record TRACE_COST (the language's trace reader keeps each as a typed record) and a cell for
# each TRACE_BYTES of its JSON. The header's robots x frames is
# checked against it before any frame is read, the events and the trace as they come; with
# the bytes above, no accepted replay takes a command past 300 MB (docs/engine.md;
# tests/engine/test_replay_input.py measures it)
MAX_CELLS = 1_000_000
FRAME_COST = 3
TRACE_COST = 2
TRACE_BYTES = 200
MAX_SEED = 2**64 - 1  # what the writer (and numpy's SeedSequence) takes
COMPRESSION = 3  # gzip level: a fifth of level 9's time for a tenth more bytes
BATCH = 256  # lines written to the file at a time

_T = TypeVar("_T")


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
        frames, cells = world.rules.steps + 1, world.count + FRAME_COST
        if frames * cells > MAX_CELLS:  # (a file no reader would take: refused before play)
            raise ReplayError(
                f"a replay of {frames:,} frames of {world.count} robots is more than a replay "
                f"may hold ({MAX_CELLS:,} robot-frames, each frame counting {FRAME_COST} more: "
                f"{MAX_CELLS // cells:,} frames); record a shorter match",
                Place(str(self.path)),
            )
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
    """A replay file read back, as typed records (engine/replay_schema.py): its header, its
    frames and its result line (None when the file has none)."""

    header: Header
    frames: list[Frame]
    result: ResultRecord | None

    @property
    def version(self) -> int:
        return self.header.version

    @property
    def robots(self) -> list[RobotEntry]:
        return self.header.robots

    @property
    def rules(self) -> RulesRecord:
        return self.header.rules

    def match_rules(self) -> Rules:
        """The rules the match was played with, as the engine's `Rules`."""
        return _rules_of(self.header.rules)

    @property
    def traced(self) -> bool:
        return any(getattr(frame, "trace", None) for frame in self.frames)

    def decisions(self) -> Iterator[list[dict[str, Any] | None]]:
        """Each frame's decision record of every robot (what the trace's changes add up to);
        None for a robot with no record yet, or one that has stopped."""
        carried = Decisions(len(self.robots))
        for frame in self.frames:
            yield carried.after(frame)


class Decisions:
    """Every robot's decision record, carried from frame to frame: `after(frame)` applies the
    frame's trace (checked by the reader) and gives the records as they stand."""

    def __init__(self, robots: int):
        self.current: list[dict[str, Any] | None] = [None] * robots

    def after(self, frame: Frame) -> list[dict[str, Any] | None]:
        current = self.current
        for key, raw in getattr(frame, "trace", {}).items():
            i = int(key)
            change = msgspec.json.decode(raw)
            if change.get("stopped"):
                current[i] = None
            else:
                current[i] = {**(current[i] or {}), **change}
        return list(current)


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
    """Read a replay file (any version in READS) into typed records, checking each line as it
    is read against its version's schema; anything else is one ReplayError naming the file,
    the line (and frame) and the field."""
    return scan_replay(path)


def scan_replay(
    path: str | Path,
    each_frame: Callable[[Header, int, Frame], None] | None = None,
    each_line: Callable[[bytes], None] | None = None,
    keep: bool = True,
) -> Replay:
    """`read_replay`, with each frame given to `each_frame(header, index, frame)` and each
    line, as read and checked, to `each_line` as it comes; `keep=False` keeps no frame (the
    Replay's `frames` is empty): for a reader that needs one pass and little memory."""
    path = Path(path)
    reader = _Reader(str(path), keep)
    try:
        for number, line in enumerate(_lines(path), start=1):
            if not line.strip():
                continue
            frame = reader.read(number, line)
            if each_frame is not None and frame is not None:
                assert reader.header is not None
                each_frame(reader.header, reader.count - 1, frame)
            if each_line is not None:
                each_line(line if line.endswith(b"\n") else line + b"\n")
    except FileNotFoundError:
        raise ReplayError("no such file", Place(str(path))) from None
    except IsADirectoryError:
        raise ReplayError("a folder, not a replay file", Place(str(path))) from None
    except (OSError, UnicodeDecodeError, EOFError, gzip.BadGzipFile, zlib.error) as exc:
        raise ReplayError(f"cannot read replay: {exc}", Place(str(path))) from None
    return reader.finish()


_RESULT = re.compile(rb'\s*\{\s*"result"\s*:')


class _Reader:
    """A replay read line by line: line 1 sets the version, the schema and the limits each
    frame is held to."""

    def __init__(self, name: str, keep: bool = True):
        self.name = name
        self.keep = keep
        self.count = 0  # frames read
        self.header: Header | None = None
        self.frame_type: type[Frame] = FrameV2
        self.frames: list[Frame] = []
        self.result: ResultRecord | None = None
        self.result_line = 0
        self.most = 0  # frames the match makes at most
        self.frame_cells = FRAME_COST  # what one frame costs (MAX_CELLS)
        self.cells = 0  # what the frames so far cost
        self.limits: list[tuple[int, int] | None] = []  # (roles, branches) of each robot's team

    def read(self, number: int, line: bytes) -> Frame | None:
        """Line `number`: the frame it is, or None (the header, the result)."""
        place = Place(self.name, number, 1)
        if self.header is None:
            self.header = self._header(line, place)
            return None
        if self.result is not None:
            raise ReplayError(
                "a result line that is not the last line", Place(self.name, self.result_line, 1)
            )
        if _RESULT.match(line):
            self.result = _decode(line, ResultLine, place, "the result line").result
            self.result_line = number
            return None
        index = self.count
        if index >= self.most:
            steps = self.most - 1 if self.header.version >= 2 else self.most
            raise ReplayError(f"more frames than the match's {steps} steps", place)
        frame = _decode(line, self.frame_type, place, f"frame {index}")
        self._check_frame(frame, index, place)
        trace = getattr(frame, "trace", {})
        self.cells += self.frame_cells + len(frame.events) + TRACE_COST * len(trace)
        self.cells += sum(len(raw) for raw in trace.values()) // TRACE_BYTES
        if self.cells > MAX_CELLS:
            raise ReplayError(
                f"frame {index}: the replay holds more than {MAX_CELLS:,} cells of records "
                f"(robots' poses, events, trace records), what a replay may hold",
                place,
            )
        self.count += 1
        if self.keep:
            self.frames.append(frame)
        return frame

    def finish(self) -> Replay:
        if self.header is None:
            raise ReplayError("empty file, not a replay", Place(self.name))
        if not self.count:  # (the writer writes the kick-off's frame before any step)
            raise ReplayError("a header and no frame: not a replay of a match", Place(self.name))
        return Replay(header=self.header, frames=self.frames, result=self.result)

    def _header(self, line: bytes, place: Place) -> Header:
        try:
            envelope = msgspec.json.decode(line, type=Envelope)
        except msgspec.ValidationError:
            envelope = Envelope()  # (not an object)
        except msgspec.DecodeError as exc:
            raise ReplayError(f"not JSON: {exc}", place) from None
        except RecursionError:
            raise ReplayError("the header: JSON nested too deeply for this reader", place) from None
        if envelope.format != FORMAT:
            raise ReplayError(f"not a {FORMAT} file (line 1 has no matching `format`)", place)
        version = envelope.version
        if type(version) is not int or version not in SCHEMAS:  # (`true` is not version 1)
            shown = "missing" if version is None else msgspec.json.encode(version).decode()[:40]
            raise ReplayError(
                f"replay version {shown}; this teamplay reads versions "
                f"{', '.join(map(str, READS))}",
                place,
            )
        header_type, frame_type = SCHEMAS[version]
        self.frame_type = frame_type  # type: ignore[assignment]
        header = cast(Header, _decode(line, header_type, place, "the header"))
        if header.seed > MAX_SEED:
            raise ReplayError(f"the header: `seed` is past 64 bits (at most {MAX_SEED})", place)
        try:
            rules = _rules_of(header.rules)
        except (MatchFileError, TypeError, ValueError) as exc:
            raise ReplayError(f"the header's rules: {exc}", place) from None
        robots = header.robots
        if len(robots) > 2 * rules.team_size:
            raise ReplayError(
                f"the header lists {len(robots)} robots; its rules field at most "
                f"{2 * rules.team_size}",
                place,
            )
        for k, robot in enumerate(robots):
            if robot.player >= rules.team_size:
                raise ReplayError(
                    f"the header's `robots[{k}].player` is {robot.player}; its rules field "
                    f"players 0 to {rules.team_size - 1}",
                    place,
                )
        self.most = rules.steps + 1 if version >= 2 else rules.steps
        self.frame_cells = len(robots) + FRAME_COST
        if self.most * self.frame_cells > MAX_CELLS:
            robots_text = f"{len(robots)} robot{'s' * (len(robots) != 1)}"
            raise ReplayError(
                f"the header's match is {self.most:,} frames of {robots_text}; a replay holds "
                f"at most {MAX_CELLS:,} robot-frames (each frame counting {FRAME_COST} more: "
                f"{MAX_CELLS // self.frame_cells:,} frames of {robots_text})",
                place,
            )
        teams = header.teams
        self.limits = [
            None if team is None else (len(team.roles), len(team.branches))
            for team in (teams[SIDES.index(r.side)] for r in robots)
        ]
        return header

    def _check_frame(self, frame: Frame, index: int, place: Place) -> None:
        """What the schema cannot say: a frame against the header."""
        robots = len(self.limits)
        if len(frame.robots) != robots:
            raise ReplayError(
                f"frame {index}: `robots` has {len(frame.robots)}; the header lists {robots}",
                place,
            )
        trace = getattr(frame, "trace", None)
        if not trace:
            return
        for key, raw in trace.items():
            i = int(key)
            if i >= robots:
                raise ReplayError(
                    f"frame {index}: a `trace` record for robot {key!r}, which the header "
                    f"does not list",
                    place,
                )
            problem = record_problem(raw, self.limits[i])
            if problem is not None:
                raise ReplayError(f"frame {index}: `trace.{key}`: {problem}", place)
            trace[key] = raw.copy()  # (not the whole line it was read from)


def _decode(line: bytes, kind: type[_T], place: Place, what: str) -> _T:
    """`line` as a `kind`, or the ReplayError that says which field is wrong."""
    try:
        return msgspec.json.decode(line, type=kind)
    except msgspec.ValidationError as exc:
        raise ReplayError(f"{what}: {_invalid(exc)}", place) from None
    except msgspec.DecodeError as exc:
        raise ReplayError(f"not JSON: {exc}", place) from None
    except RecursionError:
        raise ReplayError(f"{what}: JSON nested too deeply for this reader", place) from None


def _invalid(exc: msgspec.ValidationError) -> str:
    """msgspec's "Expected `int`, got `str` - at `$.rules.step`" as "`rules.step`: expected
    `int`, got `str`" (a mapping's key: "a key of `trace`: ...")."""
    reason, _, where = str(exc).partition(" - at `")
    reason = reason[:1].lower() + reason[1:]
    where = where.removesuffix("`")
    if where.startswith("key` in `"):
        field = where.removeprefix("key` in `").removeprefix("$").removeprefix(".")
        return f"a key of `{field}`: {reason}"
    field = where.removeprefix("$").removeprefix(".")
    return f"`{field}`: {reason}" if field else reason


def _rules_of(record: RulesRecord) -> Rules:
    """The header's rules as `Rules`, each in its range (`validate_rules`)."""
    values = {f: getattr(record, f) for f in record.__struct_fields__}
    values = {
        k: tuple(tuple(v) if isinstance(v, list) else v for v in value)
        if isinstance(value, list)
        else value
        for k, value in values.items()
    }
    rules = Rules(**values)
    validate_rules(rules)
    return rules
