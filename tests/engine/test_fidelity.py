"""The engine against the original TeamBots 2.0e, scenario by scenario.

tests/fixtures/fidelity/physics.json holds trajectories recorded from the original program
(docs/fidelity.md says how): each scenario is played here from the same start with the same
commands, and compared with the tolerance stated beside it. Where this engine differs on
purpose (docs/engine.md), the difference is taken into account and named: SoccerBots ignores
the ball's radius against robots, so a pushed or kicked ball's centre sits 6 cm from the
robot's there and 8 cm here (CONTACT_GAP); its corners catch the ball's centre, ours its edge.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from teamplay.engine.referee import Referee
from teamplay.engine.rules import SIDES, Rules
from teamplay.engine.world import World

FIXTURE = json.loads(
    (Path(__file__).parents[1] / "fixtures" / "fidelity" / "physics.json").read_text()
)["scenarios"]
RULES = Rules(kick_noise=0.0, noise=0.0)
CONTACT_GAP = RULES.robot_radius + RULES.ball_radius - 0.06  # 2 cm


def original(name):
    return FIXTURE[name]["frames"]


def play(steps, robots=(), ball=(0.0, 0.0, 0.0, 0.0), control=None, watch=(1,), referee=False):
    """Our engine from a start like the original harness's: every robot parked on the south
    wall, the named ones placed (index: (x, y, heading)), the ball placed; `control(k, world,
    headings, speeds)` sets the commands and may kick. Frames as in the fixture."""
    world = World(RULES)
    world.place_formation("west")
    for i in range(world.count):
        world.place_robot(SIDES[i // 5], i % 5, -1.2 + 0.25 * i, -0.70, 0.0)
    for i, (x, y, h) in dict(robots).items():
        world.place_robot(SIDES[i // 5], i % 5, x, y, h)
    world.place_ball(*ball)
    judge = Referee(RULES) if referee else None
    if judge is not None:
        judge.start(world)
    frames = []

    def snapshot(k):
        frames.append(
            {
                "t": round(k * RULES.step, 6),
                "ball": [world.ball_x, world.ball_y, world.ball_vx, world.ball_vy],
                "robots": [[world.x[i], world.y[i], world.heading[i]] for i in watch],
                "events": [],
            }
        )

    snapshot(0)
    for k in range(steps):
        headings, speeds = list(world.heading), [0.0] * world.count
        if control is not None:
            control(k, world, headings, speeds)
        world.move_robots(headings, speeds)
        world.advance()
        events: list = []
        if judge is not None:
            judge.judge(world, k, k * RULES.step, events)
        snapshot(k + 1)
        frames[-1]["events"] = [e.kind for e in events]
    return frames


def kick(world, i):
    if world.can_kick(i):
        world.kick_ball(world.heading[i])


def heading_gap(a, b):
    return abs(math.remainder(a - b, 2 * math.pi))


def test_a_robot_accelerates_and_turns_as_in_the_original():
    """No acceleration limit, 18° of turn a step: the same poses to a micrometre."""

    def control(k, world, headings, speeds):
        headings[1], speeds[1] = (0.0 if k < 10 else math.pi * 0.75), 1.0

    ours = play(30, {1: (-0.5, 0.0, 0.0)}, (0.5, 0.3, 0.0, 0.0), control)
    for theirs, mine in zip(original("accelerate_and_turn"), ours, strict=True):
        (tx, ty, th), (mx, my, mh) = theirs["robots"][0], mine["robots"][0]
        assert math.hypot(tx - mx, ty - my) < 1e-6, theirs["t"]
        assert heading_gap(th, mh) < 1e-6, theirs["t"]


def _drive_east(k, world, headings, speeds):
    headings[1], speeds[1] = 0.0, 1.0


def test_a_robot_driving_into_the_ball_carries_it_at_its_own_speed():
    """Tolerance: 2 mm on the ball's place (less the contact gap), 6 mm/s on its speed (the
    original's ball alternates 0.300 and 0.295 m/s as it brakes between pushes)."""
    ours = play(40, {1: (-0.5, 0.0, 0.0)}, (-0.35 + CONTACT_GAP, 0.0, 0.0, 0.0), _drive_east)
    for theirs, mine in zip(original("push_straight"), ours, strict=True):
        assert abs(mine["ball"][0] - CONTACT_GAP - theirs["ball"][0]) < 0.002, theirs["t"]
        assert abs(mine["ball"][1] - theirs["ball"][1]) < 1e-9
        assert abs(mine["ball"][2] - theirs["ball"][2]) <= 0.006, theirs["t"]
    # the carried ball keeps touching the robot's front: in its kick spot, step after step
    gaps = [f["ball"][0] - f["robots"][0][0] for f in ours[10:]]
    assert max(gaps) - min(gaps) < 0.0011


