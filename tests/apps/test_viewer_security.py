"""The viewer cannot run what it reads: a page made from a hostile replay (markup in every
string the format has) plays in headless Chromium and no script of the replay's runs, with
the page's Content-Security-Policy and, to show the escaping holds on its own, without it."""

from __future__ import annotations

import base64
import hashlib
import json
import re
from importlib import resources
from pathlib import Path

import pytest

from teamplay.apps.viewer import page, script_json
from teamplay.cli.main import main
from tests.browser import browser

# what a hostile replay carries in each string: an element with a handler, a comment that
# swallows the page's scripts, a script that closes the data's, a JavaScript line end
PAYLOAD = (
    "<!--<script>"
    '<img src=x onerror="window.__pwned=1">'
    "</script><script>window.__pwned=2</script>"
    "\u2028'\"&amp;"
)
VIEWER_JS = resources.files("teamplay.apps.viewer").joinpath("viewer.js")


def _hostile(lines: list[str]) -> list[str]:
    """A real replay with PAYLOAD in every string field the format has: team and robot names,
    the team descriptions (file, roles, steps, branches, learn and broadcast names), the
    trace's broadcasts and auction winners, and two robots holding one single role (so that
    the marks carry a role's name)."""
    header, *frames, result = (json.loads(line) for line in lines)
    p = PAYLOAD
    roles = [p + "0", p + "1"]
    team = {
        "team": p,
        "file": p,
        "roles": roles,
        "steps": [
            {"kind": "lowest", "roles": [roles[1]], "at": p, "count": 1, "by": p},
            {"kind": "rest", "roles": [roles[0]], "at": p},
        ],
        "branches": [[p, p, 1]],
        "learn": [p + "L", p + "M"],  # (action names: a role learned is not single)
        "broadcast": [p],
    }
    header.update(home=p, away=p, teams=[team, team])
    for robot in header["robots"]:
        robot["team"] = p
    # (an auction's record is numbers alone since format 3: the reader refuses text there)
    ranked = {"step": 0, "winners": [0], "keys": [100], "rival": 1, "rival_key": 200}
    why = [ranked | {"mine": 100, "held": [], "margin": 300, "sensed": False}]
    record = {"role": 1, "why": why, "branch": 0, "values": [1000, None], "sent": {p: p}}
    for k, frame in enumerate(frames):
        frame.pop("trace", None)
        if k == 1:
            frame["trace"] = {str(i): record for i in range(len(header["robots"]))}
    result["result"]["home"]["team"] = result["result"]["away"]["team"] = p
    return [json.dumps(r, ensure_ascii=False) for r in (header, *frames, result)]


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    """The hostile replay and its viewer page (`teamplay view`)."""
    folder = tmp_path_factory.mktemp("hostile")
    real = folder / "real.jsonl"
    argv = ["match", "market", "riy", "--duration", "3", "--quiet", "--replay", str(real)]
    assert main(argv) == 0
    replay = folder / "hostile.jsonl"
    replay.write_text("\n".join(_hostile(real.read_text().splitlines())) + "\n")
    out = folder / "hostile.html"
    assert main(["view", str(replay), "-o", str(out)]) == 0
    return replay, out


@pytest.fixture(scope="module")
def chromium():
    with browser() as launched:
        yield launched


def _open(chromium, path: Path, bypass_csp: bool = False):
    context = chromium.new_context(bypass_csp=bypass_csp, viewport={"width": 1400, "height": 900})
    tab = context.new_page()
    messages: list[tuple[str, str]] = []
    tab.on("console", lambda m: messages.append((m.type, m.text)))
    tab.on("pageerror", lambda e: messages.append(("pageerror", str(e))))
    tab.goto(path.resolve().as_uri())
    tab.wait_for_function("() => window.teamplayViewer && window.teamplayViewer.ready")
    tab.evaluate("window.teamplayViewer.ready")
    return context, tab, messages


def _play_it_all(tab) -> list[str]:
    """Every panel, list and control, as a user would: each robot clicked at the traced frame
    and later, the events and marks listed, a few frames played; the panels' texts."""
    texts = []
    for frame in (1, 5):
        tab.evaluate(f"window.teamplayViewer.seek({frame})")
        for i in range(10):
            tab.evaluate(f"window.teamplayViewer.select({i})")
            texts.append(tab.evaluate("window.teamplayViewer.panelText()"))
    tab.evaluate("window.teamplayViewer.select(-1)")
    tab.locator("#marks li").first.click()
    tab.evaluate("window.teamplayViewer.play()")
    tab.wait_for_function("() => window.teamplayViewer.frame() > 8")
    tab.evaluate("window.teamplayViewer.pause()")
    return texts


