"""Robots, ball and walls behave by the SoccerBots rules."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teamplay.engine import world as world_module
from teamplay.engine.match import Match
from teamplay.engine.native import strict
from teamplay.engine.protocol import Command
from teamplay.engine.rules import SIDES, Rules
from teamplay.engine.world import World, wrap_angle
from tests.pyteams import FrameLog, chasers, scripted, still

RULES = Rules()


@pytest.fixture(scope="module")
def busy_match():
    """A minute of two chasing teams: crowds, pushes, kicks, wall contact and goals."""
    log = FrameLog()
    result = Match(chasers("a"), chasers("b"), rules=Rules(duration=60), seed=8, recorder=log).run()
    assert result.count("kick") > 10 and result.count("goal") >= 1
    return log


def _reset_steps(log):
    """Steps at which the referee moves robots: a goal's formation, a free ball's clearing."""
    return {
        f["step"]
        for f in log.frames
        if any(e.kind == "kickoff" or "cleared" in e.data for e in f["events"])
    }


def test_robots_never_exceed_top_speed_or_turn_rate(busy_match):
    frames = busy_match.frames
    resets = _reset_steps(busy_match)
    dt = RULES.step
    fastest = turn = 0.0
    for before, after in zip(frames, frames[1:]):
        if after["step"] in resets:
            continue  # the referee moved them
        for i in range(10):
            moved = math.hypot(after["x"][i] - before["x"][i], after["y"][i] - before["y"][i])
            fastest = max(fastest, moved / dt)
            turn = max(turn, abs(wrap_angle(after["heading"][i] - before["heading"][i])) / dt)
    assert 0.29 < fastest <= RULES.robot_speed + 1e-9
    assert 6.0 < turn <= RULES.robot_turn_rate + 1e-9


def test_no_robot_leaves_the_field_or_overlaps_another(busy_match):
    x_limit = RULES.half_length - RULES.robot_radius
    y_limit = RULES.half_width - RULES.robot_radius
    closest = math.inf
    for f in busy_match.frames:
        for i in range(10):
            assert abs(f["x"][i]) <= x_limit + 1e-12
            assert abs(f["y"][i]) <= y_limit + 1e-12
            for j in range(i):
                closest = min(closest, math.hypot(f["x"][i] - f["x"][j], f["y"][i] - f["y"][j]))
    assert 2 * RULES.robot_radius - 1e-9 <= closest < 0.2  # they do crowd, never overlap


def test_ball_never_leaves_the_field_except_into_a_goal(busy_match):
    for f in busy_match.frames:
        bx, by = f["ball"]
        assert abs(by) <= RULES.half_width - RULES.ball_radius + 1e-9
        if abs(bx) > RULES.half_length:
            assert abs(by) < RULES.goal_width / 2


def _empty_world():
    world = World(RULES)
    world.place_formation("west")
    for i in range(10):  # line every robot up against the south wall, out of the way
        side, player = ("west", "east")[i // 5], i % 5
        world.place_robot(side, player, -1.2 + 0.25 * i, -0.7)
    return world


def test_kicked_ball_rolls_about_one_and_a_quarter_metres():
    world = _empty_world()
    world.place_ball(-0.8, 0.2)
    world.kick_ball(0.0)
    start = world.ball_x
    for _ in range(400):
        world.move_robots([0.0] * 10, [0.0] * 10)
        world.advance()
        if world.ball_vx == 0.0 and world.ball_vy == 0.0:
            break
    rolled = world.ball_x - start
    # v^2 / (2 a) = 0.5^2 / 0.2 = 1.25 m, less half a step of braking
    assert rolled == pytest.approx(1.25, abs=0.02)
    assert world.ball_y == pytest.approx(0.2, abs=1e-9)


def test_ball_bounces_elastically_off_the_side_wall():
    world = _empty_world()
    world.place_ball(0.0, 0.5, 0.0, 0.4)
    for _ in range(40):
        world.move_robots([0.0] * 10, [0.0] * 10)
        world.advance()
    assert world.ball_vy < 0  # came back
    assert math.hypot(world.ball_vx, world.ball_vy) == pytest.approx(0.4 - 40 * 0.005, abs=0.01)


def _kicker_team(kick_when):
    """Player 3 (15 cm behind the ball at kick-off) drives at the ball; kicks when told."""

    def script(player, p, inbox):
        if player != 3:
            return Command(p.heading, 0.0)
        return Command(math.atan2(p.ball[1], p.ball[0]), 1.0, kick_when(p))

    return scripted("kicker", script)


def test_kick_happens_only_from_the_kick_spot_and_gives_half_a_metre_per_second():
    log = FrameLog()
    rules = Rules(duration=3, noise=0.0, kick_noise=0.0)
    result = Match(_kicker_team(lambda p: True), still(), rules=rules, recorder=log).run()
    kicks = [e for e in result.events if e.kind == "kick"]
    # asked on every one of 61 steps, granted only while the ball sat in the spot
    assert 1 <= len(kicks) <= 3
    i = 3
    for kick in kicks:
        before = log.frames[kick.step - 1]
        spot_x = before["x"][i] + RULES.kick_spot_distance * math.cos(before["heading"][i])
        spot_y = before["y"][i] + RULES.kick_spot_distance * math.sin(before["heading"][i])
        bx, by = before["ball"]
        assert math.hypot(bx - spot_x, by - spot_y) <= RULES.kick_spot_radius
        speed = math.hypot(*log.frames[kick.step]["ball_v"])
        assert speed == pytest.approx(RULES.kick_speed - RULES.ball_braking * RULES.step, abs=1e-9)


def test_no_kick_from_afar():
    # noiseless: a carried ball sits in the kick spot, and noise would now and then sense it
    # farther than 10 cm
    result = Match(
        _kicker_team(lambda p: math.hypot(*p.ball) > 0.1),
        still(),
        rules=Rules(duration=3, noise=0.0),
    ).run()
    assert result.count("kick") == 0


class _BodyCheck:
    """A recorder that compares, after every step, each robot's pymunk body with the kinematics."""

    def __init__(self):
        self.steps = 0
        self.stopped = self.mismatches = 0

    def start(self, header, world):
        pass

    def frame(self, world, step, time, score, events, notes):
        self.steps += 1
        for i, body in enumerate(world.robot_bodies):
            if tuple(body.position) != (world.x[i], world.y[i]):
                self.mismatches += 1
            if world.speed[i] == 0.0:
                self.stopped += 1
                if tuple(body.velocity) != (0.0, 0.0):
                    self.mismatches += 1

    def finish(self, result):
        pass


