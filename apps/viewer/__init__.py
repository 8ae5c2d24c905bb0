"""`teamplay view`: a replay as one self-contained HTML page that plays the match.

The page (viewer.html, viewer.css, viewer.js in this package) needs no network and no build
step and works from `file://`: the replay rides inside it, gzip-compressed and base64-encoded,
and the page unpacks it with the browser's own DecompressionStream. With a traced replay it
shows, for any robot at any step, its role and why: the auction step that gave it, its price
against the best rival's, the hysteresis, the behaviour's branch with its file and line, what
it broadcast and its learned action values; the timeline marks where a role meant for one
robot was held by two (`apps/roles.py`).

A replay is a file people send each other, so the page cannot run what it reads: the replay
is read and checked first (`engine/replay.py`: only records its writer could have written
reach the page, and only the lines it read); the script puts every string from it into the
page as text, never as markup; the marks' JSON cannot end its `<script>` (`<`, `>`, `&`,
U+2028 and U+2029 are escaped); and the page's Content-Security-Policy lets run only its own
script and style (by their sha256) and fetch nothing (`default-src 'none'`).
"""

from __future__ import annotations

import base64
import hashlib
import io
import re
import zlib
from importlib import resources
from pathlib import Path
from typing import IO, Any

from teamplay.dsl.trace import as_version, read_trace
from teamplay.engine.replay import VERSION, Decisions, scan_replay
from teamplay.engine.replay_schema import Frame, Header
from teamplay.util.files import atomic_output

from ..roles import Agreement

COMPRESSION = 6  # the embedded replay's gzip level
CHUNK = 3 * (1 << 16)  # bytes base64-encoded at a time (a multiple of 3: no padding inside)


def _asset(name: str) -> str:
    return resources.files(__package__).joinpath(name).read_text(encoding="utf-8")


def script_json(value: Any) -> str:
    """JSON that is safe inside a `<script>` element: no `<`, `>` or `&` (so no `</script>`
    or `<!--`), and no U+2028/U+2029 (line ends to older JavaScript)."""
    import json

    text = json.dumps(value, ensure_ascii=False)
    for char, escaped in _SCRIPT_ESCAPES.items():
        text = text.replace(char, escaped)
    return text


_SCRIPT_ESCAPES = {
    "<": "\\u003c",
    ">": "\\u003e",
    "&": "\\u0026",
    "\u2028": "\\u2028",
    "\u2029": "\\u2029",
}


def escape_html(text: str) -> str:
    """Text for an HTML element's content or a quoted attribute."""
    return (
        text.replace("&", "&amp;")
        .replace("<", "&lt;")
        .replace(">", "&gt;")
        .replace('"', "&quot;")
        .replace("'", "&#39;")
    )


def _sha256(text: str) -> str:
    return "sha256-" + base64.b64encode(hashlib.sha256(text.encode("utf-8")).digest()).decode()


def policy(script: str, style: str) -> str:
    """The page's Content-Security-Policy: nothing from anywhere (`default-src 'none'`), but
    its own inline script and style, named by their hashes."""
    return (
        f"default-src 'none'; script-src '{_sha256(script)}'; style-src '{_sha256(style)}'; "
        "base-uri 'none'; form-action 'none'"
    )


def _write_page(replay_path: Path, out: IO[str]) -> None:
    packer = zlib.compressobj(COMPRESSION, zlib.DEFLATED, 31)  # gzip, no name, no time
    packed: list[bytes] = []
    # the decision records checked too, before the page (a ReplayError naming frame and
    # field); an older trace is embedded as this version writes it, the records the page reads
    trace = read_trace(replay_path)
    converted = trace.replay.traced and trace.replay.version != VERSION
    if converted:
        packed.extend(packer.compress(line) for line in as_version(trace, VERSION))
    del trace

    def pack(line: bytes) -> None:
        if not converted:
            packed.append(packer.compress(line))

    agreement: list[Agreement] = []
    carried: list[Decisions] = []

    def frame(header: Header, index: int, record: Frame) -> None:
        if not agreement:
            agreement.append(Agreement(header.teams, header.robots))
            carried.append(Decisions(len(header.robots)))
        agreement[0].feed(index, carried[0].after(record))

    # one pass: the replay checked (frames not kept), the marks found, the lines packed
    replay = scan_replay(replay_path, frame, pack, keep=False)
    packed.append(packer.flush())
    header = replay.header
    step = header.rules.step
    marks = [
        {
            "side": d.side,
            "role": d.role,
            "start": d.start,
            "end": d.end,
            "players": d.robots,
            "seconds": round(d.seconds(step), 3),
        }
        for d in (agreement[0].close() if agreement else [])
    ]
    title = f"{header.home} v {header.away}, seed {header.seed}"
    script, style = _asset("viewer.js"), _asset("viewer.css")
    values = {
        "TITLE": escape_html(title),
        "POLICY": escape_html(policy(script, style)),
        "STYLE": style,
        "SCRIPT": script,
        "MARKS": script_json(marks),
    }
    # one pass: a value holding "{{...}}" (a team's name) is not a slot
    before, after = _asset("viewer.html").split("{{REPLAY}}")
    fill = re.compile(r"\{\{([A-Z]+)\}\}")
    out.write(fill.sub(lambda m: values[m.group(1)], before))
    data = b"".join(packed)
    packed.clear()
    for at in range(0, len(data), CHUNK):
        out.write(base64.b64encode(data[at : at + CHUNK]).decode("ascii"))
    out.write(fill.sub(lambda m: values[m.group(1)], after))


def page(replay_path: str | Path) -> str:
    """The viewer page of a replay file, as HTML text."""
    out = io.StringIO()
    _write_page(Path(replay_path), out)
    return out.getvalue()


def write_viewer(replay_path: str | Path, out: str | Path) -> Path:
    """Write the viewer page of a replay (atomically, as it is made); returns its path."""
    out = Path(out)
    with atomic_output(out) as temp, open(temp, "w", encoding="utf-8", newline="") as handle:
        _write_page(Path(replay_path), handle)
    return out
