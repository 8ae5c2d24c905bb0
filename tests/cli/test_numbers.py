"""Numbers at the edges on the command line: one line naming the place and the range, exit 2."""

from __future__ import annotations

import pytest

from teamplay.cli.main import main

GO_TO_BALL = """team: T
roles:
  chase:
    move: toward(ball)
    kick: can_kick
assign:
  - chase: {rest: true}
"""


@pytest.mark.parametrize("duration", ["1e308", "1e9", "inf", "nan", "0", "86401"])
def test_a_duration_out_of_range_is_one_line_and_exit_2(duration, capsys):
    assert main(["match", "go-to-ball", "static", "--duration", duration, "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    errors = [line for line in err.splitlines() if "error" in line]
    assert errors == [
        "teamplay: error: argument --duration: must be more than 0 and at most 86400 seconds, "
        f"got {duration}"
    ]


@pytest.mark.parametrize(
    "extra, place, message",
    [
        (
            "params:\n  x: " + "9" * 400 + "\n",
            "9:6",
            "TP001 number with 400 digits is out of range",
        ),
        ("params:\n  x: " + "9" * 5000 + "\n", "9:6", "TP001 number with 5000 digits"),
        ("memory: .inf\n", "8:9", "TP113 `memory` must be a number from 0 to 86400 s, got .inf"),
        ("params:\n  x: .nan\n", "9:6", "TP113 param `x` must be a finite number"),
        ("params:\n  x: {value: 1, range: [.nan, 2]}\n", "9:24", "TP113 param `x`: `range` must"),
        ("params:\n  x: 1e-3\n", None, None),
    ],
)
def test_numbers_in_a_strategy_file(tmp_path, capsys, extra, place, message):
    path = tmp_path / "t.yaml"
    path.write_text(GO_TO_BALL + extra)
    code = main(["match", str(path), "static", "--duration", "1", "--quiet"])
    out = capsys.readouterr()
    assert "Traceback" not in out.out + out.err
    if message is None:
        assert code == 0
        return
    assert code == 2
    assert f"{path}:{place}: {message}" in out.err


def test_a_learn_step_every_inf_is_refused_before_any_match(tmp_path, capsys):
    text = tmp_path / "t.yaml"
    roles = GO_TO_BALL.replace("  - chase: {rest: true}\n", "").replace(
        "assign:", "  wait:\n    move: toward(own_goal)\nassign:"
    )
    text.write_text(
        roles + "  - learn:\n      actions: [chase, wait]\n      every: .inf\n"
        "      state: {d: {value: dist(ball), range: [0, 3]}}\n"
    )
    assert main(["lint", str(text)]) == 1  # lint: 1 for a file with findings
    first = capsys.readouterr().out.splitlines()[0]
    assert first == (
        f"{text}:11:14: TP113 `every` must be a number greater than 0 and at most 86400 s, got .inf"
    )
    out = str(tmp_path / "m.npz")
    assert main(["train", str(text), "--against", "static", "--matches", "1", "--out", out]) == 2
    assert "TP113 `every`" in capsys.readouterr().err


def test_a_match_file_with_exponents_plays(tmp_path, capsys):
    rules = tmp_path / "m.yaml"
    rules.write_text("noise: 1e-3\nduration: 2E0\n")
    assert main(["match", "go-to-ball", "static", "--rules", str(rules), "--quiet"]) == 0
    assert "41 steps" in capsys.readouterr().out
