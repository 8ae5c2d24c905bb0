"""Writing files so that nothing a user made is ever left half-written."""

from __future__ import annotations

import os
import signal
import tempfile
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


def ordinary_mode() -> int:
    """The mode a plainly created file gets (0o666 less the umask); mkstemp makes 0o600."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@contextmanager
def atomic_output(path: str | Path, suffix: str = "") -> Iterator[str]:
    """Yield a temporary name beside `path`; on success it replaces `path` in one step.

    On any failure (or Ctrl-C) the temporary file is removed and `path` is untouched.
    `suffix` helps writers that choose the format by the name's ending.
    """
    path = Path(path)
    fd, temp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix, dir=path.parent)
    os.close(fd)
    try:
        yield temp
        os.chmod(temp, ordinary_mode())
        os.replace(temp, path)
    finally:
        Path(temp).unlink(missing_ok=True)


def write_text_atomically(path: str | Path, text: str) -> None:
    with atomic_output(path) as temp, open(temp, "w", encoding="utf-8", newline="") as handle:
        handle.write(text)


@contextmanager
def interrupts_deferred() -> Iterator[None]:
    """Hold Ctrl-C until the block is done, then raise it: for writes that must finish.

    Outside the main thread (where signals cannot be handled) the block simply runs.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda number, frame: caught.append(number))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if caught and previous not in (signal.SIG_IGN, None):
        raise KeyboardInterrupt
