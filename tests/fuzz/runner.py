"""Running a target on many inputs and counting what went wrong: tracebacks (an exception out
of a command, or output that is not clear), hangs (an input that took more than 5 s) and the
peak memory of the process."""

from __future__ import annotations

import random
import signal
import tempfile
import time
import traceback
from pathlib import Path

from hypothesis import HealthCheck, Phase, given, seed, settings

from tests.bounded import peak_mb

from .targets import PAGE_COUNTS, TARGETS

HANG = 5.0  # seconds: an input that takes longer is a hang
STOP = 60.0  # seconds: an input still running is interrupted (and counted as a hang)
BATCH = 500  # inputs a hypothesis run generates


class _Stopped(Exception):
    pass


def _alarm(signum, frame):
    raise _Stopped


def fuzz(name: str, inputs: int, derandomize: bool = False) -> dict:
    """Run `inputs` generated inputs through target `name`; the counts and the first few
    failures."""
    target = TARGETS[name]
    found: dict = {"target": name, "inputs": 0, "tracebacks": 0, "hangs": 0, "failures": []}
    slowest = 0.0
    previous = signal.signal(signal.SIGALRM, _alarm)

    def batch(number: int, size: int):
        @settings(
            max_examples=size,
            database=None,
            deadline=None,
            derandomize=False,
            phases=[Phase.generate],
            suppress_health_check=list(HealthCheck),
        )
        @seed(number if derandomize else random.getrandbits(64))
        @given(target.inputs())
        def one(data):
            nonlocal slowest
            found["inputs"] += 1
            with tempfile.TemporaryDirectory(prefix="teamplay-fuzz-") as work:
                started = time.perf_counter()
                signal.setitimer(signal.ITIMER_REAL, STOP)
                try:
                    target.check(data, Path(work))
                except _Stopped:
                    found["hangs"] += 1
                    _keep(found, data, f"still running after {STOP:g} s")
                except Exception:  # an exception out of a command, or unclear output
                    found["tracebacks"] += 1
                    _keep(found, data, traceback.format_exc(limit=-6))
                finally:
                    signal.setitimer(signal.ITIMER_REAL, 0)
                took = time.perf_counter() - started
                slowest = max(slowest, took)
                if HANG < took < STOP:
                    found["hangs"] += 1
                    _keep(found, data, f"took {took:.1f} s")

        return one

    try:
        # in batches: hypothesis remembers every input of a run (to avoid repeats), which grows
        # a long run's memory by tens of kilobytes an input; each batch starts afresh
        for number, start in enumerate(range(0, inputs, BATCH)):
            batch(number, min(BATCH, inputs - start))()
    finally:
        signal.signal(signal.SIGALRM, previous)
        from .targets import close_browser

        close_browser()
    found["slowest_s"] = round(slowest, 2)
    found["peak_mb"] = peak_mb()
    found["pages"], found["scripts"] = PAGE_COUNTS["loaded"], PAGE_COUNTS["scripts"]
    PAGE_COUNTS.update(written=0, loaded=0, scripts=0)
    return found


def _keep(found: dict, data, what: str) -> None:
    if len(found["failures"]) < 5:
        shown = data if isinstance(data, str) else repr(data[:300])
        found["failures"].append({"input": shown[:3000], "what": what})
