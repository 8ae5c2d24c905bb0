"""teamplay: write a robot-soccer team as a strategy file, play it, test it, let it learn.

The names a user imports; everything else lives in the layers below (docs/architecture.md):

    from teamplay import Match, Rules, compile_file
    home = compile_file("mine.yaml")
    away = compile_file("schema-new-hetero")
    result = Match(home, away, rules=Rules(duration=120), seed=1).run()

    replay = read_replay("match.jsonl.gz")  # typed records: replay.header.home, frame.ball
    for frame, records in zip(replay.frames, replay.decisions()): ...
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from teamplay.dsl.pipeline import check_file, compile_file
from teamplay.engine.match import Match, MatchResult
from teamplay.engine.replay import Replay, read_replay
from teamplay.engine.rules import Fault, Rules
from teamplay.util.errors import ReplayError

try:
    __version__ = version("teamplay")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0+unknown"

__all__ = [
    "Fault",
    "Match",
    "MatchResult",
    "Replay",
    "ReplayError",
    "Rules",
    "__version__",
    "check_file",
    "compile_file",
    "read_replay",
]
