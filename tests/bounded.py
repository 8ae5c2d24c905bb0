"""Running a command in a child process and reading its peak memory: bad input must be refused
before anything big is allocated."""

from __future__ import annotations

import subprocess
import sys

_CHILD = """
import resource, sys
from teamplay.cli.main import main
code = main(sys.argv[1:])
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024
print(f"PEAK {peak}", file=sys.stderr)
sys.exit(code)
"""


def run_bounded(argv: list[str]) -> tuple[int, list[str], int]:
    """(exit code, stderr lines but the last, peak resident memory in MB) of `teamplay argv`."""
    done = subprocess.run(
        [sys.executable, "-c", _CHILD, *argv], capture_output=True, text=True, check=False
    )
    lines = done.stderr.strip().splitlines()
    assert lines and lines[-1].startswith("PEAK "), done.stderr
    return done.returncode, lines[:-1], int(lines[-1].split()[1])
