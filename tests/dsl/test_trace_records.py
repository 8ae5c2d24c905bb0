"""A replay whose decision records are not what a match writes is one clear line from `trace`
and `view` (file, the frame's line, the frame and the field), never a traceback."""

from __future__ import annotations

import copy

import orjson
import pytest

from teamplay.cli.main import main

HOME, AWAY = "dave-hetero-g", "market"  # a `match` step against `lowest` steps


@pytest.fixture(scope="module")
def lines(tmp_path_factory):
    """A traced 5-second match, as its parsed lines."""
    path = tmp_path_factory.mktemp("records") / "m.jsonl"
    argv = ["match", HOME, AWAY, "--seed", "2", "--duration", "5", "--quiet"]
    assert main([*argv, "--replay", str(path)]) == 0
    return [orjson.loads(line) for line in path.read_bytes().splitlines()]


def _first(lines, robot: int, key: str) -> int:
    """The line number (0-based) of the first frame whose trace changes `key` of `robot`."""
    return next(n for n, r in enumerate(lines) if key in r.get("trace", {}).get(str(robot), {}))


def _why(lines, robot, field, value):
    def change(out):
        n = _first(out, robot, "why")
        entry = out[n]["trace"][str(robot)]["why"][0]
        entry[field] = value
        return n

    return change


def _set(robot, key, value):
    def change(out):
        n = _first(out, robot, key)
        out[n]["trace"][str(robot)][key] = value
        return n

    return change


def _entry(robot, value):
    def change(out):
        n = _first(out, robot, "why")
        out[n]["trace"][str(robot)]["why"][0] = value
        return n

    return change


def _header(team_key, value):
    def change(out):
        team = out[0]["teams"][1]
        team[team_key] = value(team[team_key]) if callable(value) else value
        return 0

    return change


def _key(key):
    def change(out):
        n = _first(out, 1, "why")
        out[n]["trace"][key] = out[n]["trace"].pop("1")
        return n

    return change


# (what is wrong, the change, what the line names); robot 1 is a marker (`match`), robot 6 an
# east player ranked by `lowest` steps. (A record's role and branch, and the shape of the
# header's team descriptions, the replay reader checks first: tests/cli, tests/fuzz.)
BAD = {
    "why entry a number": (_entry(6, 3), "why[0]"),
    "why entry too short (a list)": (_entry(6, [1, [6]]), "why[0]"),
    "step index as text": (_why(None, 6, "step", "1"), "why[0].step"),
    "keys as text": (_why(None, 6, "keys", ["a"]), "why[0].keys"),
    "winners as text": (_why(None, 6, "winners", ["6"]), "why[0].winners"),
    "sensed as a number": (_why(None, 6, "sensed", 1), "why[0].sensed"),
    "a field too many": (_why(None, 6, "extra", 1), "why[0]"),
    "match pairs of three": (_why(None, 1, "pairs", [[1, 2, 3]]), "why[0].pairs"),
    "step a player step": (_why(None, 1, "step", 0), "why[0]"),
    "sent as a list": (_set(6, "sent", [1, 2]), "sent"),
    "values of text": (_set(6, "values", ["x"]), "values"),
    "a step as a number": (_header("steps", [5, 5, 5, 5]), "steps[0]"),
    "a step of no kind": (_header("steps", [{"kind": "nearest", "roles": []}]), "steps[0]"),
    "a step's roles as text": (_header("steps", [{"kind": "rest", "roles": "x"}]), "roles"),
    "branches of two": (_header("branches", lambda b: [x[:2] for x in b]), "branches[0]"),
    # (the replay's reader refuses these keys first, naming the field they are keys of)
    "a superscript two as robot": (_key("²"), "a key of `trace`"),
    "an Arabic-Indic one as robot": (_key("١"), "a key of `trace`"),
}


@pytest.mark.parametrize("name", sorted(BAD))
@pytest.mark.parametrize("command", ["trace", "view"])
def test_a_bad_record_is_one_line_naming_file_frame_and_field(
    name, command, lines, tmp_path, capsys
):
    change, field = BAD[name]
    out = copy.deepcopy(lines)
    number = change(out) + 1
    path = tmp_path / "bad.jsonl"
    path.write_bytes(b"\n".join(orjson.dumps(r) for r in out) + b"\n")
    capsys.readouterr()
    page = tmp_path / "x.html"
    argv = [command, str(path)] if command == "trace" else [command, str(path), "-o", str(page)]
    assert main(argv) == 2
    got = capsys.readouterr()
    err = got.err.strip().splitlines()
    assert "Traceback" not in got.out + got.err
    assert len(err) == 1, err
    assert f"{path}:{number}:" in err[0]
    assert field in err[0]
    if number > 1 and name not in ("a superscript two as robot", "an Arabic-Indic one as robot"):
        assert f"frame {number - 2}," in err[0]
    assert not page.exists()


def test_a_version_2_record_of_a_match_step_reads_as_its_own_record(lines, tmp_path, capsys):
    """Version 2 wrote a `match` step's record as a list of three; `trace` reads it."""
    out = copy.deepcopy(lines)
    out[0]["version"] = 2
    for record in out[1:]:
        for change in record.get("trace", {}).values():
            if "why" in change:
                change["why"] = [list(e.values()) for e in change["why"]]
    path = tmp_path / "old.jsonl"
    path.write_bytes(b"\n".join(orjson.dumps(r) for r in out) + b"\n")
    assert main(["trace", str(path)]) == 0
    text = capsys.readouterr().out
    assert "marks #" in text and "→" in text