def _first_push(frames):
    return next(k for k, f in enumerate(frames) if f["ball"][2] != 0.0 or f["ball"][3] != 0.0)


def test_a_ball_pushed_off_centre_leaves_along_the_line_of_centres():
    """The ball starts so that at the first overlap (step 7, the original's robot 4.5 cm behind
    the ball and 3.5 cm beside it) the line from the robot's centre to the ball's is at the
    same angle as in the original, its offsets scaled by 8/6. From then on, every step for
    2.5 s: the ball's direction within 0.08 rad and its speed within 0.02 m/s (ours touches the
    ball 2 cm further out, so the later pushes come at slightly different angles); where it
    ends up within 3 cm of the original's, relative to the first push."""
    scale = (RULES.robot_radius + RULES.ball_radius) / 0.06
    start = (-0.5 + 7 * 0.015 + 0.045 * scale, 0.035 * scale, 0.0, 0.0)
    ours = play(60, {1: (-0.5, 0.0, 0.0)}, start, _drive_east)
    theirs = original("push_at_an_angle")
    a, b = _first_push(theirs), _first_push(ours)
    assert a == b
    for k in range(a, len(theirs)):
        t, m = theirs[k]["ball"], ours[k]["ball"]
        assert heading_gap(math.atan2(t[3], t[2]), math.atan2(m[3], m[2])) < 0.08, k
        assert abs(math.hypot(t[2], t[3]) - math.hypot(m[2], m[3])) < 0.02, k
    moved_theirs = [theirs[-1]["ball"][j] - theirs[a]["ball"][j] for j in (0, 1)]
    moved_ours = [ours[-1]["ball"][j] - ours[a]["ball"][j] for j in (0, 1)]
    assert math.dist(moved_theirs, moved_ours) < 0.03


def test_a_kick_from_rest_rolls_as_in_the_original():
    """Half a metre per second along the heading, braking 0.1 m/s²: the same roll to 0.1 mm."""

    def control(k, world, headings, speeds):
        if k == 0:
            kick(world, 1)

    ours = play(60, {1: (-0.5, 0.0, 0.0)}, (-0.44 + CONTACT_GAP, 0.0, 0.0, 0.0), control)
    for theirs, mine in zip(original("kick_from_rest"), ours, strict=True):
        assert abs(mine["ball"][0] - CONTACT_GAP - theirs["ball"][0]) < 1e-4, theirs["t"]
        assert abs(mine["ball"][2] - theirs["ball"][2]) < 1e-6, theirs["t"]


def test_a_kick_from_a_moving_robot_rolls_as_in_the_original():
    """The robot carries the ball, kicks at step 20 and drives on behind it: ball within 2 mm
    and 6 mm/s of the original's, every step."""

    def control(k, world, headings, speeds):
        _drive_east(k, world, headings, speeds)
        if k == 20:
            kick(world, 1)

    ours = play(80, {1: (-0.8, 0.0, 0.0)}, (-0.5 + CONTACT_GAP, 0.0, 0.0, 0.0), control)
    for theirs, mine in zip(original("kick_while_moving"), ours, strict=True):
        assert abs(mine["ball"][0] - CONTACT_GAP - theirs["ball"][0]) < 0.002, theirs["t"]
        assert abs(mine["ball"][2] - theirs["ball"][2]) <= 0.006, theirs["t"]


def test_the_ball_rolls_to_a_stop_as_in_the_original():
    """Linear braking, moved then braked each step: the same positions to 0.1 mm."""
    ours = play(80, ball=(-0.6, 0.2, 0.4, 0.0))
    for theirs, mine in zip(original("roll_to_a_stop")[:81], ours, strict=True):
        assert math.dist(theirs["ball"][:2], mine["ball"][:2]) < 1e-4, theirs["t"]


