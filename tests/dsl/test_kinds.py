"""The assign-step kinds: each is one registry entry, every shipped team's match can be traced,
and each kind's decision records survive the replay and read the same in `teamplay trace`
(text and JSON), in the Python API and in the viewer's panel (headless Chromium)."""

from __future__ import annotations

import dataclasses
import json

import msgspec
import orjson
import pytest

from teamplay.cli.main import main
from teamplay.dsl.kinds import KINDS, Kind, register
from teamplay.dsl.kinds.base import kind_of
from teamplay.dsl.pipeline import compile_file
from teamplay.dsl.runtime.records import encode
from teamplay.dsl.teams import shipped_teams
from teamplay.dsl.trace import read_trace
from tests.browser import browser

DURATION = "10"  # seconds: 200 steps


def test_a_kind_registered_twice_is_refused():
    again = dataclasses.replace(KINDS["closest"])
    with pytest.raises(ValueError, match="registered twice"):
        register(again)
    with pytest.raises(ValueError, match="registered twice"):
        register(Kind(**{**_fields(KINDS["rest"]), "name": "everyone_else"}))
    assert list(KINDS)[:3] == ["player", "closest", "lowest"]


def _fields(kind: Kind) -> dict:
    return {f.name: getattr(kind, f.name) for f in dataclasses.fields(kind)}


def _play(folder, home, away, seed=1):
    path = folder / f"{home}-{away}.jsonl.gz"
    argv = ["match", home, away, "--seed", str(seed), "--duration", DURATION, "--quiet"]
    assert main([*argv, "--replay", str(path)]) == 0
    return path


def _trace(capsys, *argv):
    capsys.readouterr()
    code = main(["trace", *map(str, argv)])
    out = capsys.readouterr()
    assert code == 0, out.err
    assert "Traceback" not in out.out + out.err
    return out.out


TEAMS = sorted(shipped_teams())


@pytest.mark.parametrize("team", TEAMS)
def test_every_shipped_team_s_match_traces_as_text_and_json(team, tmp_path, capsys):
    """Each shipped team (the learning ones with their models) plays a short match, west,
    against the next team of the list, and `teamplay trace` reads it all."""
    opponent = TEAMS[(TEAMS.index(team) + 1) % len(TEAMS)]
    path = _play(tmp_path, team, opponent)
    text = _trace(capsys, path)
    rows = text.splitlines()
    assert rows[0].split()[:3] == ["t", "robot", "role"]
    assert any(" west #" in row for row in rows[1:]) and any(" east #" in row for row in rows[1:])
    trace = read_trace(path)
    roles = set(trace.teams[0].roles)
    lines = [json.loads(line) for line in _trace(capsys, path, "--json").splitlines()]
    west = [line for line in lines if line["side"] == "west"]
    assert west and {line["role"] for line in west} <= roles
    for line in west:
        for entry in line["why"]:
            step = trace.teams[0].steps[entry["step"]]
            record = KINDS[step.kind].record
            assert record is not None
            assert list(entry) == [f.name for f in dataclasses.fields(record)]


def _team_with(kind: str) -> str:
    """The first shipped team with a step of this kind."""
    for name in TEAMS:
        steps = compile_file(shipped_teams()[name]).checked.strategy.assign
        if any(kind_of(step).name == kind for step in steps):
            return name
    raise AssertionError(f"no shipped team has a `{kind}` step: add one to test the kind")


@pytest.fixture(scope="module")
def played(tmp_path_factory):
    """For each kind of step, a short match of a team using it, as a replay and a viewer page."""
    folder = tmp_path_factory.mktemp("kinds")
    out = {}
    for kind in KINDS:
        home = _team_with(kind)
        path = _play(folder, home, "riy" if home != "riy" else "market", seed=3)
        page = folder / f"{kind}.html"
        assert main(["view", str(path), "-o", str(page)]) == 0
        out[kind] = (path, page)
    return out


def _where(trace, kind: str):
    """(frame, robot, its decision) of the first west robot whose record shows this kind: a
    record of one of its steps, the learned values, or (a step that ranks nothing) the role."""
    team = trace.teams[0]
    indexes = [k for k, s in enumerate(team.steps) if s.kind == kind]
    for frame, records in enumerate(trace.frames):
        for robot, record in enumerate(records[:5]):
            if record is None:
                continue
            if KINDS[kind].record is not None:
                if any(e.step in indexes for e in record.why):
                    return frame, robot, record
            elif kind == "learn":
                if record.values:
                    return frame, robot, record
            elif any(team.roles[record.role] in team.steps[k].roles for k in indexes) and not any(
                robot in e.outcome for e in record.why if hasattr(e, "winners")
            ):
                return frame, robot, record
    raise AssertionError(f"no record of a `{kind}` step in the trace")


