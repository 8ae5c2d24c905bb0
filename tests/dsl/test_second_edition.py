"""The language's second edition: let-functions, filtered sets, `inf`, behaviours with
arguments, roles as values, memory, the matching step, editing what a file extends, and the
conventions that make a file play the same from either end."""

from __future__ import annotations

import hashlib
import math
import random
from pathlib import Path

import pytest

from teamplay.dsl.compiled import let_function
from teamplay.dsl.pipeline import check_file, compile_file
from teamplay.engine.match import Match
from teamplay.engine.rules import Rules
from tests.dsl.test_compiler import random_percept

RULES = Rules()
FIXTURES = Path(__file__).parents[1] / "fixtures"
TAIL = "roles:\n  r: {move: toward(ball)}\nassign:\n  - r: {rest: true}\n"


def _team(tmp_path, text, name="t.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def _codes(tmp_path, text, name="t.yaml"):
    return [d.code for d in check_file(_team(tmp_path, text, name)).diagnostics]


def _lets(tmp_path, lets: str, side="west", seed=3, count=200):
    """Each let's value over random percepts."""
    body = "".join(f"  {line.strip()}\n" for line in lets.strip().splitlines())
    team = compile_file(_team(tmp_path, f"team: T\nlet:\n{body}{TAIL}"))
    values = let_function(team, RULES)
    rng = random.Random(seed)
    return [(p, values(p)) for p in (random_percept(rng, side) for _ in range(count))]


def _fingerprint(home, away, seed=2, duration=120.0):
    digest = hashlib.sha256()

    class Prints:
        def start(self, header, world):
            pass

        def frame(self, world, step, time, score, events, notes):
            digest.update(repr((list(world.x), list(world.y), world.ball_x)).encode())

        def finish(self, result):
            pass

    rules = Rules(duration=duration)
    Match(compile_file(home), compile_file(away), rules=rules, seed=seed, recorder=Prints()).run()
    return digest.hexdigest()


# ------------------------------------------------------------------ let-functions


def test_a_let_function_is_its_formula_with_the_argument_in_place(tmp_path):
    for p, got in _lets(
        tmp_path,
        """
        ahead(v, by): v.x * attack > by
        ball_ahead: ahead(ball, 0.1)
        mates_ahead: count(teammates, ahead(it, 0))
        """,
    ):
        ball = complex(*p.ball)
        assert got["ball_ahead"] is (ball.real > 0.1)
        assert got["mates_ahead"] == sum(1.0 for m in p.teammates if m[0] > 0)


def test_the_second_edition_files_play_the_same_match_as_the_first(tmp_path):
    """wall-v2.yaml says wall.yaml with let-functions, filtered sets and a behaviour with an
    argument; wall-tie-v2.yaml extends it. Both are shorter and play bit for bit the same."""
    first, second = FIXTURES / "wall.yaml", FIXTURES / "wall-v2.yaml"
    assert len(second.read_text().splitlines()) < len(first.read_text().splitlines())
    for path in (second, FIXTURES / "wall-tie-v2.yaml"):
        assert check_file(path).diagnostics == []
    assert _fingerprint(first, "riy") == _fingerprint(second, "riy")
    assert _fingerprint(FIXTURES / "wall-tie.yaml", "riy") == _fingerprint(
        FIXTURES / "wall-tie-v2.yaml", "riy"
    )


@pytest.mark.parametrize(
    "lets, code",
    [
        ("f(a): a + 1\n  x: f(1, 2)", "TP103"),
        ("f(a): a + 1\n  x: f(a=1)", "TP104"),
        ("f(a): g(a)\n  g(b): f(b)\n  x: f(1)", "TP107"),
        ("f(a): a + it.x\n  x: f(1)", "TP115"),  # a function sees its parameters, not `it`
        ("f(a): dist(a)\n  x: f(1)", "TP105"),
        ("f(ball): 1\n  x: f(1)", "TP114"),  # a parameter may not hide a built-in
        ("f(a): 1\n  x: 2", "TP112"),  # never called
    ],
)
def test_let_function_mistakes_are_reported(tmp_path, lets, code):
    assert code in _codes(tmp_path, f"team: T\nlet:\n  {lets}\n{TAIL}")


# ------------------------------------------------------------------ filtered sets and inf


def test_where_filters_a_set_for_any_aggregate(tmp_path):
    for p, got in _lets(
        tmp_path,
        """
        near: count(opponents where dist(it) < 1)
        nearest_far: lowest_of(opponents where dist(it) > 0.5, dist(it - ball))
        none: min_of(opponents where dist(it) > 100, dist(it))
        empty: lowest_of(teammates where false, dist(it))
        small: min(inf, 3)
        """,
    ):
        opponents = [complex(*o) for o in p.opponents]
        ball = complex(*p.ball)
        far = [o for o in opponents if abs(o) > 0.5]
        assert got["near"] == sum(1.0 for o in opponents if abs(o) < 1)
        assert got["nearest_far"] == (min(far, key=lambda o: abs(o - ball)) if far else 0j)
        assert got["none"] == math.inf and got["empty"] == 0j and got["small"] == 3.0


@pytest.mark.parametrize(
    "formula",
    ["count(ball where true)", "count(opponents where dist(it))", "count(teammates where it)"],
)
def test_where_takes_a_set_and_a_condition(tmp_path, formula):
    assert "TP105" in _codes(tmp_path, f"team: T\nlet:\n  x: {formula}\n{TAIL}")


# ------------------------------------------------------------------ behaviours with arguments


HOLD = """team: T
behaviours:
  hold(zone, gap):
    select:
      - when: dist(ball) < gap
        move: toward(ball)
      - move: toward(zone)
roles:
  north: {use: "hold(spot(-0.5, 0.4), 0.3)"}
  south:
    table:
      state: 0
      actions: ["hold(spot(-0.5, -0.4), 0.2)"]
assign:
  - north: {player: 1}
  - south: {rest: true}
"""


def test_a_behaviour_takes_its_arguments_where_it_is_used(tmp_path):
    team = compile_file(_team(tmp_path, HOLD))
    branches = [b.path for b in team.compiled(RULES, trace=True).branches]
    assert "north > hold(spot(-0.5, 0.4), 0.3) > hold[1]" in branches
    assert any(b.startswith("south > hold(spot(-0.5, -0.4), 0.2)") for b in branches)
    # played: robot 1 holds the north zone, the others the south one
    match = Match(team, compile_file("go-to-ball"), rules=Rules(duration=15), seed=1)
    match.run()
    ys = match.world.y
    assert ys[1] > 0.1 and sum(y < -0.1 for y in ys[2:5]) >= 2


@pytest.mark.parametrize(
    "change, code",
    [
        ('{use: "hold(spot(-0.5, 0.4), 0.3)"}', None),
        ('{use: "hold(spot(-0.5, 0.4))"}', "TP103"),
        ("{use: hold}", "TP103"),
        ('{use: "hold(0.3, 0.3)"}', "TP105"),  # a number where the other use gives a vector
    ],
)
def test_behaviour_arguments_are_checked(tmp_path, change, code):
    text = HOLD.replace('{use: "hold(spot(-0.5, 0.4), 0.3)"}', change)
    codes = _codes(tmp_path, text)
    assert (code in codes) if code else codes == []


# ------------------------------------------------------------------ roles as values


def test_roles_are_values_a_formula_can_compare(tmp_path):
    text = """team: T
let:
  was_chasing: role == chase
  mates_chasing: count(teammates, it.role == chase)
  held: role_time
  index: role_number(role)
broadcast: [held]
roles:
  chase: {move: toward(ball), speed: if was_chasing then 1 else 0.5}
  wait: {move: toward(own_goal), speed: mates_chasing + index}
assign:
  - chase: {closest: ball}
  - wait: {rest: true}
"""
    team = compile_file(_team(tmp_path, text))
    match = Match(team, compile_file("go-to-ball"), rules=Rules(duration=10), seed=2)
    for _ in range(100):
        match.step()
    # one chaser, which claims its role in its broadcast and has held it for a while
    chasers = [c for c in match.controllers[:5] if c.role == "chase"]
    assert len(chasers) == 1
    sent = chasers[0]._state.sent
    assert sent["@role"] == 0 and sent["held"] == pytest.approx(
        (99 - chasers[0]._state.since) * RULES.step
    )


@pytest.mark.parametrize(
    "formula",
    ["role == 1", "count(opponents, it.role == chase)", "role < chase", "role + 1"],
)
def test_roles_compare_only_with_roles_of_teammates(tmp_path, formula):
    text = f"team: T\nlet:\n  x: {formula}\nroles:\n  chase: {{move: toward(ball)}}\n"
    text += "  wait: {move: toward(own_goal)}\nassign:\n  - chase: {closest: ball}\n"
    text += "  - wait: {rest: true}\n"
    assert "TP105" in _codes(tmp_path, text)


# ------------------------------------------------------------------ memory


def test_memory_remembers_across_steps(tmp_path):
    text = """team: T
let:
  far: dist(ball) > 0.3
  last: prev(dist(ball))
  smooth: 0.5 * prev(smooth) + 0.5 * dist(ball)
  stuck_for: held_for(far)
  near_ago: since(not far)
roles:
  r: {move: toward(ball), speed: 0 * (last + smooth + stuck_for + near_ago)}
assign:
  - r: {rest: true}
"""
    team = compile_file(_team(tmp_path, text))
    values = let_function(team, RULES)
    rng = random.Random(4)
    before, smooth = None, 0.0
    started, last_near = None, None
    for step in range(60):
        p = random_percept(rng, "west")
        p.step = step
        got = values(p)
        d = math.hypot(*p.ball)
        assert got["last"] == (0.0 if before is None else before)  # 0 at the first step
        smooth = 0.5 * smooth + 0.5 * d
        assert got["smooth"] == pytest.approx(smooth)
        if d > 0.3:
            started = step if started is None else started
            assert got["stuck_for"] == pytest.approx((step - started) * RULES.step)
        else:
            started, last_near = None, step
            assert got["stuck_for"] == 0.0
        expected = math.inf if last_near is None else (step - last_near) * RULES.step
        assert got["near_ago"] == pytest.approx(expected)
        before = d


@pytest.mark.parametrize(
    "formula",
    ["count(opponents, prev(dist(it)) < 1)", "f(1)\n  f(a): prev(a)"],
)
def test_memory_of_a_formula_without_one_value_is_refused(tmp_path, formula):
    assert "TP122" in _codes(tmp_path, f"team: T\nlet:\n  x: {formula}\n{TAIL}")


def test_a_memory_formula_inside_an_aggregate_is_fine_when_it_reads_no_it(tmp_path):
    formula = "held_for(count(opponents, dist(it) < 0.3) > 1)"
    assert _codes(tmp_path, f"team: T\nlet:\n  x: {formula}\n{TAIL}") == ["TP112"]


# ------------------------------------------------------------------ the matching step

MARKING = """team: Marking
let:
  goal_side(r): r + 0.15 * unit(own_goal - r)
roles:
  keeper: {move: toward(own_goal)}
  marker: {move: toward(goal_side(marked))}
  chaser: {move: toward(ball)}
assign:
  - keeper: {player: 0}
  - marker:
      match: opponents where it.x * attack < 0.5
      at: goal_side(it)
      count: 2
      hysteresis: 0.05
  - chaser: {rest: true}
"""


def test_a_match_step_gives_each_marker_a_distinct_opponent(tmp_path):
    team = compile_file(_team(tmp_path, MARKING))
    match = Match(team, compile_file("go-to-ball"), rules=Rules(duration=20), seed=3)
    seen = 0
    for _ in range(300):
        match.step()
        markers = [c for c in match.controllers[:5] if c.role == "marker"]
        marked = [c._state.marked for c in markers]
        assert len(markers) <= 2
        assert len(set(marked)) == len(marked) and all(0 <= m < 5 for m in marked)
        seen += len(markers) == 2
    assert seen > 200


@pytest.mark.parametrize(
    "step, code",
    [
        ("{match: ball}", "TP105"),
        ("{match: teammates}", "TP105"),
        ("{match: opponents, at: 1}", "TP105"),
        ("{match: opponents, below: 1}", "TP002"),
        ("{match: opponents, hysteresis: -1}", "TP113"),
    ],
)
def test_match_steps_are_checked(tmp_path, step, code):
    start = MARKING.index("  - marker:")
    end = MARKING.index("  - chaser")
    text = MARKING[:start] + f"  - marker: {step}\n" + MARKING[end:]
    assert code in _codes(tmp_path, text)


# ------------------------------------------------------------------ editing what a file extends

BASE = """roles:
  goalie: {move: toward(own_goal)}
  chase: {move: toward(ball)}
  support: {move: "toward(spot(-0.3, 0))"}
assign:
  - goalie: {player: 0}
  - chase: {closest: ball}
  - support: {rest: true}
"""


def test_a_file_can_remove_and_replace_what_it_extends(tmp_path):
    _team(tmp_path, BASE, "base.yaml")
    text = (
        "team: T\nextends: base.yaml\nremove: [support]\n"
        "roles:\n  sweep: {move: toward(own_goal)}\n"
        "assign:\n  goalie: {lowest: cost}\n  chase: {closest: ball, hysteresis: 0.1}\n"
        "let:\n  cost: dist(own_goal)\nbroadcast: [cost]\n"
    )
    # `sweep` is new and never assigned; support is gone with its step
    checked = check_file(_team(tmp_path, text))
    assert [d.code for d in checked.diagnostics] == ["TP109"]
    s = checked.strategy
    assert list(s.roles) == ["goalie", "chase", "sweep"]
    assert [type(step).__name__ for step in s.assign] == ["LowestStep", "ClosestStep"]
    assert s.assign[1].hysteresis is not None


def test_a_role_the_extending_file_stops_assigning_is_reported_in_that_file(tmp_path):
    base = _team(tmp_path, BASE, "base.yaml")
    text = (
        "team: T\nextends: base.yaml\nassign:\n  - goalie: {player: 0}\n  - chase: {rest: true}\n"
    )
    path = _team(tmp_path, text)
    (found,) = check_file(path).diagnostics
    assert found.code == "TP109" and found.span.path == str(path)
    assert "support` (from base.yaml)" in found.message and "remove: [support]" in found.hint
    assert check_file(base).diagnostics == []  # the base itself is fine


@pytest.mark.parametrize(
    "text, code",
    [
        ("remove: [suport]", "TP121"),
        ("assign:\n  keeper: {player: 0}", "TP121"),
        ("remove: support", "TP002"),
    ],
)
def test_edits_of_a_base_name_what_it_has(tmp_path, text, code):
    _team(tmp_path, BASE, "base.yaml")
    assert code in _codes(tmp_path, f"team: T\nextends: base.yaml\n{text}\n")


# ------------------------------------------------------------------ smaller items


@pytest.mark.parametrize(
    "assign, code",
    [
        ("  - r: {rest: true}\n  - s: {closest: ball}\n", "TP119"),
        ("  - r: {players: [0, 1, 2, 3, 4]}\n  - s: {rest: true}\n", "TP119"),
        ("  - r: {closest: ball, hysteresis: -0.1}\n  - s: {rest: true}\n", "TP113"),
        ("  - optimal: {r: c, s: d, hysteresis: 0.3}\n", None),
    ],
)
def test_assign_steps_that_cannot_work_are_reported(tmp_path, assign, code):
    text = (
        "team: T\nlet:\n  c: dist(ball)\n  d: dist(own_goal)\nbroadcast: [c, d]\n"
        "roles:\n  r: {move: toward(ball)}\n  s: {move: toward(own_goal)}\nassign:\n" + assign
    )
    codes = _codes(tmp_path, text)
    assert (code in codes) if code else codes == []


def test_speeds_have_units(tmp_path):
    ok = "t_dist(ball) + dist(ball) / kick_speed + dist(ball) / top_speed"
    assert _codes(tmp_path, f"team: T\nlet:\n  x: {ok}\n{TAIL}") == ["TP112"]
    bad = "t_dist(ball) + kick_speed"
    assert "TP106" in _codes(tmp_path, f"team: T\nlet:\n  x: {bad}\n{TAIL}")


def test_one_convention_from_either_end(tmp_path):
    """spot, spot_of and cell all turn the field 180° for the team attacking west, and
    let_function takes the side from the percept."""
    team = compile_file(
        _team(
            tmp_path,
            "team: T\nlet:\n  s: spot(0.5, 0.3) + position\n  back: spot_of(ball)\n"
            "  c: cell(ball)\n" + TAIL,
        )
    )
    values = let_function(team, RULES)
    rng = random.Random(8)
    for _ in range(100):
        west, east = random_percept(rng, "west"), random_percept(rng, "east")
        w, e = values(west), values(east)
        assert w["s"] == pytest.approx(complex(0.5, 0.3))
        assert e["s"] == pytest.approx(complex(-0.5, -0.3))
        ball = complex(*east.position) + complex(*east.ball)
        assert e["back"] == pytest.approx(-ball)
        assert 0 <= w["c"] <= 11 and 0 <= e["c"] <= 11


def test_a_robot_passed_to_a_let_function_keeps_its_player_number(tmp_path):
    """`better(r)` reads r's broadcast inside an aggregate of its own: r is still the robot it
    was called with, not the inner loop's."""
    text = """team: T
let:
  c: dist(ball)
  better(r): count(teammates, it.c < r.c)
  rank_of_first: sum_of(teammates where it.player == 1, better(it))
  me_first: count(teammates, it.player + 0 * better(it) == 1)
broadcast: [c]
roles:
  r: {move: toward(ball), speed: 0 * (rank_of_first + me_first)}
  s: {move: toward(own_goal)}
assign:
  - r: {lowest: c}
  - s: {rest: true}
"""
    team = compile_file(_team(tmp_path, text))
    values = let_function(team, RULES)
    rng = random.Random(6)
    for _ in range(50):
        p = random_percept(rng, "west")
        costs = {q: rng.uniform(0, 3) for q in p.teammate_players}
        inbox = {q: {"c": costs[q]} for q in p.teammate_players}
        got = values(p, inbox)
        # (the inbox is heard at this step: the costs are known)
        first = costs.get(1)
        if first is not None:
            assert got["rank_of_first"] == sum(1.0 for q, c in costs.items() if c < first)
