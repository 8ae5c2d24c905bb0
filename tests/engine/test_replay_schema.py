"""The replay format's one schema (engine/replay_schema.py) and its one reader: what the writer
writes reads back typed, every hostile file each command reads is one line naming file, line,
frame and field (exit 2), and no accepted replay takes a command past 300 MB."""

from __future__ import annotations

import gzip
import json
import re
from pathlib import Path

import pytest

import teamplay
from teamplay.cli.main import main
from teamplay.engine.match import Match
from teamplay.engine.replay import FRAME_COST, MAX_CELLS, TRACE_COST, ReplayWriter
from teamplay.engine.replay_schema import FrameV2, Goal, HeaderV2, markdown
from teamplay.engine.rules import Fault, Rules
from teamplay.util.errors import ReplayError
from tests.bounded import run_bounded
from tests.pyteams import chasers

DOCS = Path(__file__).parents[2] / "docs" / "engine.md"


@pytest.fixture(scope="module")
def lines(tmp_path_factory):
    """A real replay's lines: 1 s of market v go-to-ball, traced."""
    path = tmp_path_factory.mktemp("replay") / "r.jsonl"
    argv = ["match", "market", "go-to-ball", "--duration", "1", "--quiet", "--replay", str(path)]
    assert main(argv) == 0
    return path.read_text().splitlines()


def _changed(lines, line, change):
    records = [json.loads(text) for text in lines]
    change(records[line - 1])
    return [json.dumps(r) for r in records]


def _header(**changes):
    def change(header):
        for key, value in changes.items():
            if value is None:
                header.pop(key)
            else:
                header[key] = value

    return 1, change


def _rules(rules):
    return 1, lambda header: header.update(rules=rules(header["rules"]))


def _without(mapping, key):
    mapping.pop(key)
    return mapping


def _step_without_kind(header):
    _without(header["teams"][0]["steps"][0], "kind")


def _frame(**changes):
    return 3, lambda frame: frame.update(changes)


KICK = {"step": 1, "time": 0.05, "kind": "kick", "side": "west", "player": 1}

# each attack the issue lists on the reader: (line, change, what the one line says)
ATTACKS = {
    "a header without home": (*_header(home=None), "missing required field `home`"),
    "a header without seed": (*_header(seed=None), "missing required field `seed`"),
    "a header without teams": (*_header(teams=None), "missing required field `teams`"),
    "version true": (*_header(version=True), "replay version true"),
    "a seed past 64 bits": (*_header(seed=2**70), "`seed` is past 64 bits"),
    "rules without step": (
        *_rules(lambda rules: _without(rules, "step")),
        "`rules`: object missing required field `step`",
    ),
    "rules that are empty": (*_rules(lambda rules: {}), "`rules`: object missing required"),
    "a step without kind": (1, _step_without_kind, "`teams[0].steps[0]`: object missing"),
    "an event that is not a mapping": (*_frame(events=[1]), "`events[0]`: expected `object`"),
    "an event with its own frame": (
        *_frame(events=[{**KICK, "frame": 999}]),
        "`events[0]`: object contains unknown field `frame`",
    ),
    "a trace key of a superscript digit": (
        *_frame(trace={"²": {"role": 0}}),
        "a key of `trace`: expected `str` matching",
    ),
    "a trace key of an Arabic-Indic digit": (
        *_frame(trace={"١": {"role": 0}}),
        "a key of `trace`: expected `str` matching",
    ),
    "a trace nested past the reader": (
        3,
        None,  # (written as text: json.dumps would recurse)
        "nested too deeply",
    ),
}


def _attack(lines, name):
    line, change, _ = ATTACKS[name]
    if change is None:
        frame = json.loads(lines[2])
        frame.pop("trace", None)
        deep = "[" * 100_000 + "]" * 100_000
        text = json.dumps(frame)[:-1] + f', "trace": {{"0": {deep}}}}}'
        return [*lines[:2], text, *lines[3:]]
    return _changed(lines, line, change)


@pytest.mark.parametrize("command", ["trace", "view", "render"])
@pytest.mark.parametrize("name", sorted(ATTACKS))
def test_each_attack_on_the_reader_is_one_line_naming_file_line_and_field(
    tmp_path, lines, name, command, capsys
):
    path = tmp_path / "bad.jsonl"
    path.write_text("\n".join(_attack(lines, name)) + "\n")
    outputs = {"trace": [], "view": ["-o", str(tmp_path / "p.html")]}
    argv = [command, str(path), *outputs.get(command, ["--gif", str(tmp_path / "r.gif")])]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    line, _, message = ATTACKS[name]
    assert len(err) == 1 and err[0].startswith(f"teamplay: error: {path}:{line}:1: "), err
    assert message in err[0]
    if line > 1:
        assert f"frame {line - 2}: " in err[0]  # the frame, counted from 0
    assert list(tmp_path.iterdir()) == [path]  # nothing written


