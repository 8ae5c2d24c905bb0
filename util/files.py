"""Writing files so that nothing a user made is ever left half-written."""

from __future__ import annotations

import glob
import os
import re
import signal
import tempfile
import threading
from collections.abc import Iterator, Sequence
from contextlib import contextmanager, suppress
from pathlib import Path

from .errors import OutputError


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
    fd, temp = temporary_beside(path, suffix)
    os.close(fd)
    try:
        yield temp
        os.chmod(temp, ordinary_mode())
        os.replace(temp, path)
    finally:
        Path(temp).unlink(missing_ok=True)


def temporary_beside(path: Path, suffix: str = "") -> tuple[int, str]:
    """A new temporary file beside `path` that is then moved onto it: (descriptor, name). The
    name, `.NAME.PID.xxxxxxxx[suffix]`, holds the writer's process id, so that what a killed
    writer left (SIGKILL cannot be handled) is removed here, by the next write of `path`."""
    _remove_stale_temporaries(path)
    return tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=suffix, dir=path.parent)


def _temporary_pattern(path: Path) -> re.Pattern[str]:
    """The names `temporary_beside` gives, whatever their suffix; group 1 is the pid."""
    return re.compile(re.escape(f".{path.name}.") + r"(\d+)\.[A-Za-z0-9_]{8}(\.[A-Za-z0-9.]*)?")


def _temporaries(path: Path) -> dict[Path, int]:
    """The temporary files `temporary_beside` made for `path` that are there now, each with
    its writer's process id."""
    pattern = _temporary_pattern(path)
    found = {}
    for sibling in path.parent.glob(glob.escape(f".{path.name}.") + "*"):
        named = pattern.fullmatch(sibling.name)
        if named:
            found[sibling] = int(named.group(1))
    return found


