"""Replay files as input: each damaged or hostile file is one clear line naming the file (and
the line), exit 2, checked record by record with limits before anything big is kept."""

from __future__ import annotations

import gzip
import json
import re
import zlib

import pytest

from teamplay.cli.main import main
from teamplay.engine.replay import read_replay
from teamplay.util.errors import ReplayError
from tests.bounded import run_bounded


@pytest.fixture(scope="module")
def lines(tmp_path_factory):
    """The lines of a real replay: 1 s of play, traced."""
    path = tmp_path_factory.mktemp("replay") / "r.jsonl"
    assert (
        main(["match", "go-to-ball", "static", "--duration", "1", "--quiet", "--replay", str(path)])
        == 0
    )
    return path.read_text().splitlines()


def _write(tmp_path, lines) -> str:
    path = tmp_path / "bad.jsonl"
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def _header(lines, **changes):
    header = json.loads(lines[0])
    for key, value in changes.items():
        if value is None:
            header.pop(key)
        else:
            header[key] = value
    return [json.dumps(header), *lines[1:]]


def _rule(lines, **rules):
    header = json.loads(lines[0])
    header["rules"].update(rules)
    return [json.dumps(header), *lines[1:]]


def _frame(lines, number, **changes):
    frame = json.loads(lines[number - 1])
    frame.update(changes)
    return [*lines[: number - 1], json.dumps(frame), *lines[number:]]


CASES = {
    "a header without rules": (
        lambda ls: _header(ls, rules=None),
        1,
        "the header: object missing required field `rules`",
    ),
    "a negative field": (
        lambda ls: _rule(ls, field_length=-3),
        1,
        "rule `field_length`: must be a number from 0.5",
    ),
    "a huge field": (lambda ls: _rule(ls, field_width=1e300), 1, "rule `field_width`"),
    "a string rule": (
        lambda ls: _rule(ls, step="fast"),
        1,
        "the header: `rules.step`: expected `float`, got `str`",
    ),
    "teams a number": (
        lambda ls: _header(ls, teams=1e308),
        1,
        "the header: `teams`: expected `array`, got `float`",
    ),
    "a role its team lacks": (
        lambda ls: _frame(ls, 2, trace={"0": {"role": 99}}),
        2,
        "frame 0: `trace.0`: it names a role or branch its team does not have",
    ),
    "a trace for robot 12": (
        lambda ls: _frame(ls, 2, trace={"12": {"role": 0}}),
        2,
        "for robot '12', which the header",
    ),
    "no robots": (
        lambda ls: _header(ls, robots=None),
        1,
        "the header: object missing required field `robots`",
    ),
    "a string time": (
        lambda ls: _frame(ls, 3, t="soon"),
        3,
        "frame 1: `t`: expected `float`, got `str`",
    ),
    "a string robot": (
        lambda ls: _frame(ls, 4, robots=[["x", 0, 0]] * 10),
        4,
        "frame 2: `robots[0][0]`: expected `float`, got `str`",
    ),
    "a robot far away": (
        lambda ls: _frame(ls, 4, robots=[[1e9, 0, 0]] * 10),
        4,
        "frame 2: `robots[0][0]`: expected `float` <= 1000.0",
    ),
    "a ball of three": (
        lambda ls: _frame(ls, 2, ball=[0, 0, 0]),
        2,
        "frame 0: `ball`: expected `array` of length <= 2",
    ),
    "nine robots": (
        lambda ls: _frame(ls, 2, robots=[[0, 0, 0]] * 9),
        2,
        "frame 0: `robots` has 9; the header lists 10",
    ),
    "NaN in a frame": (
        lambda ls: [*ls[:2], re.sub(r'"t":[0-9.]+', '"t":NaN', ls[2]), *ls[3:]],
        3,
        "not JSON",
    ),
    "deeply nested JSON": (
        lambda ls: [*ls[:2], '{"t": ' + "[" * 5000 + "]" * 5000 + "}", *ls[2:]],
        3,
        "frame 1: `t`: expected `float`, got `array`",
    ),
    "a list for a frame": (
        lambda ls: [*ls[:2], "[1, 2]", *ls[2:]],
        3,
        "frame 1: expected `object`, got `array`",
    ),
    "the result line twice": (lambda ls: [*ls, ls[-1]], 24, "a result line that is not the last"),
    "more frames than steps": (
        lambda ls: [*ls[:-1], *[ls[2]] * 30, ls[-1]],
        24,
        "more frames than the match's 21 steps",
    ),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_damaged_replay_is_one_clear_error_at_its_line(tmp_path, lines, name):
    change, line, message = CASES[name]
    path = _write(tmp_path, change(lines))
    with pytest.raises(ReplayError) as caught:
        read_replay(path)
    assert message in caught.value.message
    assert (caught.value.place.path, caught.value.place.line) == (path, line)


@pytest.mark.parametrize(
    "command", [["trace"], ["render", "--png", "x.png"], ["view", "-o", "x.html"]]
)
def test_every_command_that_reads_a_replay_says_one_line(tmp_path, lines, command, capsys):
    path = _write(tmp_path, _rule(lines, field_length=-3))
    argv = [command[0], path, *[str(tmp_path / a) if "." in a else a for a in command[1:]]]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"{path}:1:1: the header's rules" in err[0]


def test_a_corrupt_deflate_body(tmp_path, lines):
    path = tmp_path / "r.jsonl.gz"
    raw = bytearray(gzip.compress("\n".join(lines).encode()))
    raw[40:60] = b"\xff" * 20
    path.write_bytes(bytes(raw))
    with pytest.raises(ReplayError, match="cannot read replay"):
        read_replay(path)


def _bomb(path, line: bytes, count: int) -> None:
    packer = zlib.compressobj(1, zlib.DEFLATED, 31)
    with open(path, "wb") as out:
        chunk = line * ((1 << 20) // len(line))
        for _ in range(count):
            out.write(packer.compress(chunk))
        out.write(packer.flush())


@pytest.mark.parametrize("what", ["zeros", "frames"])
def test_a_gzip_bomb_fails_fast_with_little_memory(tmp_path, lines, what):
    """A few MB of gzip holding 1 GiB: of zeros, or of one frame again and again."""
    path = tmp_path / "bomb.jsonl.gz"
    if what == "zeros":
        _bomb(path, b"\0", 1024)
    else:
        head = gzip.compress((lines[0] + "\n").encode())
        _bomb(tmp_path / "tail.gz", (lines[2] + "\n").encode(), 1024)
        path.write_bytes(head + (tmp_path / "tail.gz").read_bytes())  # two gzip members
    assert path.stat().st_size < 16 << 20
    code, err, peak = run_bounded(["trace", str(path)])
    assert code == 2 and len(err) == 1, err
    assert "a line longer than" in err[0] or "more frames than the match's 21 steps" in err[0]
    assert peak < 300, f"peak memory {peak} MB"
