"""Small disks for tests: a command run with a folder that is a real, tiny file system.

The command runs in a mount namespace of its own (`unshare --mount --map-root-user`, Linux)
where a tmpfs of `size` bytes (or a read-only one) is mounted on the folder: the kernel itself
fails the writes (ENOSPC, EROFS), for root as for anyone, whatever code does the writing. The
namespace (and the tmpfs) ends with the command, so what the command left on the disk is
copied out first. A machine that cannot make such a disk fails the test that asks for one.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

_SCRIPT = r"""
mount -t tmpfs -o "$TP_MOUNT" tmpfs "$TP_DISK" || exit 99
cd "$TP_CWD" || exit 99
: > "$TP_KEPT.mounted"
if [ -n "$TP_STDOUT" ]; then "$@" > "$TP_STDOUT"; else "$@"; fi
rc=$?
cp -a "$TP_DISK/." "$TP_KEPT/"
exit $rc
"""


@dataclass
class Run:
    returncode: int
    out: str
    err: str
    disk: Path  # a copy of what the command left on the small disk

    def error_lines(self) -> list[str]:
        """stderr without progress bars."""
        return [
            line for line in self.err.replace("\r", "\n").splitlines() if line and "%|" not in line
        ]

    def temporaries(self) -> list[Path]:
        """Files a writer left behind under a hidden temporary name (`.NAME.xxxx`)."""
        return [p for p in self.disk.rglob(".*") if p.is_file()]


def teamplay(*args: str) -> list[str]:
    return [sys.executable, "-m", "teamplay.cli.main", *args]


def on_small_disk(
    tmp_path: Path,
    command: list[str],
    size: str = "4k",
    read_only: bool = False,
    stdout: str = "",
    env: dict[str, str] | None = None,
    timeout: float = 300,
) -> Run:
    """Run `command` (in `tmp_path`) with `tmp_path/disk` a tmpfs of `size` (or read-only);
    `stdout` names a file for its output (on the disk, say). Returns what it said and a copy
    of what it left on the disk in `tmp_path/kept`."""
    disk, kept = tmp_path / "disk", tmp_path / "kept"
    shutil.rmtree(kept, ignore_errors=True)
    mounted = tmp_path / "kept.mounted"
    mounted.unlink(missing_ok=True)
    disk.mkdir(exist_ok=True)
    kept.mkdir()
    options = f"size={size},mode=0777" + (",ro" if read_only else "")
    environment = {
        **os.environ,
        "TP_MOUNT": options,
        "TP_DISK": str(disk),
        "TP_KEPT": str(kept),
        "TP_CWD": str(tmp_path),
        "TP_STDOUT": stdout,
        **(env or {}),
    }
    unshare = shutil.which("unshare")
    assert unshare is not None, "a small disk needs util-linux's unshare (Linux)"
    process = subprocess.run(
        [unshare, "--mount", "--map-root-user", "sh", "-c", _SCRIPT, "sh", *command],
        capture_output=True,
        text=True,
        env=environment,
        timeout=timeout,
    )
    assert mounted.exists(), f"could not make a small disk: {process.stderr}"
    return Run(process.returncode, process.stdout, process.stderr, kept)
