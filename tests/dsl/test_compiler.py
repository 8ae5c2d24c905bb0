"""Compiled formulas compute what the same formulas compute in plain Python; nothing is eval'd."""

from __future__ import annotations

import cmath
import math
import random

import pytest

from teamplay.dsl.compiled import let_function
from teamplay.dsl.pipeline import compile_file
from teamplay.engine.match import Match
from teamplay.engine.protocol import Percept
from teamplay.engine.rules import Rules
from teamplay.util.errors import ControllerError, StrategyError, StrategyRuntimeError
from tests.pyteams import still

RULES = Rules()

FORMULAS = """
team: Formulas
params:
  mu1: 1.5
  mu2: 0.7
let:
  d_ball: dist(ball)
  a_goal: angle(opp_goal - ball)
  cost: mu1 * t_dist(ball) + mu2 * t_align(ball, then=opp_goal)
  align_only: t_align(opp_goal)
  sweet: behind(ball, opp_goal, 0.06)
  field: >-
    0.8 * avoid(teammates, sphere=1.0, safety=0.16)
    + 1.2 * swirl(ball, (own_goal + ball) / 2, sphere=0.5) + toward(sweet)
  attract: linear_attraction(own_goal, full=0.3, dead=0.2)
  crowd: count(opponents, dist(it - ball) < 0.4)
  nearest_mate: min_of(teammates, dist(it - ball))
  any_behind: any(teammates, it.x * opp_goal.x < 0)
  push: sum_of(opponents, inverse_square(it, -1.0))
  pick: if d_ball < 0.5 and not any_behind then 1 else max(2, crowd) ^ 2
  clear: clearance(opp_goal, opponents)
  lane: clearance(opp_goal, opponents, start=ball)
  closest_opp: closest(opponents, to=ball)
  spot_x: spot(0.5, -0.2).x
  wall: walls(0.01)
  bits: 4 * (if d_ball < nearest_mate then 1 else 0) + (if ball.x * opp_goal.x > 0 then 1 else 0)
  ratio: d_ball / (nearest_mate - nearest_mate)
roles:
  r:
    move: >-
      toward(ball) + 0 * (field + attract + push + wall + closest_opp)
      * (pick + clear + lane + spot_x + bits + cost + align_only + a_goal + ratio)
assign:
  - r: {rest: true}
"""


def _unit(v):
    return v / abs(v) if abs(v) else 0j


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi if (a + math.pi) % (2 * math.pi) else math.pi