def _remove_stale_temporaries(path: Path) -> None:
    """Remove the temporary files of `path` whose writer (process PID) is gone."""
    if os.name != "posix":  # (elsewhere there is no harmless way to ask about a process)
        return
    try:
        temporaries = _temporaries(path)
    except OSError:
        return
    for temporary, pid in temporaries.items():
        if not _alive(pid):
            with suppress(OSError):  # (not ours to remove after all: leave it)
                temporary.unlink(missing_ok=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


NAME_MAX = 255  # bytes in one file name, on every common file system
# what a temporary name adds to the file's: ".NAME.PID.xxxxxxxx" and a suffix of up to 8
TEMPORARY_EXTRA = 1 + 1 + 7 + 1 + 8 + 8


def os_reason(exc: OSError) -> str:
    """What went wrong, in the system's words: "No space left on device"."""
    return (exc.strerror or str(exc)).rstrip(".")


def cannot_write(path: str | Path, what: str, exc: OSError, kept: str = "") -> OutputError:
    """The one line for an output that failed: where, what, why, and what was kept."""
    more = f"; {kept}" if kept else ""
    return OutputError(f"{path}: cannot write {what}: {os_reason(exc)}{more}")


def _probe(folder: Path, path: Path, what: str) -> None:
    """Make and remove a file in `folder`: the one sure test that it can be written."""
    try:
        fd, name = tempfile.mkstemp(prefix=".teamplay-probe-", dir=folder)
        os.close(fd)
        os.unlink(name)
    except OSError as exc:
        raise cannot_write(path, what, exc) from None


def check_output(path: str | Path, what: str) -> Path:
    """Before the work: `path` can be written as a file (its folder exists and takes files, it
    is not a folder, its name is not too long); else a clear `OutputError`."""
    try:
        return _check_output(Path(path), what)
    except OSError as exc:  # (a folder's name too long, a loop of links...)
        raise cannot_write(path, what, exc) from None


def _check_output(path: Path, what: str) -> Path:
    folder = path.parent
    longest = NAME_MAX - TEMPORARY_EXTRA  # (the file is written under a longer name first)
    if len(os.fsencode(path.name)) > longest:  # (first: asking about such a name fails)
        raise OutputError(
            f"{str(path)[:60]}...: cannot write {what}: the file name is too long "
            f"({len(os.fsencode(path.name))} bytes; at most {longest})"
        )
    if path.is_dir():
        raise OutputError(f"{path}: cannot write {what}: it is a folder, not a file")
    if not folder.exists():
        raise OutputError(f"{path}: cannot write {what}: folder {str(folder)!r} does not exist")
    if not folder.is_dir():
        raise OutputError(f"{path}: cannot write {what}: {str(folder)!r} is not a folder")
    _probe(folder, path, what)
    return path


def check_output_folder(folder: str | Path, what: str) -> Path:
    """Before the work: `folder` is, or can be made, a folder that takes files."""
    try:
        return _check_output_folder(Path(folder), what)
    except OSError as exc:
        raise cannot_write(folder, what, exc) from None


def _check_output_folder(folder: Path, what: str) -> Path:
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{folder}: cannot write {what}: it is a file, not a folder")
    existing = folder
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        raise OutputError(f"{folder}: cannot write {what}: {str(existing)!r} is not a folder")
    _probe(existing, folder, what)
    return folder


def _same(a: Path, b: Path) -> bool:
    """Whether two paths name one file (an existing one by its identity: a link, another
    spelling, a hard link; otherwise by its resolved path)."""
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
        return a.resolve() == b.resolve()
    except (OSError, ValueError):  # (a name the system cannot look up: it names nothing here)
        return False


def check_not_inputs(
    outputs: Sequence[tuple[str | Path | None, str]], inputs: Sequence[tuple[str | Path, str]]
) -> None:
    """Before the work: no output of a command is one of its inputs, nor another of its
    outputs (each output and input is `(path, what it is)`; an output None is not written); a
    clear `OutputError` for the first that is, so that a command never replaces what it reads
    (or writes one file twice)."""
    given = [(Path(path), what) for path, what in outputs if path is not None]
    for n, (path, what) in enumerate(given):
        for other, other_what in [*((Path(p), w) for p, w in inputs), *given[:n]]:
            if _same(path, other):
                raise OutputError(
                    f"{path}: cannot write {what}: it is {other_what} of the same command "
                    "(give the output another name)"
                )


def kept_elsewhere(name: str) -> Path:
    """A new folder for work that could not be written where it was meant to go: under the
    system's temporary folder (TMPDIR), else the current one. Raises OSError when neither
    takes it."""
    error: OSError | None = None
    for base in (None, "."):
        try:
            short = name[:40]  # (the name a user gave may be as long as a file system takes)
            return Path(tempfile.mkdtemp(prefix=f"teamplay-kept-{short}-", dir=base))
        except OSError as exc:
            error = exc
    assert error is not None
    raise error


@contextmanager
def no_temporaries_left(path: str | Path) -> Iterator[None]:
    """On a failure in the block, remove the temporary files a writer of `path` left beside
    it (named `.NAME.*`, as `atomic_output` and the replay writer name theirs)."""
    path = Path(path)
    before = set(_temporaries(path)) if path.parent.is_dir() else set()
    try:
        yield
    except BaseException:
        if path.parent.is_dir():
            for left in set(_temporaries(path)) - before:
                left.unlink(missing_ok=True)
        raise


def write_text_atomically(path: str | Path, text: str) -> None:
    with atomic_output(path) as temp, open(temp, "w", encoding="utf-8", newline="") as handle:
        handle.write(text)


@contextmanager
def interrupts_deferred() -> Iterator[None]:
    """Hold Ctrl-C and SIGTERM until the block is done, then act on them: for writes that
    must finish.

    Outside the main thread (where signals cannot be handled) the block simply runs.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    numbers = (signal.SIGINT, signal.SIGTERM)
    previous = {n: signal.signal(n, lambda number, frame: caught.append(number)) for n in numbers}
    try:
        yield
    finally:
        for name, handler in previous.items():
            signal.signal(name, handler)
    for number in dict.fromkeys(caught):
        handler = previous[signal.Signals(number)]
        if callable(handler):
            handler(number, None)
        elif handler == signal.SIG_DFL:
            os.kill(os.getpid(), number)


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
