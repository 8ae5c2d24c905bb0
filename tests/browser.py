"""Headless Chromium for the viewer's tests: the system browser (Debian's `chromium`, which
`make browser` installs), driven by Playwright. A missing browser fails the test that needs it,
with what to run; it never skips."""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager

import pytest

NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


def chromium() -> str:
    """The browser's executable: $TEAMPLAY_CHROMIUM, or the first of NAMES on the PATH."""
    chosen = os.environ.get("TEAMPLAY_CHROMIUM")
    if chosen:
        return chosen
    for name in NAMES:
        found = shutil.which(name)
        if found:
            return found
    pytest.fail("no Chromium on this machine: `make browser` installs it (make test does)")


@contextmanager
def browser() -> Iterator:
    """A headless Chromium that loads local files only."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(
            executable_path=chromium(), args=["--no-sandbox", "--disable-gpu"]
        )
        try:
            yield launched
        finally:
            launched.close()
