"""The batched world against the reference engine: the fidelity scenarios, step by step with the
same motor commands, the same noise, and a match the same alone or in a batch."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teamplay import compile_file
from teamplay.engine.batched import BatchedWorld
from teamplay.engine.batched_match import BatchedMatches
from teamplay.engine.batched_referee import BatchedReferee
from teamplay.engine.match import Match
from teamplay.engine.protocol import Command
from teamplay.engine.rules import SIDES, Fault, Rules
from teamplay.engine.world import World
from tests.engine import test_fidelity as fidelity
from tests.pyteams import still

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "strategies").glob("*.yaml"))


class _One:
    """Match 0 of a batched world as the fidelity scenarios' `control` sees a World."""

    def __init__(self, world: BatchedWorld):
        self.world = world
        self.count = world.count

    @property
    def heading(self):
        return [float(h) for h in self.world.heading[0]]

    def can_kick(self, i):
        return bool(self.world.can_kick()[0, i])

    def kick_ball(self, direction):
        self.world.kick_ball(np.array([direction]), np.array([True]))


def play_batched(
    steps, robots=(), ball=(0.0, 0.0, 0.0, 0.0), control=None, watch=(1,), referee=False
):
    """tests/engine/test_fidelity.play on the batched world: the same start, commands, frames."""
    rules = fidelity.RULES
    world = BatchedWorld(rules, 1)
    world.place_formation("west")
    for i in range(world.count):
        world.place_robot(0, SIDES[i // 5], i % 5, -1.2 + 0.25 * i, -0.70, 0.0)
    for i, (x, y, h) in dict(robots).items():
        world.place_robot(0, SIDES[i // 5], i % 5, x, y, h)
    world.place_ball(*ball)
    judge = BatchedReferee(rules, world) if referee else None
    if judge is not None:
        judge.start(world)
    frames = []

    def snapshot(k):
        frames.append(
            {
                "t": round(k * rules.step, 6),
                "ball": [
                    float(v[0]) for v in (world.ball_x, world.ball_y, world.ball_vx, world.ball_vy)
                ],
                "robots": [
                    [float(world.x[0, i]), float(world.y[0, i]), float(world.heading[0, i])]
                    for i in watch
                ],
                "events": [],
            }
        )

    snapshot(0)
    one = _One(world)
    for k in range(steps):
        headings, speeds = one.heading, [0.0] * world.count
        if control is not None:
            control(k, one, headings, speeds)
        world.move_robots(np.array([headings]), np.array([speeds]))
        world.advance()
        kinds = []
        if judge is not None:
            judged = judge.judge(world, np.array([k]))
            kinds = ["free_ball"] if bool(judged.free_ball[0]) else []
        snapshot(k + 1)
        frames[-1]["events"] = kinds
    return frames


FIDELITY = [getattr(fidelity, name) for name in dir(fidelity) if name.startswith("test_")]


@pytest.mark.parametrize("scenario", FIDELITY, ids=[f.__name__[5:] for f in FIDELITY])
def test_the_batched_world_plays_the_fidelity_scenarios_within_their_tolerances(
    scenario, monkeypatch
):
    monkeypatch.setattr(fidelity, "play", play_batched)
    scenario()


class _Recording:
    """A team whose controllers are another team's, every command they give kept."""

    def __init__(self, team, log):
        self.name, self.team, self.log = team.name, team, log

    def controllers(self, side, rules, rng):
        made = list(self.team.controllers(side, rules, rng))
        return [_RecordingController(c, self.log) for c in made]


class _RecordingController:
    def __init__(self, inner, log):
        self.inner, self.log = inner, log

    def step(self, percept, inbox):
        command = self.inner.step(percept, inbox)
        self.log.append((percept, command))
        return command


def _reference(home, away, rules, seed, steps):
    """A reference match of `steps` steps: each step's commands, ten robots' worth, the
    world after it, its events and the percepts its robots had."""
    log: list = []
    match = Match(_Recording(home, log), _Recording(away, log), rules=rules, seed=seed)
    match.start()
    played = []
    for _ in range(steps):
        log.clear()
        events = match.step()
        w = match.world
        state = (list(w.x), list(w.y), list(w.heading), w.ball_x, w.ball_y)
        played.append(([c for _, c in log], [p for p, _ in log], state, events))
    return played


def _commands(played, k):
    return (
        [[float(c[0]) for c in match[k][0]] for match in played],
        [[float(c[1]) for c in match[k][0]] for match in played],
        [[bool(c[2]) for c in match[k][0]] for match in played],
    )


def _gap(state, world, b):
    x, y, h, bx, by = state
    return max(
        float(np.max(np.abs(np.array(x) - world.x[b]))),
        float(np.max(np.abs(np.array(y) - world.y[b]))),
        abs(bx - float(world.ball_x[b])),
        abs(by - float(world.ball_y[b])),
    )


STEPS = 300


@pytest.fixture(scope="module")
def shipped_pairings():
    """Every shipped team at home against the next one, noise off, STEPS steps each."""
    rules = Rules(noise=0.0, kick_noise=0.0)
    teams = [compile_file(path) for path in SHIPPED]
    pairings = [(teams[i], teams[(i + 1) % len(teams)]) for i in range(len(teams))]
    played = [_reference(h, a, rules, seed, STEPS) for seed, (h, a) in enumerate(pairings, 1)]
    return rules, pairings, played


def test_with_noise_off_every_shipped_team_moves_the_same_step_by_step(shipped_pairings):
    """The commands the reference's robots gave, fed to one batch of all the pairings: every
    robot and ball within 1e-6 m of the reference's after every step, the same events."""
    rules, pairings, played = shipped_pairings
    assert len(pairings) >= 10
    seeds = list(range(1, len(pairings) + 1))
    batch = BatchedMatches(rules, seeds)
    batch.start()
    worst = 0.0
    events = 0
    for k in range(STEPS):
        happened = batch.step(*(np.array(a) for a in _commands(played, k)))
        for b, match in enumerate(played):
            worst = max(worst, _gap(match[k][2], batch.world, b))
            theirs = [e.as_dict() for e in match[k][3]]
            assert [e.as_dict() for e in batch.events(b, happened, k)] == theirs, (b, k)
            events += len(theirs)
    assert worst < 1e-6
    assert events > 50  # kicks, passes, goals: the robots did play


def test_percepts_carry_the_reference_noise():
    """With noise on, each robot senses what the reference's robot sensed, to the bit."""
    rules = Rules(noise=0.03)
    home, away = compile_file(SHIPPED[0]), compile_file(SHIPPED[1])
    played = _reference(home, away, rules, 5, 70)  # past one block of 64 steps of noise
    batch = BatchedMatches(rules, [5])
    batch.start()
    for k in range(70):
        seen = batch.sense()
        for i, percept in enumerate(played[k][1]):
            ball = complex(float(seen.to_x[0, i, -1]), float(seen.to_y[0, i, -1]))
            assert ball == percept.ball_z, (k, i)
            assert bool(seen.can_kick[0, i]) == percept.can_kick
        batch.step(*(np.array(a) for a in _commands([played], k)))


def _chase(world, b, rng):
    """Motor commands for every robot of match b: toward the ball, noisily; kick when asked."""
    heading = []
    for i in range(world.count):
        dx = float(world.ball_x[b] - world.x[b, i])
        dy = float(world.ball_y[b] - world.y[b, i])
        heading.append(math.atan2(dy, dx) + rng.normal(0.0, 0.3))
    speed = np.minimum(1.0, np.abs(rng.normal(0.9, 0.3, world.count)))
    return heading, list(speed), list(rng.random(world.count) < 0.5)


def _play_batch(rules, seeds, faults, steps, chase_seeds):
    batch = BatchedMatches(rules, seeds, faults)
    batch.start()
    rngs = [np.random.default_rng(s) for s in chase_seeds]
    for _ in range(steps):
        commands = [_chase(batch.world, b, rng) for b, rng in enumerate(rngs)]
        batch.step(*(np.array([c[j] for c in commands]) for j in range(3)))
    w = batch.world
    return [
        np.stack([w.x[b], w.y[b], w.heading[b]]).tobytes()
        + np.array([w.ball_x[b], w.ball_y[b], w.ball_vx[b], w.ball_vy[b]]).tobytes()
        + np.asarray(batch.referee.score[b]).tobytes()
        for b in range(len(seeds))
    ]


def test_a_match_alone_and_in_a_batch_of_seven_give_the_same_arrays():
    """Noise, kick noise, faults on: match (seed 4) is the same bits alone and as the fifth of
    seven, whatever the others do."""
    rules = Rules(duration=30, push_turn=0.05)
    fault = [Fault("home", 2, 3.0), Fault("away", 1, 1.0, "mute")]
    alone = _play_batch(rules, [4], [fault], 400, [40])
    seeds = [9, 1, 7, 3, 4, 0, 12]
    faults = [[], [], [Fault("away", 0, 2.0)], [], fault, [], []]
    together = _play_batch(rules, seeds, faults, 400, [90, 10, 70, 30, 40, 0, 120])
    assert together[4] == alone[0]
    assert len(set(together)) == 7  # and the others did play their own matches


def test_faults_stop_a_robot_and_are_events_once():
    rules = Rules(duration=10, noise=0.0)
    batch = BatchedMatches(
        rules, [1, 2], [[Fault("home", 1, 0.5)], [Fault("away", 3, 0.0, "mute")]]
    )
    batch.start()
    rng = np.random.default_rng(3)
    stops = mutes = 0
    for k in range(60):
        commands = [_chase(batch.world, b, rng) for b in range(2)]
        happened = batch.step(*(np.array([c[j] for c in commands]) for j in range(3)))
        stops += int(np.sum(happened.stopped))
        mutes += int(np.sum(happened.muted))
        if k == 10:
            stood = (float(batch.world.x[0, 1]), float(batch.world.y[0, 1]))
    assert (stops, mutes) == (1, 1)
    assert (float(batch.world.x[0, 1]), float(batch.world.y[0, 1])) == stood
    assert not bool(batch.sense().awake[0, 1]) and bool(batch.sense().awake[1, 1])


def test_a_reference_match_and_its_batched_twin_agree_for_hundreds_of_steps_with_noise_on():
    """Still teams driven from outside by the same motor commands, every noise on (kick noise
    and the push turn drawn from each engine's own streams): positions within 1e-6 m."""
    rules = Rules(push_turn=0.1, kick_noise=0.05)
    match = Match(still(), still(), rules=rules, seed=11)
    match.start()
    batch = BatchedMatches(rules, [11])
    batch.start()
    rng = np.random.default_rng(5)
    worst = 0.0
    kinds = set()
    for k in range(400):
        heading, speed, kick = _chase(batch.world, 0, rng)
        theirs = match.step({i: Command(heading[i], speed[i], kick[i], None) for i in range(10)})
        happened = batch.step(np.array([heading]), np.array([speed]), np.array([kick]))
        mine = batch.events(0, happened, k)
        assert [e.as_dict() for e in mine] == [e.as_dict() for e in theirs], k
        kinds |= {e.kind for e in theirs}
        w = match.world
        worst = max(worst, _gap((w.x, w.y, w.heading, w.ball_x, w.ball_y), batch.world, 0))
    assert worst < 1e-6
    assert {"kick", "pass"} <= kinds


_SPOT = st.tuples(st.floats(-1.45, 1.45), st.floats(-0.8, 0.8), st.floats(-math.pi, math.pi))


@settings(max_examples=150, deadline=None)
@given(
    spots=st.lists(_SPOT, min_size=10, max_size=10),
    crowd=st.booleans(),
    headings=st.lists(st.floats(-4.0, 4.0), min_size=10, max_size=10),
    speeds=st.lists(st.sampled_from([0.0, 1.0]) | st.floats(0.0, 1.0), min_size=10, max_size=10),
    steps=st.integers(1, 4),
)
def test_the_batched_kinematics_move_robots_as_world_does(spots, crowd, headings, speeds, steps):
    """From any spots (walls, corners, robots on top of each other) and commands, the same
    poses and speeds as World, robot by robot, in every match of a batch of three."""
    rules = Rules()
    world, batch = World(rules), BatchedWorld(rules, 3)
    world.place_formation("west")
    batch.place_formation("west")
    for i, (x, y, h) in enumerate(spots):
        if crowd:  # everyone within a few radii of the centre: many blocked moves
            x, y = x * 0.1, y * 0.1
        world.place_robot(SIDES[i // 5], i % 5, x, y, h)
        for b in range(3):
            batch.place_robot(b, SIDES[i // 5], i % 5, x, y, h)
    for _ in range(steps):
        world.move_robots(headings, speeds)
        batch.move_robots(np.array([headings] * 3), np.array([speeds] * 3))
    for b in range(3):
        for ours, theirs in (
            (batch.x[b], world.x),
            (batch.y[b], world.y),
            (batch.heading[b], world.heading),
            (batch.speed[b], world.speed),
        ):
            assert np.max(np.abs(ours - np.array(theirs))) <= 1e-12


def test_a_free_ball_clears_its_spot_and_the_shot_clock_fires_as_in_the_reference():
    """A still ball with robots crowding its quarter's centre: the free ball, the robots it
    moves out and where to, then the shot clock, step for step as the reference."""
    rules = Rules(shot_clock=5.0, noise=0.0)
    crowd = [(0.70, 0.40), (0.60, 0.35), (0.80, 0.30), (0.685, 0.381), (0.75, 0.5)]

    def reference_setup(world):
        for player, (x, y) in enumerate(crowd):
            world.place_robot("east", player, x, y, 1.0)
        world.place_ball(0.3, 0.2)

    def batched_setup(world):
        for b in range(world.batch):
            for player, (x, y) in enumerate(crowd):
                world.place_robot(b, "east", player, x, y, 1.0)
        world.place_ball(0.3, 0.2)

    match = Match(still(), still(), rules=rules, seed=2, scenario=reference_setup)
    match.start()
    batch = BatchedMatches(rules, [2, 2])
    batch.start(batched_setup)
    kinds = []
    for k in range(110):
        heading = [float(h) for h in batch.world.heading[0]]
        theirs = match.step({i: Command(heading[i], 0.0, False, None) for i in range(10)})
        happened = batch.step(np.array([heading] * 2), np.zeros((2, 10)), np.zeros((2, 10)) > 0)
        for b in range(2):
            assert [e.as_dict() for e in batch.events(b, happened, k)] == [
                e.as_dict() for e in theirs
            ], k
        kinds += [e.kind for e in theirs]
        assert (
            _gap(
                (match.world.x, match.world.y, None, match.world.ball_x, match.world.ball_y),
                batch.world,
                1,
            )
            == 0.0
        )
    assert kinds == ["free_ball", "shot_clock"]
    cleared = [e for e in match.events if e.kind == "free_ball"][0].data["cleared"]
    assert len(cleared) >= 3


def test_a_ball_placed_deep_inside_a_robot_is_pushed_out_as_chipmunk_pushes_it():
    """Past pymunk's slop (0.1 m of overlap: only a big ball can get there) chipmunk's bias
    velocity pushes the ball out over the next steps; the batched roll does the same."""
    rules = Rules(ball_radius=0.15, robot_radius=0.1)
    world, batch = World(rules), BatchedWorld(rules, 2)
    world.place_formation("west")
    batch.place_formation("west")
    x, y = world.x[3], world.y[3]
    world.place_ball(x + 0.1, y + 0.02, 0.1, 0.0)
    batch.place_ball(x + 0.1, y + 0.02, 0.1, 0.0)
    biased = worst = 0.0
    for _ in range(40):
        world.move_robots(list(world.heading), [0.0] * 10)
        world.advance()
        batch.move_robots(batch.heading, np.zeros((2, 10)))
        batch.advance()
        biased = max(biased, float(np.max(np.abs(batch._bias_x))))
        worst = max(worst, abs(world.ball_x - batch.ball_x[0]), abs(world.ball_y - batch.ball_y[0]))
    assert biased > 0.0  # the bias was at work
    assert worst < 1e-6
    assert world.ball_x - x > 0.15  # and the ball was pushed out, from 0.1 m off its centre


def test_the_batched_matches_run_on_the_strict_array_api_as_on_numpy():
    """Written against the array API standard: on array-api-strict (the standard and nothing
    more) a batch plays as on numpy, to the bit."""
    import array_api_strict as strict

    rules = Rules(duration=10)
    ends = []
    for xp in (None, strict):
        batch = BatchedMatches(rules, [3, 5], xp=xp)
        batch.start()
        for _ in range(150):
            seen = batch.sense()
            aim = batch.xp.atan2(seen.to_y[:, :, -1], seen.to_x[:, :, -1])
            batch.step(aim, batch.xp.ones((2, 10), dtype=batch.xp.float64), seen.can_kick)
        w = batch.world
        ends.append([np.asarray(a) for a in (w.x, w.y, w.heading, w.ball_x, w.ball_y)])
    for ours, theirs in zip(*ends):
        assert np.array_equal(ours, theirs)
