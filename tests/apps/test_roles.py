"""A role meant for one robot held by two: found in the trace, flagged by the viewer."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from teamplay.apps.roles import doubled, single_roles
from teamplay.cli.main import main
from teamplay.engine.replay import read_replay
from teamplay.engine.rules import Rules
from tests.browser import browser

FIXTURES = Path(__file__).parents[1] / "fixtures"
RING = (255, 176, 0)  # the viewer's warning ring


def test_single_roles_are_those_every_step_gives_to_one_robot():
    team = {
        "steps": [
            {"kind": "player", "roles": ["goalie"]},
            {"kind": "closest", "roles": ["striker"], "count": 1},
            {"kind": "lowest", "roles": ["wing"], "count": 2},
            {"kind": "optimal", "roles": ["left", "right"]},
            {"kind": "rest", "roles": ["mid"]},
        ],
        "learn": None,
    }
    assert single_roles(team) == {"striker", "left", "right"}
    assert single_roles({**team, "learn": ["striker", "mid"]}) == {"left", "right"}


def _replay(tmp_path, roles_by_frame):
    """A hand-written version 2 replay: one side's roles frame by frame (indices)."""
    team = {
        "team": "T",
        "file": "t.yaml",
        "roles": ["goalie", "striker", "mid"],
        "steps": [
            {"kind": "player", "roles": ["goalie"], "at": "t.yaml:3"},
            {"kind": "closest", "roles": ["striker"], "at": "t.yaml:4", "count": 1},
            {"kind": "rest", "roles": ["mid"], "at": "t.yaml:5"},
        ],
        "branches": [],
        "learn": None,
        "broadcast": [],
    }
    robots = [{"team": "T", "side": "west", "player": p} for p in range(3)]
    rules = Rules().as_dict()
    lines = [{"format": "teamplay-replay", "version": 2, "seed": 1, "home": "T", "away": "U"}]
    lines[0] |= {"rules": rules, "robots": robots, "teams": [team, None]}
    for k, roles in enumerate(roles_by_frame):
        frame = {"t": k * 0.05, "ball": [0, 0], "robots": [[0, 0, 0]] * 3, "score": [0, 0]}
        frame["trace"] = {str(i): {"role": r} for i, r in enumerate(roles)}
        lines.append(frame)
    path = tmp_path / "r.jsonl"
    path.write_text("".join(json.dumps(line) + "\n" for line in lines))
    return read_replay(path)


def test_doubled_finds_each_stretch_with_its_robots(tmp_path):
    frames = [[0, 1, 2]] * 3 + [[0, 1, 1]] * 4 + [[0, 2, 1]] * 2 + [[1, 1, 1]] * 2
    found = doubled(_replay(tmp_path, frames))
    assert [(d.role, d.start, d.end, d.robots) for d in found] == [
        ("striker", 3, 6, (1, 2)),
        ("striker", 9, 10, (0, 1, 2)),  # open at the end: it ends with the match
    ]
    assert found[0].seconds(0.05) == pytest.approx(0.2)


def _played(folder, extra=()):
    page = folder / "w.html"
    team = str(FIXTURES / "wall-tie.yaml")
    argv = ["match", team, "riy", "--seed", "2", "--quiet", "--view", str(page), *extra]
    assert main(argv) == 0
    return page, read_replay(folder / "w.jsonl.gz")


@pytest.fixture(scope="module")
def wall_tie(tmp_path_factory):
    """The zonal team of a new user, against riy, seed 2: a full match through `match --view`
    with every message delivered."""
    return _played(tmp_path_factory.mktemp("walltie"))


@pytest.fixture(scope="module")
def lossy(tmp_path_factory):
    """The same match with 30% of the messages lost: brief disagreements, which the viewer
    flags."""
    folder = tmp_path_factory.mktemp("lossy")
    rules = folder / "loss.yaml"
    rules.write_text("message_loss: 0.3\n")
    return _played(folder, ["--rules", str(rules), "--duration", "200"])


def test_the_zonal_team_agrees_who_holds_each_role(wall_tie):
    """Each robot used to take the hysteresis off its own view of last step's winner, so
    after a goal two robots both kept `striker` for 12.2 s (seed 2). Now the hysteresis
    favours the robot the team heard claim the role: with every message delivered, no role
    is held twice for more than a second, and hardly ever at all."""
    _, replay = wall_tie
    stretches = [d for d in doubled(replay) if d.side == "west"]
    step = replay.rules["step"]
    assert all(d.seconds(step) <= 1.0 for d in stretches)
    frames = {k for d in stretches for k in range(d.start, d.end + 1)}
    assert len(frames) <= 0.005 * len(replay.frames)


def test_the_viewer_marks_every_stretch_on_the_timeline_and_rings_the_robots(lossy):
    page_path, replay = lossy
    stretches = doubled(replay)
    assert stretches, "no role was held twice even with 30% of the messages lost"
    longest = max(stretches, key=lambda d: d.end - d.start)
    with browser() as chromium:
        page = chromium.new_page(viewport={"width": 1400, "height": 900})
        page.goto(page_path.resolve().as_uri())
        page.wait_for_function("window.teamplayViewer && window.teamplayViewer.ready")
        page.evaluate("window.teamplayViewer.ready")
        assert page.evaluate("window.teamplayViewer.errors") == []
        assert page.locator("#marks li.warn").count() == min(500, len(stretches))
        summary = page.inner_text("#marks-summary")
        assert f"the longest {longest.seconds(replay.rules['step']):.2f} s" in summary
        assert longest.role in summary
        # a click on the warning jumps there, and both robots wear the warning ring
        page.locator(f"#marks li[data-frame='{longest.start}']").first.click()
        assert page.evaluate("window.teamplayViewer.frame()") == longest.start
        point = "window.teamplayViewer.canvasPoint"
        scale = page.evaluate(f"{point}(1, 0)[0] - {point}(0, 0)[0]")
        radius = replay.rules["robot_radius"] * scale + 8  # where the ring is drawn
        robots = replay.frames[longest.start]["robots"]

        def ring_pixels(i):
            cx, cy = page.evaluate(
                f"window.teamplayViewer.canvasPoint({robots[i][0]}, {robots[i][1]})"
            )
            points = [
                (cx + radius * math.cos(a * math.pi / 24), cy + radius * math.sin(a * math.pi / 24))
                for a in range(48)
            ]
            pixels = page.evaluate(
                "(points) => points.map(([x, y]) => window.teamplayViewer.pixel(x, y))", points
            )
            return sum(all(abs(c - r) < 40 for c, r in zip(p, RING)) for p in pixels)

        side = [i for i, r in enumerate(replay.robots) if r["side"] == longest.side]
        ringed = [replay.robots[i]["player"] in longest.robots for i in side]
        for i, marked in zip(side, ringed):
            apart = all(
                math.dist(robots[i][:2], robots[j][:2]) > 3 * replay.rules["robot_radius"]
                for j, other in zip(side, ringed)
                if other and j != i
            )
            if marked:
                assert ring_pixels(i) >= 12, i  # a dashed ring: about half of it drawn
            elif apart:
                assert ring_pixels(i) == 0, i
        page.close()