def test_physics_bodies_stay_exactly_where_the_kinematics_put_them():
    """The engine skips the position update of still robots and gives no body a velocity; the
    bodies the ball bounces off must still match the robots bit for bit."""
    check = _BodyCheck()
    Match(chasers("a"), still("b"), rules=Rules(duration=30), seed=3, recorder=check).run()
    assert check.steps == Rules(duration=30).steps
    assert check.stopped > 1000  # the still team, and chasers blocked by one another
    assert check.mismatches == 0


_SPOT = st.tuples(st.floats(-1.45, 1.45), st.floats(-0.8, 0.8), st.floats(-math.pi, math.pi))


def test_the_native_kinematics_are_built():
    assert world_module._move_robots is not None, "teamplay was installed without its kinematics"


@settings(max_examples=300, deadline=None)
@given(
    spots=st.lists(_SPOT, min_size=10, max_size=10),
    crowd=st.booleans(),
    headings=st.lists(st.floats(-4.0, 4.0), min_size=10, max_size=10),
    speeds=st.lists(st.sampled_from([0.0, 1.0]) | st.floats(0.0, 1.0), min_size=10, max_size=10),
    steps=st.integers(1, 4),
)
def test_native_kinematics_move_robots_as_world_does(spots, crowd, headings, speeds, steps):
    """The native kernel and World's own code: the same poses, speeds and body velocities, bit
    for bit, from any spots (walls, corners, robots on top of each other) and commands; strict,
    so a kernel that declined its inputs would fail here rather than quietly agree."""
    worlds = []
    for native in (True, False):
        world = World(RULES)
        world.place_formation("west")
        for i, (x, y, h) in enumerate(spots):
            if crowd:  # everyone within a few radii of the centre: many blocked moves
                x, y = x * 0.1, y * 0.1
            world.place_robot(SIDES[i // 5], i % 5, x, y, h)
        kernel = world_module._move_robots
        try:
            if not native:
                world_module._move_robots = None
            with strict():
                for _ in range(steps):
                    world.move_robots(headings, speeds)
        finally:
            world_module._move_robots = kernel
        bodies = [tuple(b.velocity) for b in world.robot_bodies]
        worlds.append((world.x, world.y, world.heading, world.speed, world._velocity, bodies))
    assert repr(worlds[0]) == repr(worlds[1])


def _driving_east():
    """Player 3 (15 cm behind the ball at kick-off) drives due east at full speed."""
    return scripted("east", lambda player, p, inbox: Command(0.0, 1.0 if player == 3 else 0.0))


def test_push_turn_walks_a_carried_ball_round_to_the_robots_left():
    def carry(push_turn):
        log = FrameLog()
        rules = Rules(duration=3, noise=0.0, kick_noise=0.0, push_turn=push_turn)
        Match(_driving_east(), still(), rules=rules, seed=3, recorder=log).run()
        return log.frames

    straight = carry(0.0)
    assert max(abs(f["ball"][1]) for f in straight) < 1e-9  # carried along y = 0
    assert straight[-1]["ball"][0] > 0.5
    turned = carry(0.1)
    # every push turns the ball counter-clockwise: it slides round the robot's front to its
    # left (north, driving east) and is left behind
    assert all(f["ball"][1] >= -1e-9 for f in turned)
    assert turned[-1]["ball"][1] > 0.03
    assert turned[-1]["ball"][0] < turned[-1]["x"][3]


def test_push_turn_turns_a_kick_counter_clockwise_by_at_most_its_bound():
    rules = Rules(duration=3, noise=0.0, kick_noise=0.0, push_turn=0.1)
    turns = []
    for seed in range(1, 9):
        log = FrameLog()
        result = Match(_kicker_team(lambda p: True), still(), rules=rules, seed=seed, recorder=log)
        for kick in [e for e in result.run().events if e.kind == "kick"]:
            heading = log.frames[kick.step - 1]["heading"][3]
            vx, vy = log.frames[kick.step]["ball_v"]
            turns.append(wrap_angle(math.atan2(vy, vx) - heading))
    assert turns and all(0.0 <= t < 0.1 for t in turns)
    assert len(set(turns)) == len(turns)  # drawn afresh for each kick