def reference(p) -> dict:
    """The same formulas, written by hand in plain Python over the same percept."""
    ball, own, opp = complex(*p.ball), complex(*p.own_goal), complex(*p.opp_goal)
    pos = complex(*p.position)
    mates = [complex(*v) for v in p.teammates]
    opps = [complex(*v) for v in p.opponents]
    out = {}
    out["d_ball"] = abs(ball)
    out["a_goal"] = cmath.phase(opp - ball)
    turn = abs(_wrap(cmath.phase(opp - ball) - cmath.phase(ball))) / RULES.robot_turn_rate
    out["cost"] = 1.5 * abs(ball) / RULES.robot_speed + 0.7 * turn
    out["align_only"] = abs(_wrap(cmath.phase(opp) - p.heading)) / RULES.robot_turn_rate
    out["sweet"] = ball + 0.06 * _unit(ball - opp)
    avoid, biggest = 0j, 0.0
    for m in mates:
        d = max(abs(m) - 0.06, 0.0)
        s = 1e14 if d < 0.16 else (1.0 - d) / (1.0 - 0.16) if d < 1.0 else 0.0
        if s:
            avoid -= _unit(m) * s
            biggest = max(biggest, s)
    if abs(avoid) > 1:
        avoid = _unit(avoid) * biggest
    half = (own + ball) / 2
    swirl = 0j
    if abs(ball) < 0.5:
        delta = _wrap(cmath.phase(half) - cmath.phase(ball))
        if abs(delta) < math.pi / 2:
            swirl = _unit(ball) * (-1j if delta < 0 else 1j) * (0.5 - abs(ball)) / 0.5
    out["field"] = 0.8 * avoid + 1.2 * swirl + _unit(out["sweet"])
    d = abs(own)
    out["attract"] = 0j if d <= 0.2 else _unit(own) * min(1.0, (d - 0.2) / 0.1)
    out["crowd"] = float(sum(abs(o - ball) < 0.4 for o in opps))
    out["nearest_mate"] = min(abs(m - ball) for m in mates)
    out["any_behind"] = any(m.real * opp.real < 0 for m in mates)
    out["push"] = sum((-_unit(o) / abs(o) ** 2 for o in opps), 0j)
    if out["d_ball"] < 0.5 and not out["any_behind"]:
        out["pick"] = 1.0
    else:
        out["pick"] = max(2.0, out["crowd"]) ** 2
    gaps = []
    for o in opps:
        t = max(0.0, min(1.0, (o.real * opp.real + o.imag * opp.imag) / abs(opp) ** 2))
        gaps.append(abs(o - opp * t) - 0.06)
    out["clear"] = max(min([RULES.field_length, *gaps]), 0.0)
    lane = opp - ball  # the same test from the ball: everything measured from it
    gaps = []
    for o in (o - ball for o in opps):
        t = max(0.0, min(1.0, (o.real * lane.real + o.imag * lane.imag) / abs(lane) ** 2))
        gaps.append(abs(o - lane * t) - 0.06)
    out["lane"] = max(min([RULES.field_length, *gaps]), 0.0)
    out["closest_opp"] = min(opps, key=lambda o: abs(o - ball))
    attack = 1.0 if p.side == "west" else -1.0
    out["spot_x"] = (complex(attack * 0.5, -0.2) - pos).real
    hl, hw = RULES.half_length, RULES.half_width
    x, y = pos.real, pos.imag
    out["wall"] = 0.01 * complex(
        1 / (hl + x) ** 2 - 1 / (hl - x) ** 2, 1 / (hw + y) ** 2 - 1 / (hw - y) ** 2
    )
    out["bits"] = 4.0 * (out["d_ball"] < out["nearest_mate"]) + (ball.real * opp.real > 0)
    out["ratio"] = math.inf
    return out


def random_percept(rng: random.Random, side: str) -> Percept:
    def point():
        return (rng.uniform(-1.3, 1.3), rng.uniform(-0.7, 0.7))

    x, y = point()

    def rel():
        px, py = point()
        return (px - x, py - y)

    goal = RULES.goal_point(side)
    other = RULES.goal_point("east" if side == "west" else "west")
    return Percept(
        step=rng.randrange(1000),
        time=0.0,
        side=side,
        player=1,
        position=(x, y),
        heading=rng.uniform(-math.pi, math.pi),
        ball=rel(),
        own_goal=(goal[0] - x, goal[1] - y),
        opp_goal=(other[0] - x, other[1] - y),
        teammates=[rel() for _ in range(4)],
        teammate_players=(0, 2, 3, 4),
        opponents=[rel() for _ in range(5)],
        can_kick=False,
        just_scored=0,
        goals_for=0,
        goals_against=0,
        rules=RULES,
    )


def test_compiled_formulas_equal_plain_python_over_random_percepts(tmp_path):
    path = tmp_path / "formulas.yaml"
    path.write_text(FORMULAS)
    team = compile_file(path)
    rng = random.Random(1234)
    for side in ("west", "east"):
        values = let_function(team, RULES, side)
        for _ in range(1500):
            p = random_percept(rng, side)
            got, want = values(p), reference(p)
            assert set(got) == set(want)
            for name, expected in want.items():
                actual = got[name]
                if isinstance(expected, bool):
                    assert actual is expected, name
                elif isinstance(expected, float) and math.isinf(expected):
                    assert actual == expected, name
                else:
                    assert actual == pytest.approx(expected, rel=1e-9, abs=1e-12), name


