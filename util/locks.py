"""One run at a time on an output: a tournament's, a training's or an experiment's folder (or
model file) is locked while a run writes it, so that a second run on it stops at once with one
line instead of mixing its files with the first's. The lock is the operating system's (through
`filelock`): it goes with the process, however that ends (even SIGKILL), so no stale lock is
ever left to clear by hand."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager, suppress
from pathlib import Path

from .errors import OutputError
from .files import cannot_write

LOCK_NAME = ".teamplay.lock"  # the lock of a folder, inside it


def lock_path(path: Path, folder: bool) -> Path:
    """The lock file of an output: inside a folder, or beside a file (`.NAME.lock`)."""
    return path / LOCK_NAME if folder else path.with_name(f".{path.name}.lock")


@contextmanager
def locked(path: str | Path, what: str, folder: bool = True) -> Iterator[Path]:
    """While the block runs, no other teamplay run may write `path` (a folder, made if need
    be, or a file with `folder=False`): one that tries gets an `OutputError` naming it, before
    any work. The lock file is removed when the block ends."""
    from filelock import FileLock, Timeout

    path = Path(path)
    try:
        if folder:
            path.mkdir(parents=True, exist_ok=True)
        where = lock_path(path, folder)
        lock = FileLock(where, timeout=0)
        lock.acquire()
    except Timeout:
        raise OutputError(
            f"{path}: cannot write {what}: another teamplay run is writing there now (wait for "
            "it to end, or give another place)"
        ) from None
    except OSError as exc:
        raise cannot_write(path, what, exc) from None
    try:
        yield path
    finally:
        with suppress(OSError):  # (removed while held: the next run makes a new one)
            where.unlink(missing_ok=True)
        lock.release()