def test_every_record_the_writer_writes_reads_back_typed(tmp_path):
    """Faults, free balls (with robots cleared), shot clocks, goals, kicks and passes."""
    path = tmp_path / "m.jsonl.gz"
    rules = Rules(duration=40, shot_clock=6.0, free_ball_time=0.5)
    faults = [Fault("home", 1, 2.0, "stop"), Fault("away", 2, 3.0, "mute")]
    Match(chasers("a"), chasers("b"), rules, 3, faults, ReplayWriter(path)).run()
    replay = teamplay.read_replay(path)
    assert isinstance(replay.header, HeaderV2) and replay.header.home == "a"
    assert replay.header.rules.shot_clock == 6.0 and replay.match_rules() == rules
    assert all(isinstance(f, FrameV2) and len(f.robots) == 10 for f in replay.frames)
    kinds = {e["kind"] for f in replay.frames for e in f.events}
    assert {"kick", "fault", "free_ball", "shot_clock"} <= kinds
    raw = [json.loads(line) for line in gzip.decompress(path.read_bytes()).splitlines()]
    assert [f.to_json() for f in replay.frames] == raw[1:-1]  # what the file says, typed
    assert replay.result is not None and replay.result.to_json() == raw[-1]["result"]
    goals = [e for f in replay.frames for e in f.events if isinstance(e, Goal)]
    assert all(g.side in ("west", "east") for g in goals)


def test_a_version_1_file_reads_back_with_its_steps():
    fixture = Path(__file__).parent / "fixtures" / "replay-v1.jsonl"
    replay = teamplay.read_replay(fixture)
    assert replay.version == 1 and replay.header.teams == (None, None)
    assert [f.step for f in replay.frames[:3]] == [0, 1, 2] and not replay.traced


def test_the_facade_reads_replays_and_names_the_error(tmp_path):
    path = tmp_path / "x.jsonl"
    path.write_text('{"format": "teamplay-replay", "version": 2}\n')
    with pytest.raises(teamplay.ReplayError, match=r"x.jsonl:1:1: the header: object missing"):
        teamplay.read_replay(path)
    assert teamplay.ReplayError is ReplayError


def test_the_schema_in_docs_engine_md_is_the_schema_the_reader_reads():
    text = DOCS.read_text(encoding="utf-8")
    found = re.search(r"<!-- replay schema -->\n(.*?)<!-- /replay schema -->", text, re.S)
    assert found is not None, "docs/engine.md has no <!-- replay schema --> section"
    assert found.group(1) == markdown(), "re-make it: replay_schema.markdown()"


