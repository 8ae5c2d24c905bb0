"""Every built-in is total on every float: at the edges a documented number, never an error that
stops a match. Each formula here is lint clean; each is played, natively and in pure Python."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import pytest

from teamplay.dsl.vocabulary import FUNCTIONS
from teamplay.dsl.vocabulary.numbers import length, modulo

INF, NAN = math.inf, math.nan

TEAM = """team: Edges
roles:
  chase:
    move: {move}
    speed: {speed}
    kick: can_kick
assign:
  - chase: {{rest: true}}
"""

# the formulas, and their kin: (move, speed)
EDGES = {
    "wrap of inf": ("toward(ball)", "wrap(1/0)"),
    "inf % 2": ("toward(ball)", "(1/0) % 2"),
    "2 % inf": ("toward(ball)", "2 % (1/0)"),
    "cell of a nan point": ("toward(ball)", "cell(vec(0/0, 0))"),
    "cell of an infinite point": ("toward(ball)", "cell(vec(1/0, -1/0))"),
    "clip(me, -1)": ("clip(me, -1)", "1"),
    "free_direction, clearance -10": ("free_direction(ball, opponents, clearance=-10)", "1"),
    "dist past the largest float": ("toward(ball)", "dist(vec(1e300 * 1.7e8, 1e300 * 1.7e8))"),
    "heading of a huge vector": ("vec(1e300 * 1.7e8 + ball.x, 1e300 * 1.7e8)", "1"),
    "unit of a huge vector": ("unit(vec(1e300 * 1.7e8, 1e300 * 1.7e8 + ball.y))", "1"),
    "behind a huge point": ("behind(vec(1e300 * 1.7e8, 1e300 * 1.7e8), ball, 1)", "1"),
    "closest to a huge point": ("closest(opponents, vec(1e300 * 1.7e8, 1e300 * 1.7e8))", "1"),
    "t_dist of a huge vector": ("toward(ball)", "t_dist(vec(1e300 * 1.7e8, 1e300 * 1.7e8))"),
    "swirl about a huge point": ("swirl(vec(1e300 * 1.7e8, 1e300 * 1.7e8), ball)", "1"),
}


@pytest.mark.parametrize("pure", [False, True], ids=["native", "pure"])
def test_edges_play_a_whole_match(tmp_path, pure):
    """One team per formula, each played for 2 s: exit 0, no runtime error."""
    env = {**os.environ, "TEAMPLAY_PURE_PYTHON": "1" if pure else ""}
    for name, (move, speed) in EDGES.items():
        path = tmp_path / "edges.yaml"
        path.write_text(TEAM.format(move=move, speed=speed))
        done = subprocess.run(
            [sys.executable, "-m", "teamplay.cli", "match", str(path), "go-to-ball"]
            + ["--duration", "2", "--quiet"],
            capture_output=True,
            text=True,
            env=env,
            check=False,
        )
        assert done.returncode == 0, (name, done.stderr)


def test_documented_results_at_the_edges():
    call = {name: fn.impl for name, fn in FUNCTIONS.items()}
    assert math.isnan(call["wrap"](INF)) and math.isnan(call["wrap"](NAN))
    assert math.isnan(modulo(INF, 2.0)) and math.isnan(modulo(NAN, 2.0))
    assert math.isnan(modulo(2.0, 0.0)) and modulo(2.0, INF) == 2.0 and modulo(-7.0, 3.0) == -1.0
    cell = call["cell"]
    assert math.isnan(cell(complex(NAN, 0.0), 1.0, 1.37, 0.7625))
    assert cell(complex(INF, INF), 1.0, 1.37, 0.7625) == 11.0  # their end, the left wing
    assert cell(complex(-INF, -INF), 1.0, 1.37, 0.7625) == 0.0
    assert cell(complex(INF, 0.0), -1.0, 1.37, 0.7625) == 4.0  # turned 180° for the west team
    clip = call["clip"]
    assert clip(0j, -1.0) == 0j and clip(3 + 4j, -1.0) == 0j and clip(3 + 4j, 1.0) == 0.6 + 0.8j
    assert clip(3 + 4j, NAN) == 3 + 4j and clip(3 + 4j, INF) == 3 + 4j
    free = call["free_direction"]
    assert free(1 + 0j, [0.1 + 0j], 0.3, -10.0, 0.06) == free(1 + 0j, [0.1 + 0j], 0.3, 0.0, 0.06)
    huge = complex(1.7e308, 1.7e308)
    assert length(huge) == INF and call["dist"](huge) == INF and length(-2.5) == 2.5
    assert call["unit"](huge) == 0j  # its length is inf


BASE = """let:
  near: dist(ball) < 0.3
roles:
  chase:
    move: toward(ball)
    kick: can_kick
  wait:
    move: toward(own_goal)
assign:
  - learn:
      actions: [chase, wait]
      every: 0.5
      state:
        d: {value: dist(ball), range: [0, 3.2], tiles: 4}
      reward: {goal_for: 1, goal_against: -1, shaping: "SHAPING"}
"""


@pytest.mark.parametrize("shaping", ["0 / 0", "1 / 0", "-1 / 0"])
def test_a_reward_that_is_not_a_number_names_its_formula_in_the_base_file(tmp_path, shaping):
    """The file is lint clean; training stops with one line naming the base file's `shaping`
    line, not numpy's `high <= 0`."""
    from teamplay.cli.main import main

    (tmp_path / "base.yaml").write_text(BASE.replace("SHAPING", shaping))
    team = tmp_path / "team.yaml"
    team.write_text("team: Ext\nextends: base.yaml\n")
    assert main(["lint", str(team)]) == 0
    out = tmp_path / "m.npz"
    done = subprocess.run(
        [sys.executable, "-m", "teamplay.cli", "train", str(team), "--against", "static"]
        + ["--matches", "1", "--duration", "5", "--out", str(out), "--quiet"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr
    assert f"{tmp_path / 'base.yaml'}:15: ValueError: the `shaping` reward is " in lines[0]
    assert "a reward must be a finite number" in lines[0]
