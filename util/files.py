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


def shipped_files(package: str) -> dict[str, Path]:
    """The YAML files a data package ships, by name (file stem)."""
    from importlib import resources

    folder = Path(str(resources.files(package)))
    return {p.stem: p for p in sorted(folder.glob("*.yaml"))}


def find_file(spec: str, shipped: dict[str, Path], what: str, kind: str = "") -> Path:
    """A path to a `what` file, or the name of a shipped one (a shipped `kind`, if named);
    a clear error naming the closest."""
    from .errors import Place, TeamplayError
    from .names import did_you_mean

    path = Path(spec)
    if path.suffix in (".yaml", ".yml") or path.exists():
        if not path.is_file():
            raise TeamplayError(f"no such {what} file", Place(spec))
        return path
    if spec in shipped:
        return shipped[spec]
    close = did_you_mean(spec, shipped)
    hint = f"; {close}" if close else ""
    raise TeamplayError(
        f"no {what} file or shipped {kind or what} named {spec!r}{hint} "
        f"(shipped: {', '.join(shipped)})"
    )
