"""The commands that read a replay: trace, view and render."""

from __future__ import annotations

import json

import pytest

from teamplay.cli.main import main
from teamplay.engine.replay import read_replay
from tests.matches import seed_with_a_goal


@pytest.fixture(scope="module")
def replay(tmp_path_factory):
    path = tmp_path_factory.mktemp("replay") / "m.jsonl.gz"
    argv = ["match", "market", "riy", "--seed", "3", "--duration", "8", "--quiet"]
    assert main([*argv, "--replay", str(path)]) == 0
    return path


def test_trace_prints_a_row_when_a_decision_changes(replay, capsys):
    assert main(["trace", str(replay), "--robot", "home:1", "--to", "4"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["t", "robot", "role", "auctions", "branch", "broadcast"]
    rows = lines[1:]
    assert rows and all(" west #1 " in f" {row} " for row in rows)
    assert all(float(row.split()[0]) <= 4 for row in rows)
    decisions = list(read_replay(replay).decisions())
    assert len(rows) < sum(1 for f in read_replay(replay).frames if f["t"] <= 4)  # changes only
    first = decisions[1][1]
    team = read_replay(replay).header["teams"][0]
    assert rows[0].split()[3] == team["roles"][first["role"]]
    assert "c_es=" in rows[0] and "paper-roles.yaml:" in rows[0]


def test_trace_json_has_a_record_per_robot_per_step(replay, capsys):
    assert main(["trace", str(replay), "--json", "--from", "1", "--to", "2"]) == 0
    records = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert {r["t"] for r in records} == {round(1 + k * 0.05, 2) for k in range(21)}
    assert len(records) == 21 * 10
    attacker = [r for r in records if r["side"] == "west" and r["role"] == "attacker"]
    assert attacker and all(isinstance(r["branch"], list) and r["why"] for r in attacker)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--robot", "left:1"], "--robot takes SIDE:N such as home:3"),
        (["--robot", "home:7"], "--robot home:7: the replay has no such robot"),
    ],
)
def test_trace_refuses_a_robot_it_does_not_know(replay, argv, message, capsys):
    assert main(["trace", str(replay), *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]


def test_trace_of_an_untraced_replay_says_how_to_record_one(tmp_path, capsys):
    from pathlib import Path

    old = Path(__file__).parents[1] / "engine" / "fixtures" / "replay-v1.jsonl"
    assert main(["trace", str(old)]) == 2
    assert "holds no decision trace" in capsys.readouterr().err


def test_view_writes_one_page_beside_the_replay(replay, capsys):
    assert main(["view", str(replay)]) == 0
    page = replay.with_name("m.html")
    assert f"viewer written to {page}" in capsys.readouterr().out
    html = page.read_text()
    assert "<script" in html and "http://" not in html and "https://" not in html
    assert "MarketTeam v RIYTeam, seed 3" in html


def test_view_of_a_bad_file_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"format": "something else"}\n')
    assert main(["view", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(bad) in err[0]
    assert not (tmp_path / "bad.html").exists()
    assert main(["view", str(bad), "-o", str(tmp_path / "none" / "x.html")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_a_team_name_cannot_break_out_of_the_page(tmp_path, capsys):
    team = tmp_path / "t.yaml"
    from teamplay.dsl.teams import shipped_teams

    text = shipped_teams()["go-to-ball"].read_text()
    name = "</script><script>window.hacked=1</script>{{REPLAY}}"
    team.write_text(text.replace("team: GoToBall", f"team: {json.dumps(name)}", 1))
    page = tmp_path / "t.html"
    argv = ["match", str(team), "riy", "--duration", "1", "--quiet", "--view", str(page)]
    assert main(argv) == 0
    html = page.read_text()
    assert "<script>window.hacked" not in html
    assert "&lt;/script&gt;&lt;script&gt;window.hacked=1&lt;/script&gt;{{REPLAY}}" in html
    assert html.count("<script") == 3  # the marks, the replay and the viewer's code


@pytest.mark.parametrize("kind", ["--gif", "--png", "--mp4"])
def test_render_of_an_empty_range_is_an_error_for_every_output(replay, tmp_path, kind, capsys):
    out = tmp_path / ("frames" if kind == "--png" else f"m.{kind[2:]}")
    assert main(["render", str(replay), kind, str(out), "--start", "30", "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no frames between 30 s and the end" in err[0]
    assert not out.exists() or not any(out.iterdir())


def test_render_writes_an_mp4(replay, tmp_path, capsys):
    out = tmp_path / "m.mp4"
    assert main(["render", str(replay), "--mp4", str(out), "--every", "4", "--quiet"]) == 0
    assert "wrote 41 frames" in capsys.readouterr().out
    data = out.read_bytes()
    assert data[4:8] == b"ftyp" and len(data) > 10_000


def test_render_draws_roles_and_the_goal_banner(tmp_path):
    """A frame at a goal: the banner names the scorer's team (own goals as own goals)."""
    from PIL import Image

    path = tmp_path / "g.jsonl.gz"
    seed = str(seed_with_a_goal("market", "riy", 60.0))
    argv = ["match", "market", "riy", "--seed", seed, "--duration", "60", "--quiet"]
    assert main([*argv, "--replay", str(path)]) == 0
    replay = read_replay(path)
    goal = next(
        k
        for k, f in enumerate(replay.frames)
        if any(e["kind"] == "goal" for e in f.get("events", []))
    )
    t = replay.frames[goal]["t"]
    folder = tmp_path / "png"
    assert (
        main(
            [
                "render",
                str(path),
                "--png",
                str(folder),
                "--every",
                "1",
                "--start",
                str(t),
                "--end",
                str(t),
                "--quiet",
            ]
        )
        == 0
    )
    (frame,) = folder.iterdir()
    assert frame.name == f"frame-{goal:06d}.png"
    banner = (250, 210, 40)  # the goal banner's text
    with Image.open(frame) as image:
        assert sum(n for n, c in image.convert("RGB").getcolors(1 << 16) if c == banner) > 100
    calm = main(["render", str(path), "--png", str(folder), "--start", "10", "--end", "10"])
    assert calm == 0
    with Image.open(folder / "frame-000200.png") as image:
        assert banner not in [c for _, c in image.convert("RGB").getcolors(1 << 16)]


def test_the_goal_banner_names_an_own_goal():
    from teamplay.engine.render import goal_label

    names = {"west": "Blue", "east": "Red"}
    goal = {"side": "west", "by": 2, "by_side": "east", "own_goal": True}
    assert goal_label(goal, names) == "OWN GOAL (Red #2) for Blue"
    assert goal_label({"side": "east", "by": 4, "by_side": "east"}, names) == "GOAL Red (#4)"
    assert goal_label({"side": "east"}, names) == "GOAL Red"