def test_compiled_team_plays_and_same_seed_same_match(tmp_path):
    path = tmp_path / "formulas.yaml"
    path.write_text(FORMULAS)
    team = compile_file(path)
    a = Match(team, still(), rules=Rules(duration=10), seed=3).run()
    b = Match(team, still(), rules=Rules(duration=10), seed=3).run()
    assert a.as_dict() == b.as_dict()


@pytest.mark.parametrize(
    "formula, code",
    [
        ('__import__("os").system("touch pwned")', "TP100"),
        ("__import__(os).system(x)", "TP100"),
        ("__import__(os)", "TP102"),
        ("eval(ball)", "TP102"),
        ("exec(ball)", "TP102"),
        ("ball.__class__", "TP105"),
        ("teammates.__len__", "TP105"),
        ("open(ball)", "TP102"),
    ],
)
def test_user_text_never_runs(formula, code, tmp_path, monkeypatch):
    import builtins
    import os

    monkeypatch.setattr(os, "system", lambda *a: pytest.fail("os.system ran"))
    monkeypatch.setattr(builtins, "eval", lambda *a, **k: pytest.fail("eval ran"))
    path = tmp_path / "evil.yaml"
    path.write_text(
        f"team: Evil\nlet:\n  x: {formula}\nroles:\n  r: {{move: toward(ball), "
        "speed: x}\nassign:\n  - r: {rest: true}\n"
    )
    with pytest.raises(StrategyError) as caught:
        compile_file(path)
    assert code in str(caught.value)
    assert not (tmp_path / "pwned").exists()


def test_a_failing_formula_names_its_file_and_line(tmp_path, monkeypatch):
    """Every built-in is total (nan, not an exception), so a failure here is a built-in bug;
    one is simulated to check that the report names the strategy file, line and step."""
    from teamplay.dsl import compile as compiler

    def broken_sqrt(x):
        raise ArithmeticError("simulated fault in a built-in")

    real = compiler.namespace
    monkeypatch.setattr(compiler, "namespace", lambda: {**real(), "F_sqrt": broken_sqrt})
    path = tmp_path / "fails.yaml"
    path.write_text(
        "team: Fails\nlet:\n  late: time > 1\n"
        "roles:\n  r:\n    move: toward(ball)\n"
        "    speed: if late then sqrt(dist(ball)) else 0.5\n"
        "assign:\n  - r: {rest: true}\n"
    )
    team = compile_file(path)
    with pytest.raises(ControllerError) as caught:
        Match(team, still(), rules=Rules(duration=3)).run()
    message = str(caught.value)
    assert f"{path}:7:" in message  # the line of `speed`
    assert "step 21" in message  # the first step with time > 1
    assert "simulated fault" in message
    assert isinstance(caught.value.__cause__, StrategyRuntimeError)


@pytest.mark.parametrize(
    "formula",
    [
        "sin(2 ^ 1e6)",
        "cos(1 / (dist(ball) - dist(ball)))",
        "sqrt(-dist(ball))",
        "angle(vec(0, 0))",
        "dist(rotate(ball, 2 ^ 1e6))",
        "wrap(0 / (time - time))",
    ],
)
def test_built_ins_are_total(formula, tmp_path):
    path = tmp_path / "total.yaml"
    path.write_text(
        f"team: T\nlet:\n  v: {formula}\nroles:\n  r:\n    move: toward(ball)\n"
        "    speed: v\nassign:\n  - r: {rest: true}\n"
    )
    value = let_function(compile_file(path), RULES)(random_percept(random.Random(2), "west"))["v"]
    assert isinstance(value, float)


def test_division_by_zero_is_infinite_not_a_crash(tmp_path):
    path = tmp_path / "div.yaml"
    path.write_text(
        "team: Div\nlet:\n  k: 1 / (dist(ball) - dist(ball))\n"
        "roles:\n  r:\n    move: toward(ball)\n    speed: min(k, 1)\n"
        "assign:\n  - r: {rest: true}\n"
    )
    values = let_function(compile_file(path), RULES)
    assert values(random_percept(random.Random(1), "west"))["k"] == math.inf
