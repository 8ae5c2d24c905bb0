"""Replay files: every step of a match as JSON Lines, readable by any tool (docs/engine.md).

Line 1 is a header (format, version, seed, teams, rules, the robot roster); then one line per step
(`{"step", "t", "ball", "robots", "score", "events"}` with robots in roster order as
`[x, y, heading]`); the last line is `{"result": ...}`. A path ending in `.gz` is gzip-compressed.
The file is written to a temporary name and moved into place when the match ends, so an
interrupted match never leaves a half-written replay under the requested name.
"""

from __future__ import annotations

import gzip
import json
import os
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from teamplay.util.errors import Place, ReplayError
from teamplay.util.files import ordinary_mode

from .match import MatchResult
from .world import World

FORMAT = "teamplay-replay"
VERSION = 1
_DIGITS = 5  # 10 micrometres and 10 microradians: far below anything a robot can sense


class _Output:
    """Text out to a temporary file, gzip-compressed for `.gz` (mtime 0: same bytes every run)."""

    def __init__(self, path: Path):
        fd, self.temp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
        self.raw = os.fdopen(fd, "wb")
        self.gz = (
            gzip.GzipFile(fileobj=self.raw, mode="wb", mtime=0) if path.suffix == ".gz" else None
        )

    def write(self, text: str) -> None:
        (self.gz or self.raw).write(text.encode("utf-8"))

    def close(self) -> None:
        if self.gz is not None:
            self.gz.close()
        self.raw.close()


class ReplayWriter:
    """Records a match to `path` (see the module docstring for the format)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        if not self.path.parent.exists():
            raise ReplayError("folder does not exist", Place(str(self.path.parent)))
        self._out: _Output | None = None

    def start(self, header: dict[str, Any]) -> None:
        self._out = _Output(self.path)
        self._write(header)

    def frame(self, world: World, step: int, time: float, score: Sequence[int], events) -> None:
        robots = [
            [round(x, _DIGITS), round(y, _DIGITS), round(h, _DIGITS)]
            for x, y, h in zip(world.x, world.y, world.heading)
        ]
        self._write(
            {
                "step": step,
                "t": round(time, 6),
                "ball": [round(world.ball_x, _DIGITS), round(world.ball_y, _DIGITS)],
                "robots": robots,
                "score": list(score),
                "events": [e.as_dict() for e in events],
            }
        )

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
        if self._out is not None:
            self._out.close()
            Path(self._out.temp).unlink(missing_ok=True)
            self._out = None

    def _started(self) -> _Output:
        if self._out is None:
            raise RuntimeError("the replay was not started")
        return self._out

    def _write(self, record: dict[str, Any]) -> None:
        self._started().write(json.dumps(record, separators=(",", ":")) + "\n")


@dataclass(frozen=True)
class Replay:
    header: dict[str, Any]
    frames: list[dict[str, Any]]
    result: dict[str, Any] | None

    @property
    def robots(self) -> list[dict[str, Any]]:
        return self.header["robots"]

    @property
    def rules(self) -> dict[str, Any]:
        return self.header["rules"]


def read_replay(path: str | Path) -> Replay:
    """Read a replay file, with a clear error for anything that is not one."""
    path = Path(path)
    name = str(path)
    try:
        if path.suffix == ".gz":
            with gzip.open(path, "rt", encoding="utf-8") as handle:
                lines = handle.read().splitlines()
        else:
            lines = path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise ReplayError("no such file", Place(name)) from None
    except (OSError, UnicodeDecodeError, EOFError) as exc:
        raise ReplayError(f"cannot read replay: {exc}", Place(name)) from None
    if not lines:
        raise ReplayError("empty file, not a replay", Place(name))
    records = []
    for number, line in enumerate(lines, start=1):
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError as exc:
            raise ReplayError(f"not JSON: {exc.msg}", Place(name, number, exc.colno)) from None
    header = records[0]
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise ReplayError(
            f"not a {FORMAT} file (line 1 has no matching `format`)", Place(name, 1, 1)
        )
    if header.get("version") != VERSION:
        raise ReplayError(
            f"replay version {header.get('version')!r}; this teamplay reads version {VERSION}",
            Place(name, 1, 1),
        )
    result = None
    if len(records) > 1 and isinstance(records[-1], dict) and "result" in records[-1]:
        result = records.pop()["result"]
    frames = records[1:]
    for number, frame in enumerate(frames, start=2):
        if not isinstance(frame, dict) or not {"step", "ball", "robots"} <= frame.keys():
            raise ReplayError("a frame needs `step`, `ball` and `robots`", Place(name, number, 1))
    return Replay(header=header, frames=frames, result=result)
