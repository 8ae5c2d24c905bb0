"""The match viewer in a real browser (headless Chromium): it loads from file:// with no
network, plays, seeks, jumps to events, and says for a clicked robot what the replay's trace
says."""

from __future__ import annotations

import pytest

from teamplay.cli.main import main
from teamplay.engine.replay import read_replay
from tests.browser import browser
from tests.matches import seed_with_a_goal

BALL = (255, 150, 0)  # the viewer's ball colour


def _played(folder, seed):
    page = folder / f"m{seed}.html"
    argv = ["match", "market", "riy", "--seed", str(seed), "--duration", "60", "--quiet"]
    assert main([*argv, "--view", str(page)]) == 0
    return page, read_replay(folder / f"m{seed}.jsonl.gz")


@pytest.fixture(scope="module", params=["goal", 1], ids=["a-goal", "seed1"])
def match(request, tmp_path_factory):
    """market v riy, a minute, through `match --view`: the first seed with a goal, and seed
    1, the match the docs point at."""
    seed = seed_with_a_goal("market", "riy", 60.0) if request.param == "goal" else 1
    return _played(tmp_path_factory.mktemp("viewer"), seed)


@pytest.fixture(scope="module")
def chromium():
    with browser() as launched:
        yield launched


@pytest.fixture
def viewer(match, chromium):
    """The page open, loaded, with every console message and every request kept."""
    page_path, _ = match
    page = chromium.new_page(viewport={"width": 1400, "height": 900})
    messages, requests = [], []
    page.on("console", lambda m: messages.append((m.type, m.text)))
    page.on("pageerror", lambda e: messages.append(("error", str(e))))
    page.on("request", lambda r: requests.append(r.url))
    page.goto(page_path.resolve().as_uri())
    page.wait_for_function("window.teamplayViewer && window.teamplayViewer.ready")
    page.evaluate("window.teamplayViewer.ready")
    yield page, messages, requests
    page.close()


def _state(page):
    return page.evaluate("window.teamplayViewer.state()")


def _pixel_at(page, x, y):
    px, py = page.evaluate(f"window.teamplayViewer.canvasPoint({x}, {y})")
    return tuple(page.evaluate(f"window.teamplayViewer.pixel({px}, {py})")[:3])


def test_the_page_loads_from_a_file_with_no_errors_and_no_network(viewer, match):
    page, messages, requests = viewer
    _, replay = match
    assert page.evaluate("window.teamplayViewer.errors") == []
    assert [m for m in messages if m[0] == "error"] == []
    assert all(url.startswith(("file://", "data:", "blob:")) for url in requests), requests
    assert page.evaluate("window.teamplayViewer.frames") == len(replay.frames)
    assert "MarketTeam" in page.inner_text("#legend") and "RIYTeam" in page.inner_text("#legend")
    assert page.inner_text("#clock") == "00:00.0"


def test_the_scrubber_moves_the_ball(viewer, match):
    page, _, _ = viewer
    _, replay = match
    start = _state(page)
    assert start["ball"] == replay.frames[0]["ball"]
    page.locator("#scrubber").fill("600")
    now = _state(page)
    assert now["frame"] == 600 and now["t"] == 30.0
    assert now["ball"] == replay.frames[600]["ball"] != start["ball"]
    assert _pixel_at(page, *now["ball"]) == BALL  # drawn where the replay has it
    assert page.inner_text("#clock") == "00:30.0"


def test_keys_step_and_play(viewer):
    page, _, _ = viewer
    page.locator("#field").focus()
    page.keyboard.press("ArrowRight")
    page.keyboard.press("ArrowRight")
    assert _state(page)["frame"] == 2
    page.keyboard.press("Shift+ArrowRight")
    assert _state(page)["frame"] == 22
    page.keyboard.press("]")
    assert page.locator("#speed").input_value() == "2"
    page.keyboard.press(" ")
    page.wait_for_function("() => window.teamplayViewer.frame() > 40")  # (no eval: the CSP)
    page.keyboard.press(" ")
    paused = _state(page)["frame"]
    page.wait_for_timeout(200)
    assert _state(page)["frame"] == paused


