"""Stopping cleanly: SIGTERM (what schedulers and `kill` send) is raised like Ctrl-C, so every
cleanup runs, every worker is stopped and every finished piece of work is kept; workers leave
both signals to the parent and end with it."""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

EXIT_INTERRUPTED, EXIT_TERMINATED = 130, 143  # 128 + the signal's number, as shells report


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where Ctrl-C would be: whatever keeps work on Ctrl-C keeps it here."""


def _raise_terminated(number: int, frame: Any) -> None:
    raise Terminated


def exit_status(stop: BaseException) -> int:
    """130 for Ctrl-C, 143 for SIGTERM."""
    return EXIT_TERMINATED if isinstance(stop, Terminated) else EXIT_INTERRUPTED


def stop_word(stop: BaseException) -> str:
    return "terminated" if isinstance(stop, Terminated) else "interrupted"


@contextmanager
def sigterm_raises() -> Iterator[None]:
    """Within the block, SIGTERM raises `Terminated` (in the main thread; elsewhere a no-op)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _die_with_the_parent() -> None:
    """Linux: this process gets SIGTERM when the process that started it ends, however it
    ends (even SIGKILL), so that no worker is ever left orphaned."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGTERM), 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # pragma: no cover - no prctl here
        pass


STOPPING = {signal.SIGINT, signal.SIGTERM}


@contextmanager
def signals_held() -> Iterator[None]:
    """Hold Ctrl-C and SIGTERM (POSIX) while workers are started: a forked worker would
    otherwise take one with the parent's handlers, before `as_worker` has set its own, and
    print a traceback. What arrived meanwhile is acted on when the block ends."""
    if not hasattr(signal, "pthread_sigmask"):  # pragma: no cover - not POSIX
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, STOPPING)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def as_worker() -> None:
    """In a worker process: Ctrl-C is the parent's to handle (it stops the workers), SIGTERM
    ends the worker at once, and so does the parent's end. (A worker starts with both held,
    `signals_held`: released once its handlers are set.)"""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _die_with_the_parent()
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, STOPPING)


@contextmanager
def sigterm_finishes_work() -> Iterator[None]:
    """In a worker whose work keeps what it did when stopped (training: a checkpoint): within
    the block SIGTERM raises `Terminated`, which that work handles; the worker then leaves
    quietly (SystemExit, no traceback). Outside the block SIGTERM ends it at once."""
    try:
        with sigterm_raises():
            yield
    except KeyboardInterrupt:
        raise SystemExit(EXIT_TERMINATED) from None
