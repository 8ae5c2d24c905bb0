"""The one process pool: workers that leave Ctrl-C and SIGTERM to the parent (and end with it),
stopped at once on failure or interrupt."""

from __future__ import annotations

import multiprocessing
from collections.abc import Iterator
from contextlib import contextmanager
from multiprocessing.pool import Pool

from teamplay.util.files import interrupts_deferred
from teamplay.util.stopping import as_worker, signals_held


@contextmanager
def worker_pool(workers: int) -> Iterator[Pool]:
    """`workers` processes; on any failure or interrupt in the block they are terminated (their
    matches and all), otherwise closed; either way joined before the block is left. A second
    Ctrl-C or SIGTERM while they are being stopped waits until they are."""
    with signals_held():  # (a worker is born with them held, until it has its own handlers)
        pool = multiprocessing.Pool(workers, initializer=as_worker)
    try:
        yield pool
    except BaseException:
        with interrupts_deferred():
            pool.terminate()
            pool.join()
        raise
    else:
        with interrupts_deferred():
            pool.close()
            pool.join()
