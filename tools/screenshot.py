"""Take the viewer's screenshot for the docs: docs/img/viewer.png.

    python tools/screenshot.py [--out docs/img/viewer.png]

Plays market v riy (seed 3, a minute) with `teamplay match --view`, opens the page in headless
Chromium (the system's, as the tests use it), seeks to 20 s, turns the trails on, clicks the
attacker and saves the page.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

from playwright.sync_api import sync_playwright

from teamplay.cli.main import main as teamplay
from teamplay.engine.replay import read_replay

FRAME = 400


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="docs/img/viewer.png")
    args = parser.parse_args()
    browser_path = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser_path is None:
        print("needs Chromium: make browser", file=sys.stderr)
        return 1
    folder = Path(tempfile.mkdtemp())
    page_path = folder / "m.html"
    argv = ["match", "market", "riy", "--seed", "3", "--duration", "60", "--quiet"]
    if teamplay([*argv, "--view", str(page_path)]) != 0:
        return 1
    replay = read_replay(folder / "m.jsonl.gz")
    records = list(replay.decisions())[FRAME]
    roles = replay.header["teams"][0]["roles"]
    attacker = next(i for i in range(5) if roles[records[i]["role"]] == "attacker")
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=browser_path, args=["--no-sandbox"])
        page = browser.new_page(viewport={"width": 1320, "height": 760}, device_scale_factor=1)
        page.goto(page_path.resolve().as_uri())
        page.wait_for_function("window.teamplayViewer && window.teamplayViewer.ready")
        page.evaluate("window.teamplayViewer.ready")
        page.locator("#scrubber").fill(str(FRAME))
        page.locator("#trails").check()
        page.evaluate(f"window.teamplayViewer.select({attacker})")
        page.screenshot(path=args.out, full_page=True)
        browser.close()
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
