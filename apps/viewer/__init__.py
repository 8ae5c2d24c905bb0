"""`teamplay view`: a replay as one self-contained HTML page that plays the match.

The page (viewer.html, viewer.css, viewer.js in this package) needs no network and no build
step and works from `file://`: the replay rides inside it, gzip-compressed and base64-encoded,
and the page unpacks it with the browser's own DecompressionStream. With a traced replay it
shows, for any robot at any step, its role and why: the auction step that gave it, its price
against the best rival's, the hysteresis, the behaviour's branch with its file and line, what
it broadcast and its learned action values; the timeline marks where a role meant for one
robot was held by two (`apps/roles.py`).
"""

from __future__ import annotations

import base64
import gzip
import json
import re
from importlib import resources
from pathlib import Path

from teamplay.dsl.trace import as_version, read_trace
from teamplay.engine.replay import VERSION
from teamplay.util.files import write_text_atomically

from ..roles import doubled


def _asset(name: str) -> str:
    return resources.files(__package__).joinpath(name).read_text(encoding="utf-8")


def page(replay_path: str | Path) -> str:
    """The viewer page of a replay file, as HTML text."""
    path = Path(replay_path)
    trace = read_trace(path)  # checks the file, its decision records too, before the page
    replay = trace.replay
    if replay.version == VERSION or not replay.traced:
        raw = path.read_bytes()
        packed = raw if path.suffix == ".gz" else gzip.compress(raw, mtime=0)
    else:  # an older trace: its records as the page reads them
        packed = gzip.compress(as_version(trace, VERSION), mtime=0)
    step = replay.rules["step"]
    marks = [
        {
            "side": d.side,
            "role": d.role,
            "start": d.start,
            "end": d.end,
            "players": d.robots,
            "seconds": round(d.seconds(step), 3),
        }
        for d in doubled(replay)
    ]
    title = f"{replay.header['home']} v {replay.header['away']}, seed {replay.header['seed']}"
    data = base64.b64encode(packed).decode("ascii")
    values = {
        "TITLE": _escape(title),
        "STYLE": _asset("viewer.css"),
        "SCRIPT": _asset("viewer.js"),
        "MARKS": json.dumps(marks).replace("</", "<\\/"),  # never ends its <script>
        "REPLAY": data,
    }
    # one pass: a value holding "{{...}}" (a team's name) is not a slot
    return re.sub(r"\{\{([A-Z]+)\}\}", lambda m: values[m.group(1)], _asset("viewer.html"))


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def write_viewer(replay_path: str | Path, out: str | Path) -> Path:
    """Write the viewer page of a replay (atomically); returns its path."""
    out = Path(out)
    write_text_atomically(out, page(replay_path))
    return out
