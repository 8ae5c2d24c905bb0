"""Running a command in a child process and reading its peak memory: bad input must be refused
before anything big is allocated."""

from __future__ import annotations

import subprocess
import sys

_CHILD = """
import sys
from teamplay.cli.main import main
from tests.bounded import peak_mb
code = main(sys.argv[1:])
print(f"PEAK {peak_mb()}", file=sys.stderr)
sys.exit(code)
"""


def peak_mb() -> int:
    """This process's peak resident memory in MB since it started its program (VmHWM: unlike
    getrusage's, it does not count what the parent had when it forked)."""
    with open("/proc/self/status", encoding="ascii") as status:
        for line in status:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) // 1024
    raise AssertionError("no VmHWM in /proc/self/status")


def run_bounded(argv: list[str]) -> tuple[int, list[str], int]:
    """(exit code, stderr lines but the last, peak resident memory in MB) of `teamplay argv`."""
    done = subprocess.run(
        [sys.executable, "-c", _CHILD, *argv], capture_output=True, text=True, check=False
    )
    lines = done.stderr.strip().splitlines()
    assert lines and lines[-1].startswith("PEAK "), done.stderr
    return done.returncode, lines[:-1], int(lines[-1].split()[1])