@pytest.mark.parametrize("bypass_csp", [False, True], ids=["with-its-csp", "escaping-alone"])
def test_a_hostile_replay_runs_no_script_in_the_viewer_and_the_viewer_plays(
    hostile, chromium, bypass_csp
):
    replay, out = hostile
    context, tab, messages = _open(chromium, out, bypass_csp)
    try:
        texts = _play_it_all(tab)
        assert tab.evaluate("window.__pwned") is None  # no payload's script ran
        assert tab.evaluate("document.querySelectorAll('img').length") == 0  # no markup in
        assert [m for m in messages if m[0] in ("error", "pageerror")] == []
        assert tab.evaluate("window.teamplayViewer.errors") == []
        frames = replay.read_bytes().count(b"\n") - 2  # (not splitlines: U+2028 is in it)
        assert tab.evaluate("window.teamplayViewer.frames") == frames  # it started: all of it
        # each string shown as the text it is
        shown = PAYLOAD.replace("\u2028", "")
        assert shown in tab.inner_text("#legend").replace("\u2028", "")
        assert all(shown in text.replace("\u2028", "") for text in texts[:10])
        # the auction's step, its cost's name and its role, as text
        assert f"lowest {shown} for {shown}1 (" in texts[0].replace("\u2028", "")
        assert tab.locator("#marks li.warn").count() == 2  # each side's role held by five
        assert tab.evaluate("window.teamplayViewer.frame()") > 0
    finally:
        context.close()


def test_the_page_allows_only_its_own_script_and_no_network(hostile, chromium, tmp_path):
    """A script put into the page (as a hostile page maker would) does not run: the policy
    names the viewer's script by its hash, and fetches nothing."""
    _, out = hostile
    text = out.read_text(encoding="utf-8")
    found = re.search(r'<meta http-equiv="Content-Security-Policy" content="([^"]*)">', text)
    assert found is not None
    policy = found.group(1).replace("&#39;", "'")
    script = VIEWER_JS.read_text(encoding="utf-8")
    digest = base64.b64encode(hashlib.sha256(script.encode()).digest()).decode()
    assert policy.startswith("default-src 'none'; ")
    assert f"script-src 'sha256-{digest}';" in policy and "unsafe" not in policy
    injected = tmp_path / "injected.html"
    extra = "<script>window.__pwned=3</script><img src=x onerror='window.__pwned=4'>"
    injected.write_text(text.replace("</body>", extra + "</body>"), encoding="utf-8")
    context, tab, messages = _open(chromium, injected)
    try:
        assert tab.evaluate("window.__pwned") is None
        assert tab.evaluate("window.teamplayViewer.errors") == []  # the viewer's own runs
        assert any("Content Security Policy" in m[1] for m in messages)  # refused, and said
    finally:
        context.close()


def test_the_marks_data_cannot_close_its_script(hostile):
    text = script_json({"role": PAYLOAD, "end": "</script>", "x": "\u2029"})
    assert not set("<>&\u2028\u2029") & set(text)
    assert json.loads(text) == {"role": PAYLOAD, "end": "</script>", "x": "\u2029"}
    replay, _ = hostile
    html = page(replay)
    marks = re.search(r'<script id="marks-data" type="application/json">(.*?)</script>', html)
    assert marks is not None and json.loads(marks.group(1))[0]["role"] == PAYLOAD + "1"
    # the page's only markup is the viewer's own: the payload is nowhere as it is
    assert "<img" not in html and "<!--" not in html and html.count("<script") == 3


# what writes markup, or runs a string: none of it in the viewer's script
MARKUP = re.compile(
    r"\.innerHTML|\.outerHTML|insertAdjacentHTML|document\.write|\beval\(|new Function"
    r"|set(Timeout|Interval)\(\s*[\"'`]|\.srcdoc|createContextualFragment"
)


def test_no_replay_or_strategy_string_reaches_markup_in_viewer_js():
    script = VIEWER_JS.read_text(encoding="utf-8")
    found = [line.strip() for line in script.splitlines() if MARKUP.search(line)]
    assert found == [], "build nodes with node()/fill(): strings become text nodes"
    assert "function node(" in script and "createTextNode" in script
