"""The fuzzer in the suite: every target, a few dozen inputs each in the normal run (the same
ones every run), ten thousand behind the `slow` marker; `make fuzz` runs the long one target by
target with the figures (docs/reliability.md). Every input either passes or is refused with
clear lines, exit 2 (or lint's 1); an exception out of a command fails the test."""

from __future__ import annotations

import pytest

from tests.fuzz.runner import fuzz
from tests.fuzz.targets import TARGETS

FAST = {
    "strategy": 40,
    "formula": 40,
    "rules": 60,
    "scenario": 8,
    "replay": 60,
    "replay-view": 30,
    "replay-render": 30,
    "model": 80,
    "scenario-play": 12,
    "env": 30,
}


def _report(found: dict) -> str:
    return "\n\n".join(f"{f['what']}\ninput: {f['input']!r}" for f in found["failures"])


@pytest.mark.parametrize("name", sorted(TARGETS))
def test_fuzz_fast(name):
    found = fuzz(name, FAST[name], derandomize=True)
    assert found["inputs"] == FAST[name]
    assert found["tracebacks"] == 0, _report(found)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(TARGETS))
def test_fuzz_long(name):
    found = fuzz(name, 10_000)
    assert found["inputs"] == 10_000
    assert found["tracebacks"] == 0 and found["hangs"] == 0, _report(found)