@pytest.mark.parametrize("kind", list(KINDS))
def test_each_kind_s_records_survive_the_replay(kind, played, capsys):
    """Written and read back, the records are the ones the file holds (encode, file, decode);
    a version-2 file of the same records (lists in field order) reads into the same records;
    `trace` shows them in text and in JSON."""
    path, _ = played[kind]
    trace = read_trace(path)
    frame, robot, record = _where(trace, kind)
    current = None
    for f in trace.replay.frames[: frame + 1]:
        raw = f.get("trace", {}).get(str(robot))  # (the reader keeps records raw)
        change = {} if raw is None else msgspec.json.decode(raw)
        current = change.get("why", current)
    assert [orjson.loads(orjson.dumps(encode(r))) for r in record.why] == current
    old = path.with_name(f"old-{kind}.jsonl")
    old.write_bytes(_as_version_2(path))
    assert read_trace(old).frames == trace.frames
    lines = [json.loads(line) for line in _trace(capsys, path, "--json").splitlines()]
    t = trace.replay.frames[frame]["t"]
    player = trace.replay.robots[robot]["player"]
    (mine,) = [x for x in lines if x["t"] == t and x["side"] == "west" and x["player"] == player]
    assert mine["why"] == current
    assert mine["role"] == trace.teams[0].roles[record.role]
    text = _trace(capsys, path, "--every-step", "--robot", f"west:{player}")
    row = next(r for r in text.splitlines() if r.startswith(f"{t:.2f} "))
    assert mine["role"] in row


def _as_version_2(path) -> bytes:
    """The replay as version 2 wrote it: each `why` entry a list of its fields."""
    import gzip

    lines = gzip.decompress(path.read_bytes()).splitlines()
    header = orjson.loads(lines[0])
    out = [orjson.dumps({**header, "version": 2})]
    for line in lines[1:]:
        frame = orjson.loads(line)
        for change in frame.get("trace", {}).values():
            if "why" in change:
                change["why"] = [list(e.values()) for e in change["why"]]
        out.append(orjson.dumps(frame))
    return b"\n".join(out) + b"\n"


@pytest.fixture(scope="module")
def chromium():
    with browser() as launched:
        yield launched


def _panel(chromium, page_path, frame, robot) -> str:
    page = chromium.new_page(viewport={"width": 1400, "height": 900})
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(page_path.resolve().as_uri())
    page.wait_for_function("window.teamplayViewer && window.teamplayViewer.ready")
    page.evaluate("window.teamplayViewer.ready")
    page.evaluate(f"window.teamplayViewer.seek({frame})")
    page.evaluate(f"window.teamplayViewer.select({robot})")
    text = page.evaluate("window.teamplayViewer.panelText()")
    html = page.evaluate("document.getElementById('panel').innerHTML")
    assert errors == [] and page.evaluate("window.teamplayViewer.errors") == []
    page.close()
    return text, html


@pytest.mark.parametrize("kind", list(KINDS))
def test_the_viewer_s_panel_shows_each_kind_s_record(kind, played, chromium):
    path, page_path = played[kind]
    trace = read_trace(path)
    frame, robot, record = _where(trace, kind)
    team = trace.teams[0]
    text, html = _panel(chromium, page_path, frame, robot)
    role = team.roles[record.role]
    assert role in text
    for entry in record.why:
        step = team.steps[entry.step]
        assert f"step {entry.step}, {step.kind}" in text
        assert f'data-step="{entry.step}"' in html
        if step.kind in ("closest", "lowest"):
            assert (
                f"my own {'(sensed: no teammate heard) distance' if entry.sensed else step.by}"
                in text
            )
            mine = "—" if entry.mine is None else f"{entry.mine / 1000:.3f}"
            assert mine in text
        if step.kind == "match" and robot in [q for q, _ in entry.pairs]:
            target = dict(entry.pairs)[robot]
            assert f"I mark #{target} at" in text
        if step.kind == "optimal":
            for r, q in entry.given:
                assert f"{team.roles[r]} to #{q}" in text
    if kind == "learn":
        assert "learned" in text
        assert f"{record.values[0] / 1000:.3f}" in text or "—" in text
    elif KINDS[kind].record is None:
        assert f"{kind} step gives {role}" in text
