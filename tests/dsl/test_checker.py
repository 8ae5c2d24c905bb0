"""The checker's verdicts on small files, and compiled formulas on known answers."""

from __future__ import annotations

import random

import pytest

from teamplay.dsl.compiled import let_function
from teamplay.dsl.pipeline import check_file, compile_file
from teamplay.engine.protocol import Percept
from teamplay.engine.rules import Rules

TAIL = "roles:\n  r:\n    move: toward(ball)\n    speed: x\nassign:\n  - r: {rest: true}\n"


def _codes(tmp_path, text, name="t.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return [(d.code, d.message) for d in check_file(path).diagnostics]


@pytest.mark.parametrize(
    "formula, expected",
    [
        ("mu * t_dist(ball) + mu * dist(ball)", []),  # weights carry the units
        ("2 * t_dist(ball) + 3 * dist(ball)", ["TP106"]),  # plain numbers do not
        ("t_dist(ball) + wait", ["TP106"]),  # wait is declared in metres
        ("if time > 1 then t_dist(ball) else dist(ball)", ["TP106"]),
        ("min(t_dist(ball), dist(ball))", ["TP106"]),
        ("dist(ball) * dist(ball) + t_dist(ball)", ["TP106"]),  # m^2 + s
        ("t_dist(ball) + dist(ball) / kick_speed", []),  # s + m / (m/s): both seconds
        ("dist(ball) / top_speed + dist(ball)", ["TP106"]),  # s + m
        ("dist(ball) * dist(ball) / dist(ball) + dist(ball)", []),  # m^2 / m is m
    ],
)
def test_units(tmp_path, formula, expected):
    text = (
        f"team: U\nparams:\n  mu: 2\n  wait: {{value: 1, unit: m}}\nlet:\n  x: {formula}\n" + TAIL
    )
    assert [c for c, _ in _codes(tmp_path, text) if c not in ("TP111",)] == expected


def test_extends_overrides_and_reports_cycles(tmp_path):
    (tmp_path / "base.yaml").write_text(
        "params:\n  gain: 1\nlet:\n  x: gain * 2\nroles:\n  r: {move: toward(ball), speed: x}\n"
    )
    (tmp_path / "team.yaml").write_text(
        "team: T\nextends: base.yaml\nparams:\n  gain: 0.25\nassign:\n  - r: {rest: true}\n"
    )
    team = compile_file(tmp_path / "team.yaml")
    assert team.checked.strategy.params["gain"].value == 0.25
    (tmp_path / "a.yaml").write_text("team: A\nextends: b.yaml\n" + TAIL.replace("speed: x", ""))
    (tmp_path / "b.yaml").write_text("extends: a.yaml\n")
    codes = [c for c, _ in _codes(tmp_path, (tmp_path / "a.yaml").read_text(), "a.yaml")]
    assert "TP003" in codes


def test_a_base_file_lints_without_whole_team_rules(tmp_path):
    assert _codes(tmp_path, "let:\n  spare: dist(ball)\n") == []


@pytest.mark.parametrize(
    "assign, code",
    [
        ("  - optimal: {r: cost, s: nope}\n", "TP101"),
        ("  - optimal: {r: quiet, s: cost}\n", "TP110"),
        ("  - optimal: {r: cost, q: cost}\n", "TP108"),
        ("  - r: {closest: ball, fallback: ball}\n", "TP002"),
        ("  - r: {rest: true, hysteresis: 1}\n", "TP002"),
        ("  - r: {lowest: cost, fallback: dist(ball)}\n", "TP105"),
    ],
)
def test_assignment_steps_are_checked(tmp_path, assign, code):
    text = (
        "team: A\nlet:\n  cost: dist(ball)\n  quiet: dist(own_goal)\nbroadcast: [cost]\n"
        "roles:\n  r: {move: toward(ball), speed: quiet}\n  s: toward(own_goal)\nassign:\n"
        + assign
        + "  - s: {rest: true}\n"
    )
    assert code in [c for c, _ in _codes(tmp_path, text)]


def _percept(rng):
    def v():
        return (rng.uniform(-1, 1), rng.uniform(-0.6, 0.6))

    return Percept(
        0,
        0.0,
        "west",
        0,
        (0.0, 0.0),
        0.0,
        v(),
        (-1.37, 0.0),
        (1.37, 0.0),
        [v() for _ in range(4)],
        (1, 2, 3, 4),
        [v() for _ in range(5)],
        False,
        0,
        0,
        0,
        Rules(),
    )


def test_lowest_of_is_the_argmin_and_others_holds_everyone(tmp_path):
    path = tmp_path / "t.yaml"
    path.write_text(
        "team: T\nlet:\n  near: lowest_of(opponents, dist(it - ball))\n"
        "  far: highest_of(teammates, dist(it))\n  n: count(others)\n"
        "roles:\n  r:\n    move: near + far\n    speed: n\nassign:\n  - r: {rest: true}\n"
    )
    values = let_function(compile_file(path))
    rng = random.Random(5)
    for _ in range(200):
        p = _percept(rng)
        got = values(p)
        ball = complex(*p.ball)
        opponents = [complex(*o) for o in p.opponents]
        assert got["near"] == min(opponents, key=lambda o: abs(o - ball))
        assert got["far"] == max((complex(*m) for m in p.teammates), key=abs)
        assert got["n"] == 9.0


def test_the_grid_has_twelve_cells_the_same_from_either_end(tmp_path):
    path = tmp_path / "t.yaml"
    path.write_text(
        "team: T\nlet:\n  here: cell(me)\n  ball_cell: cell(ball)\n"
        "  crowd: count(opponents, cell(it) == ball_cell)\n"
        "roles:\n  r:\n    move: toward(ball)\n    speed: here + crowd\n"
        "assign:\n  - r: {rest: true}\n"
    )
    team = compile_file(path)
    rules = Rules()

    def percept_at(side, x, y):
        goal = rules.goal_point(side)
        other = rules.goal_point("east" if side == "west" else "west")
        return Percept(
            0,
            0.0,
            side,
            1,
            (x, y),
            0.0,
            (0.0, 0.0),
            (goal[0] - x, goal[1] - y),
            (other[0] - x, other[1] - y),
            [(1.0, 0.0)] * 4,
            (0, 2, 3, 4),
            [(0.01, 0.0)] * 5,
            False,
            0,
            0,
            0,
            rules,
        )

    west, east = let_function(team, rules, "west"), let_function(team, rules, "east")
    # attacking east: our corner on the right wing is cell 0, theirs on the left wing 11
    assert west(percept_at("west", -1.2, -0.7))["here"] == 0.0
    assert west(percept_at("west", 1.2, 0.7))["here"] == 11.0
    assert west(percept_at("west", 0.3, 0.0))["here"] == 6.0  # centre band, forward midfield
    # the east team sees the field turned round: the same cells from its own end
    assert east(percept_at("east", 1.2, 0.7))["here"] == 0.0
    assert east(percept_at("east", -1.2, -0.7))["here"] == 11.0
    cells = {
        west(percept_at("west", x, y))["here"]
        for x in (-1.0, -0.3, 0.3, 1.0)
        for y in (-0.5, 0.0, 0.5)
    }
    assert cells == {float(c) for c in range(12)}
    assert west(percept_at("west", 0.3, 0.0))["crowd"] == 5.0  # all opponents in my cell
