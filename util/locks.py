"""One run at a time on an output: a tournament's, a training's or an experiment's folder (or
model file) is locked while a run writes it, so that a second run on it stops at once with one
line instead of mixing its files with the first's. The lock is the operating system's (through
`filelock`, on a file in the temporary folder named by the output's full path): it goes with
the process, however that ends (even SIGKILL), so no stale lock is ever left to clear by hand.
Two names of one folder (a link, `./out` and `out`) are one lock."""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager, suppress
from pathlib import Path

from .errors import OutputError
from .files import cannot_write


def lock_path(path: Path) -> Path:
    """The lock file of an output (a folder or a file): in the system's temporary folder,
    named by the output's full path, so that nothing is added beside a user's files (and a
    run killed outright leaves no file there, only an unlocked one here)."""
    import hashlib
    import tempfile

    try:
        where = str(path.resolve())
    except (OSError, ValueError):  # (a path the system cannot look up: as given)
        where = str(path.absolute())
    user = os.getuid() if hasattr(os, "getuid") else 0
    folder = Path(tempfile.gettempdir()) / f"teamplay-locks-{user}"
    digest = hashlib.sha256(where.encode("utf-8", "surrogateescape")).hexdigest()[:32]
    return folder / f"{digest}.lock"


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
        where = lock_path(path)
        where.parent.mkdir(mode=0o700, exist_ok=True)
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