def test_jumping_to_the_first_goal_shows_the_ball_in_the_goal_mouth(viewer, match):
    page, _, _ = viewer
    _, replay = match
    goals = [
        (k, e)
        for k, f in enumerate(replay.frames)
        for e in f.get("events", [])
        if e["kind"] == "goal"
    ]
    if not goals:
        assert replay.header["seed"] != seed_with_a_goal("market", "riy", 60.0)
        assert page.locator("#events li.kind-goal, #events li.kind-own_goal").count() == 0
        return
    frame, goal = goals[0]
    page.locator("#events li.kind-goal, #events li.kind-own_goal").first.click()
    state = _state(page)
    assert state["frame"] == frame
    x, y = state["ball"]
    rules = replay.rules
    assert abs(y) < rules["goal_width"] / 2  # between the posts
    assert abs(x) >= rules["field_length"] / 2 - rules["ball_radius"]  # over the line
    assert (x > 0) == (goal["side"] == "west")  # the east goal is the one west attacks
    assert _pixel_at(page, x, y) == BALL
    banner = page.evaluate("window.teamplayViewer.panelText()")
    assert banner  # the panel is there (the goal banner is drawn on the canvas)
    assert (
        page.inner_text("#score") == f"MarketTeam {state['score'][0]} : {state['score'][1]} RIYTeam"
    )


def test_clicking_a_robot_shows_its_role_and_its_auction_price(viewer, match):
    page, _, _ = viewer
    _, replay = match
    team = replay.header["teams"][0]
    decisions = list(replay.decisions())

    def attacker_at(k):
        roles = [team["roles"][decisions[k][i]["role"]] for i in range(5)]
        return roles.index("attacker") if roles.count("attacker") == 1 else None

    # from 20 s, the first step at which one robot won the attacker's auction, as the trace says
    frame = next(k for k in range(400, len(decisions)) if attacker_at(k) is not None)
    page.locator("#scrubber").fill(str(frame))
    records, attacker = decisions[frame], attacker_at(frame)
    x, y, _ = replay.frames[frame]["robots"][attacker]
    cx, cy = page.evaluate(f"window.teamplayViewer.canvasPoint({x}, {y})")
    box = page.locator("#field").bounding_box()
    width = page.evaluate("document.getElementById('field').width")
    ratio = box["width"] / width
    page.mouse.click(box["x"] + cx * ratio, box["y"] + cy * ratio)
    text = page.evaluate("window.teamplayViewer.panelText()")
    assert page.inner_text("#panel-role") == "attacker"
    entry = next(e for e in records[attacker]["why"] if team["steps"][e["step"]]["by"] == "c_es")
    winners, keys, mine = entry["winners"], entry["keys"], entry["mine"]
    rival, rival_key = entry["rival"], entry["rival_key"]
    assert winners == [attacker]
    assert f"won at {keys[0] / 1000:.3f}" in text
    assert f"against #{rival} at {rival_key / 1000:.3f}" in text
    assert f"my own c_es {mine / 1000:.3f}" in text
    branch = team["branches"][records[attacker]["branch"]]
    assert f"{branch[1]}:{branch[2]}" in text  # the behaviour's case, file and line
    sent = records[attacker]["sent"]
    assert f"c_es = {sent['c_es'] / 1000:.3f}" in text


def test_an_old_replay_without_a_trace_plays_and_says_so(tmp_path, chromium):
    from pathlib import Path

    fixture = Path(__file__).parents[1] / "engine" / "fixtures" / "replay-v1.jsonl"
    out = tmp_path / "old.html"
    assert main(["view", str(fixture), "-o", str(out)]) == 0
    page = chromium.new_page()
    page.goto(out.resolve().as_uri())
    page.wait_for_function("window.teamplayViewer && window.teamplayViewer.ready")
    page.evaluate("window.teamplayViewer.ready")
    assert page.evaluate("window.teamplayViewer.errors") == []
    page.evaluate("window.teamplayViewer.select(2)")
    assert "no decision trace" in page.evaluate("window.teamplayViewer.panelText()")
    page.close()