def test_the_ball_bounces_off_a_wall_as_in_the_original():
    """Elastic, the normal component reversed. The original reverses a step that would reach
    the wall from where the ball is, so it turns up to one step's travel (here 2.2 cm) short
    of the wall, and ours at it: positions within 2.5 cm, the speed along the wall within
    1 mm/s every step, across it in size within 1 mm/s, its sign differing on one step at most."""
    ours = play(60, ball=(0.0, 0.4, 0.25, 0.433))
    signs = 0
    for theirs, mine in zip(original("wall_bounce"), ours, strict=True):
        (tx, ty, tvx, tvy), (mx, my, mvx, mvy) = theirs["ball"], mine["ball"]
        assert math.dist((tx, ty), (mx, my)) < 0.025, theirs["t"]
        assert abs(tvx - mvx) < 0.001 and abs(abs(tvy) - abs(mvy)) < 0.001, theirs["t"]
        signs += (tvy > 0) != (mvy > 0)
    assert signs <= 1


def _turn(frames):
    """The first step at which the ball's velocity changes by more than braking can."""
    for k in range(1, len(frames)):
        (_, _, ax, ay), (_, _, bx, by) = frames[k - 1]["ball"], frames[k]["ball"]
        if math.hypot(bx - ax, by - ay) > 0.01:
            return k
    raise AssertionError("no bounce")


def test_the_ball_bounces_off_a_corner_as_in_the_original():
    """Our corner circle stops the ball's edge, the original's its centre: the bounce comes up
    to 3 steps earlier here; its outgoing direction within 0.1 rad, its speed within 0.01 m/s."""
    theirs = original("corner_bounce")
    ours = play(60, ball=(0.9, 0.3, 0.35355, 0.35355))
    a, b = _turn(theirs), _turn(ours)
    assert 0 <= a - b <= 3
    t, m = theirs[a]["ball"], ours[b]["ball"]
    assert heading_gap(math.atan2(t[3], t[2]), math.atan2(m[3], m[2])) < 0.1
    assert abs(math.hypot(t[2], t[3]) - math.hypot(m[2], m[3])) < 0.01


def test_a_ball_squeezed_between_two_robots_squirts_out_as_in_the_original():
    """Two robots drive at each other with the ball between them: they stop 12 cm apart where
    the original's stop (to a micrometre), and the ball, shoved by both (a blocked robot still
    pushes), escapes south, away from the robot that is 5 mm north, at the original's speed
    within 0.03 m/s and its southward speed within 0.05 m/s, one second on. Whether it leaves
    east or west goes with whichever robot touched it last, a matter of millimetres: the
    original's shuffles it for five steps and it leaves east, ours after two, west."""

    def control(k, world, headings, speeds):
        headings[1], speeds[1] = 0.0, 1.0
        headings[6], speeds[6] = math.pi, 1.0

    robots = {1: (-0.3, 0.0, 0.0), 6: (0.0, 0.005, math.pi)}
    ours = play(40, robots, (-0.15, 0.0, 0.0, 0.0), control, watch=(1, 6))
    theirs = original("squeezed")
    for j in (0, 1):
        assert math.dist(theirs[-1]["robots"][j][:2], ours[-1]["robots"][j][:2]) < 1e-6
    t, m = theirs[20]["ball"], ours[20]["ball"]
    assert t[3] < 0 and m[3] < 0
    assert abs(math.hypot(t[2], t[3]) - math.hypot(m[2], m[3])) < 0.03
    assert abs(t[3] - m[3]) < 0.05


def test_a_ball_left_still_is_put_back_in_play_about_when_the_original_does_it():
    """The original re-spots a still ball at the centre once its running average of movement
    has decayed below 1 cm (2.2 s from a moving ball's average of 1 m); ours calls a free ball
    to the quarter's centre after 2 s (docs/engine.md): within a quarter of a second."""
    theirs = original("still_ball_reset")
    respotted = next(f["t"] for f in theirs if f["ball"][:2] == [0.0, 0.0])
    ours = play(60, ball=(0.5, -0.3, 0.0, 0.0), referee=True)
    freed = next(f for f in ours if "free_ball" in f["events"])
    assert abs(freed["t"] - respotted) <= 0.25
    assert freed["ball"][:2] == pytest.approx([0.685, -0.381], abs=0.001)
