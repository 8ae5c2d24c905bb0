"""Replay files: reproducible to the byte, readable back, drawable."""

from __future__ import annotations

import json

import pytest

from teamplay.engine.match import Match
from teamplay.engine.replay import ReplayWriter, read_replay
from teamplay.engine.rules import Rules
from teamplay.util.errors import ReplayError, TeamplayError
from tests.pyteams import chasers

RULES = Rules(duration=20)


def _record(path, seed):
    return Match(
        chasers("a"), chasers("b"), rules=RULES, seed=seed, recorder=ReplayWriter(path)
    ).run()


@pytest.mark.parametrize("name", ["m.jsonl", "m.jsonl.gz"])
def test_same_seed_gives_a_bit_identical_replay_and_another_seed_a_different_one(tmp_path, name):
    first, again, other = tmp_path / f"1{name}", tmp_path / f"2{name}", tmp_path / f"3{name}"
    _record(first, 4)
    _record(again, 4)
    _record(other, 5)
    assert first.read_bytes() == again.read_bytes()
    assert first.read_bytes() != other.read_bytes()


def test_replay_holds_every_step_and_the_result(tmp_path):
    path = tmp_path / "m.jsonl"
    result = _record(path, 2)
    replay = read_replay(path)
    assert replay.header["format"] == "teamplay-replay"
    assert [r["player"] for r in replay.robots] == [0, 1, 2, 3, 4] * 2
    assert [r["side"] for r in replay.robots] == ["west"] * 5 + ["east"] * 5
    assert len(replay.frames) == RULES.steps + 1  # the kick-off formation, then every step
    assert [f["t"] for f in replay.frames] == [round(k * RULES.step, 6) for k in range(402)]
    assert replay.frames[0]["robots"][0] == [-1.2, 0.0, 0.0]  # before any move
    assert replay.result["home"]["goals"] == result.home_goals
    replay_goals = [e for f in replay.frames for e in f.get("events", []) if e["kind"] == "goal"]
    assert len(replay_goals) == result.count("goal")
    assert replay.frames[-1]["score"] == [result.home_goals, result.away_goals]
    assert replay.rules["field_length"] == 2.74


def test_interrupted_match_leaves_no_replay(tmp_path):
    path = tmp_path / "m.jsonl"

    class Boom:
        name = "boom"

        def controllers(self, side, rules, rng):
            class C:
                def step(self, p, inbox):
                    if p.step == 50:
                        raise KeyboardInterrupt
                    from teamplay.engine.protocol import Command

                    return Command(0.0, 0.0)

            return [C() for _ in range(5)]

    with pytest.raises(KeyboardInterrupt):
        Match(Boom(), chasers(), rules=RULES, recorder=ReplayWriter(path)).run()
    assert not path.exists()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "content, expected",
    [
        (b"", "empty file"),
        (b"hello\n", "not JSON"),
        (json.dumps({"format": "other"}).encode() + b"\n", "not a teamplay-replay file"),
        (json.dumps({"format": "teamplay-replay", "version": 99}).encode(), "version 99"),
    ],
)
def test_bad_replays_are_refused_with_a_reason(tmp_path, content, expected):
    path = tmp_path / "bad.jsonl"
    path.write_bytes(content)
    with pytest.raises(ReplayError, match=expected):
        read_replay(path)


def test_render_gif_and_pngs(tmp_path):
    from PIL import Image

    from teamplay.engine.render import render

    path = tmp_path / "m.jsonl"
    _record(path, 1)
    replay = read_replay(path)
    gif = tmp_path / "m.gif"
    frames = render(replay, gif, "gif", every=20, scale=100)
    assert frames == len(range(0, RULES.steps + 1, 20))
    with Image.open(gif) as image:
        assert image.n_frames == frames
        width, height = image.size
        assert width == round((2.74 + 0.24) * 100)  # the field and a 12 cm margin each side
        assert 12 <= height - round((1.525 + 0.24) * 100) <= 30  # and a strip for the score
    count = render(replay, tmp_path / "png", "png", every=10, start=5, end=10)
    assert count == 11
    assert sorted(p.name for p in (tmp_path / "png").iterdir())[0] == "frame-000100.png"
    with pytest.raises(TeamplayError, match="no frames between 30 s and the end"):
        render(replay, tmp_path / "none.gif", "gif", start=30)
    assert not (tmp_path / "none.gif").exists()


def test_written_files_get_ordinary_permissions(tmp_path):
    import os
    import stat

    from teamplay.util.files import ordinary_mode, write_text_atomically

    path = tmp_path / "m.jsonl"
    _record(path, 1)
    text = tmp_path / "t.csv"
    write_text_atomically(text, "a,b\n")
    for written in (path, text):
        assert stat.S_IMODE(os.stat(written).st_mode) == ordinary_mode()


def test_a_ctrl_c_during_a_deferred_write_arrives_after_it_finishes():
    import os
    import signal

    from teamplay.util.files import interrupts_deferred

    before = signal.signal(signal.SIGINT, signal.default_int_handler)  # as in a terminal
    try:
        finished = []
        with pytest.raises(KeyboardInterrupt), interrupts_deferred():
            os.kill(os.getpid(), signal.SIGINT)
            finished.append(True)  # still runs: the interrupt waits for the block
        assert finished == [True]
        with interrupts_deferred():  # no Ctrl-C, no exception
            finished.append(True)
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, before)


def test_a_version_1_replay_still_loads():
    """Version 1 (one frame per step, after it, no trace) from an earlier teamplay."""
    from pathlib import Path

    replay = read_replay(Path(__file__).with_name("fixtures") / "replay-v1.jsonl")
    assert replay.version == 1 and not replay.traced
    assert len(replay.frames) == 39 and replay.frames[0]["step"] == 0
    assert [f["t"] for f in replay.frames[:3]] == [0.0, 0.05, 0.1]
    assert replay.result["home"]["team"] == "MarketTeam"
    assert all(records == [None] * 10 for records in replay.decisions())
