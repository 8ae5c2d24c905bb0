"""The checker's verdicts on small files, and the assignment runtime on known answers."""

from __future__ import annotations

import math
import random

import pytest

from teamplay.dsl.compiler import (
    _assign,
    _optimal,
    let_function,
)
from teamplay.dsl.teams import check_file, compile_file
from teamplay.dsl.vocabulary import RUNTIME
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
        ("dist(ball) * dist(ball) + t_dist(ball)", []),  # m·m is an unknown unit: no claim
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


def test_greedy_assignment_with_counts_thresholds_and_ties():
    """Player 0 is the goalie; then the two lowest keys below 3.0; then everyone else."""
    key_of = {0: 5.0, 1: 1.0, 2: 1.0, 3: 9.0, 4: 0.5}
    roles = {}
    for me in range(5):
        mates = tuple(q for q in range(5) if q != me)
        keys = [key_of[q] for q in (me, *mates)]
        steps = (
            ("players", 0, (0,), 10**6, math.inf, 0.0, None),
            ("keys", 1, keys, 2, 3.0, 0.0, None),
            ("rest", 2, None, 10**6, math.inf, 0.0, None),
        )
        roles[me] = _assign(me, mates, steps)
    # 4 (0.5) and 1 (1.0) win; 2 ties with 1 at 1.0 and loses to the lower number
    assert roles == {0: 0, 1: 1, 2: 2, 3: 2, 4: 1}


def test_hysteresis_keeps_the_last_winner_until_beaten_by_the_margin():
    memory: dict = {}

    def winner(my_key, mate_key, margin):
        step = (
            ("keys", 0, [my_key, mate_key], 1, math.inf, margin, None),
            ("rest", 1, None, 10**6, math.inf, 0.0, None),
        )
        return _assign(0, (1,), step, memory) == 0

    assert winner(1.0, 2.0, 0.5)  # I win outright
    assert winner(1.3, 1.0, 0.5)  # a better rival, but not by more than the margin
    assert not winner(1.6, 1.0, 0.5)  # beaten by more than the margin: it changes hands
    assert not winner(1.3, 1.0, 0.5)  # and now the rival has the bonus


def test_unheard_teammates_cannot_win_and_total_silence_falls_back_on_sensing():
    inf = math.inf

    def step(keys, fallback):
        return (
            ("keys", 0, keys, 1, inf, 0.0, fallback),
            ("rest", 1, None, 10**6, inf, 0.0, None),
        )

    # teammate 1 is silent (maybe failed); teammate 2 bids less than me: 2 wins
    assert _assign(0, (1, 2), step([3.0, inf, 2.0], [0.1, 0.5, 0.9])) == 1
    assert _assign(0, (1, 2), step([3.0, inf, inf], [0.1, 0.5, 0.9])) == 0  # fallback: closest
    assert _assign(0, (1, 2), step([3.0, inf, inf], [0.9, 0.5, 0.1])) == 1


def test_optimal_assignment_maximises_team_profit_not_greedy_choice():
    # the paper's Fig. 2 idea: robot 0 is cheapest for both roles, but giving it the role it is
    # much better at and the other role to robot 1 costs less in all
    costs = [
        [1.0, 1.2, 9.0],  # attacker: robots 0, 1, 2
        [2.0, 9.0, 2.5],
    ]  # defender
    chosen = _optimal((10, 20), costs, (0, 1, 2), {0, 1, 2})
    assert chosen == {1: 10, 0: 20}  # total 1.2 + 2.0 = 3.2 < greedy 1.0 + 2.5 = 3.5


def test_free_direction_steers_around_a_robot_in_the_way():
    free = RUNTIME["free_direction"]
    target = complex(1.0, 0.0)
    assert free(target, [], 0.3, 0.14, 0.06) == target
    blocked = free(target, [complex(0.2, 0.0)], 0.3, 0.14, 0.06)
    assert abs(blocked) == pytest.approx(1.0)
    assert abs(math.atan2(blocked.imag, blocked.real)) == pytest.approx(math.asin(0.14 / 0.2))
    behind = free(target, [complex(-0.2, 0.0)], 0.3, 0.14, 0.06)
    assert behind == target  # a robot behind me does not block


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