def _day_of_one_robot(path: Path, frames: int) -> None:
    """The issue's file: a header for a day of one robot's play, then that many frames."""
    rules = Rules().as_dict() | {"duration": 86_400.0}
    header = {"format": "teamplay-replay", "version": 2, "seed": 1, "home": "a", "away": "b"}
    header |= {"rules": rules, "robots": [{"team": "a", "side": "west", "player": 0}]}
    header["teams"] = [None, None]
    frame = b'{"t":0.0,"ball":[0.0,0.0],"robots":[[0.0,0.0,0.0]],"score":[0,0]}\n'
    with gzip.open(path, "wb", compresslevel=9) as out:
        out.write(json.dumps(header).encode() + b"\n")
        for _ in range(frames // 10_000):
            out.write(frame * 10_000)


@pytest.mark.parametrize("command", ["trace", "view"])
def test_a_small_gzip_of_1728000_one_robot_frames_is_refused_at_its_header(tmp_path, command):
    """197 KB of gzip took trace and view to 830 MB and 50 s: now its line 1 is refused."""
    path = tmp_path / "day.jsonl.gz"
    _day_of_one_robot(path, 1_728_000)
    assert path.stat().st_size < 400_000
    argv = [command, str(path), *(["-o", str(tmp_path / "p.html")] if command == "view" else [])]
    code, err, peak = run_bounded(argv)
    assert code == 2 and len(err) == 1, err
    assert f"{path}:1:1: the header's match is 1,728,002 frames of 1 robot;" in err[0]
    assert peak < 150, f"peak memory {peak} MB"


def test_the_writer_refuses_a_match_whose_replay_no_reader_takes(tmp_path):
    path = tmp_path / "long.jsonl"
    with pytest.raises(ReplayError, match="record a shorter match"):
        Match(chasers(), chasers(), Rules(duration=7_000), recorder=ReplayWriter(path)).run()
    assert list(tmp_path.iterdir()) == []


def _budget_replay(path: Path, shape: str) -> int:
    """A replay as big as the reader takes (MAX_CELLS), of one shape: `poses` (22 robots),
    `frames` (one robot), `events` (twenty a frame) or `trace` (ten robots, a record each a
    frame); returns its frames."""
    robots = {"poses": 22, "frames": 1, "events": 1, "trace": 10}[shape]
    per_side = (robots + 1) // 2
    spots = [[0.1 * (k + 1), 0.0] for k in range(per_side)]
    rules = Rules().as_dict() | {"kickoff_positions": spots, "receiving_positions": spots}
    trace = TRACE_COST * robots + 1  # (+1: its bytes)
    cells = robots + FRAME_COST + {"events": 20, "trace": trace}.get(shape, 0)
    frames = MAX_CELLS // cells - 2
    rules["duration"] = (frames - 1) * rules["step"]
    roster = [
        {"team": "T", "side": "west" if i < per_side else "east", "player": i % per_side}
        for i in range(robots)
    ]
    team = {"team": "T", "file": "t.yaml", "roles": ["a", "b"], "steps": [], "branches": []}
    header = {"format": "teamplay-replay", "version": 2, "seed": 1, "home": "T", "away": "U"}
    header |= {"rules": rules, "robots": roster, "teams": [team, team]}
    poses = [[0.12345, -0.54321, 1.23456]] * robots
    with gzip.open(path, "wt", compresslevel=1) as out:
        out.write(json.dumps(header) + "\n")
        for k in range(frames):
            frame = {"t": round(k * 0.05, 6), "ball": [0.1, 0.2], "robots": poses, "score": [0, 0]}
            if shape == "events":
                frame["events"] = [{**KICK, "step": k}] * 20
            if shape == "trace":
                frame["trace"] = {str(i): {"role": 1, "sent": {"c": k}} for i in range(robots)}
            out.write(json.dumps(frame, separators=(",", ":")) + "\n")
    return frames


@pytest.mark.slow
@pytest.mark.parametrize("shape", ["poses", "frames", "events", "trace"])
def test_a_replay_as_big_as_the_reader_takes_stays_under_300_mb_in_every_command(tmp_path, shape):
    path = tmp_path / f"{shape}.jsonl.gz"
    frames = _budget_replay(path, shape)
    outputs = {
        "trace": [],
        "view": ["-o", str(tmp_path / "p.html")],
        "render": ["--gif", str(tmp_path / "r.gif"), "--every", str(frames), "--quiet"],
    }
    for command, extra in outputs.items():
        code, err, peak = run_bounded([command, str(path), *extra])
        assert code == 0 or (command == "trace" and "no decision trace" in err[-1]), err
        assert peak < 300, f"{command} on {shape}: peak memory {peak} MB"


# ------------------------------------------------------------------ outputs of the readers


@pytest.fixture
def replay_file(tmp_path, lines):
    path = tmp_path / "r.jsonl"
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize(
    "argv",
    [
        ["view", "{r}", "-o", "{r}"],
        ["view", "{r}", "-o", "{link}"],
        ["render", "{r}", "--gif", "{r}"],
        ["render", "{r}", "--mp4", "{link}"],
        ["render", "{r}", "--png", "{r}"],
    ],
    ids=["view-o-R", "view-o-a-link-to-R", "render-gif-R", "render-mp4-a-link-to-R", "png-R"],
)
def test_an_output_over_the_commands_own_replay_is_refused_before_any_work(
    tmp_path, replay_file, argv, capsys
):
    link = tmp_path / "link.jsonl"
    link.symlink_to(replay_file)
    before = replay_file.read_bytes()
    assert main([a.format(r=replay_file, link=link) for a in argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "it is the replay of the same command" in err[0], err
    assert replay_file.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.jsonl", "r.jsonl"]


def test_render_at_a_scale_of_20000_is_refused_before_anything_is_drawn(replay_file, tmp_path):
    argv = ["render", str(replay_file), "--gif", str(tmp_path / "r.gif"), "--scale", "20000"]
    code, err, peak = run_bounded(argv)
    assert code == 2 and len(err) == 1 and "--scale 20000: at most 1000" in err[0], err
    assert peak < 150 and not (tmp_path / "r.gif").exists()


def test_render_of_a_large_field_is_held_to_the_largest_frame(tmp_path, lines, capsys):
    """A 100 m field at 1000 px/m would be 100,000 pixels wide: refused, saying what scale the
    field takes."""
    path = tmp_path / "big.jsonl"
    big = _changed(lines, 1, lambda h: h["rules"].update(field_length=100.0, field_width=60.0))
    path.write_text("\n".join(big) + "\n")
    argv = ["render", str(path), "--gif", str(tmp_path / "r.gif"), "--scale", "1000"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "a scale of at most 39 pixels per metre" in err[0], err
    assert main([*argv[:-1], "39", "--every", "1000", "--quiet"]) == 0


@pytest.mark.parametrize("command", ["trace", "view", "render"])
def test_a_header_without_frames_is_one_line(tmp_path, lines, command, capsys):
    """The viewer drew frame 0 of a replay that had none and never started."""
    path = tmp_path / "h.jsonl"
    path.write_text(lines[0] + "\n")
    argv = [command, str(path), *{"view": ["-o", str(tmp_path / "p.html")]}.get(command, [])]
    if command == "render":
        argv += ["--gif", str(tmp_path / "r.gif")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"teamplay: error: {path}: a header and no frame: not a replay of a match"]
