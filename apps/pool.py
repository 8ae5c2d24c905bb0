"""The one process pool: workers that leave Ctrl-C to the parent, stopped at once on failure."""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Iterator
from contextlib import contextmanager
from multiprocessing.pool import Pool


def _leave_interrupts_to_the_parent() -> None:
    """In a worker: Ctrl-C is the parent's to handle, so it can cancel cleanly."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@contextmanager
def worker_pool(workers: int) -> Iterator[Pool]:
    """`workers` processes; on any failure or interrupt in the block they are terminated (their
    matches and all), otherwise closed; either way joined before the block is left."""
    pool = multiprocessing.Pool(workers, initializer=_leave_interrupts_to_the_parent)
    try:
        yield pool
    except BaseException:
        pool.terminate()
        raise
    else:
        pool.close()
    finally:
        pool.join()
