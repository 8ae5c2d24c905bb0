"""What is left running: the processes of a session (a command and every worker it started)."""

from __future__ import annotations

import sys
import time
from pathlib import Path

# teamplay as a terminal's foreground job runs it: Ctrl-C raises KeyboardInterrupt (a test run
# started in the background inherits SIGINT ignored, and a command it starts would too)
TEAMPLAY = [
    sys.executable,
    "-c",
    "import signal, sys; signal.signal(signal.SIGINT, signal.default_int_handler); "
    "from teamplay.cli.main import main; sys.exit(main(sys.argv[1:]))",
]


def in_session(session: int) -> list[int]:
    """The live processes whose session id is `session` (Linux /proc)."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:  # the process ended while we looked
            continue
        state, session_id = fields[0], int(fields[3])
        if session_id == session and state != "Z":
            found.append(int(stat.parent.name))
    return found


def settle(session: int, within: float = 5.0) -> list[int]:
    """The session's processes still alive after up to `within` seconds."""
    deadline = time.monotonic() + within
    while (left := in_session(session)) and time.monotonic() < deadline:
        time.sleep(0.05)
    return left
