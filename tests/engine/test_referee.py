"""Goals, kick-offs, free balls, faults."""

from __future__ import annotations

import math

import pytest

from teamplay.engine.match import Match
from teamplay.engine.protocol import Command
from teamplay.engine.rules import Fault, Rules
from tests.pyteams import FrameLog, chasers, scripted, still

QUIET = Rules(duration=4, noise=0.0, kick_noise=0.0)


def _roll(x, y, vx, vy):
    def scenario(world):
        world.place_ball(x, y, vx, vy)

    return scenario


@pytest.mark.parametrize("y", [0.0, 0.2, -0.2])
def test_ball_crossing_the_line_inside_the_mouth_scores(y):
    log = FrameLog()
    result = Match(
        still("w"), still("e"), rules=QUIET, recorder=log, scenario=_roll(1.25, y, 0.5, 0.0)
    ).run()
    goals = [e for e in result.events if e.kind == "goal"]
    assert [g.side for g in goals] == ["west"]
    assert (result.home_goals, result.away_goals) == (1, 0)
    assert goals[0].step < 10


@pytest.mark.parametrize("y", [0.3, -0.4, 0.6])
def test_ball_hitting_the_end_wall_outside_the_mouth_does_not_score(y):
    log = FrameLog()
    result = Match(
        still("w"), still("e"), rules=QUIET, recorder=log, scenario=_roll(1.2, y, 0.5, 0.0)
    ).run()
    assert result.count("goal") == 0
    assert max(f["ball"][0] for f in log.frames) <= QUIET.half_length - QUIET.ball_radius + 1e-9
    assert log.frames[20]["ball_v"][0] < 0  # bounced back


@pytest.mark.parametrize("scorer, kicker", [("west", "east"), ("east", "west")])
def test_after_a_goal_robots_stand_in_formation_and_the_scored_on_team_kicks_off(scorer, kicker):
    log = FrameLog()
    x, vx = (1.25, 0.5) if scorer == "west" else (-1.25, -0.5)
    result = Match(
        still("w"), still("e"), rules=QUIET, recorder=log, scenario=_roll(x, 0.0, vx, 0.0)
    ).run()
    goal = next(e for e in result.events if e.kind == "goal")
    kickoff = [e for e in result.events if e.kind == "kickoff"][-1]
    assert goal.side == scorer and kickoff.side == kicker and kickoff.step == goal.step
    after = log.frames[goal.step]
    for s, side in enumerate(("west", "east")):
        spots = QUIET.formation(side, kicking_off=(side == kicker))
        for player, (sx, sy) in enumerate(spots):
            i = s * 5 + player
            assert (after["x"][i], after["y"][i]) == (sx, sy)
            assert after["heading"][i] == (0.0 if side == "west" else math.pi)
    assert after["ball"] == (0.0, 0.0)


def test_just_scored_is_seen_by_both_teams_for_one_step():
    seen = {"w": [], "e": []}

    def watcher(tag):
        def script(player, p, inbox):
            if player == 0 and p.just_scored:
                seen[tag].append((p.step, p.just_scored, p.goals_for, p.goals_against))
            return Command(p.heading, 0.0)

        return scripted(tag, script)

    result = Match(
        watcher("w"), watcher("e"), rules=QUIET, scenario=_roll(1.25, 0.0, 0.5, 0.0)
    ).run()
    goal = next(e for e in result.events if e.kind == "goal")
    assert seen["w"] == [(goal.step + 1, 1, 1, 0)]
    assert seen["e"] == [(goal.step + 1, -1, 0, 1)]


@pytest.mark.parametrize(
    "x, y, quarter",
    [
        (-0.9, -0.45, (-0.685, -0.38125)),
        (0.9, 0.62, (0.685, 0.38125)),
        (-0.4, 0.3, (-0.685, 0.38125)),
    ],
)
def test_a_stopped_ball_is_freed_to_the_centre_of_its_quarter(x, y, quarter):
    rules = QUIET.replace(duration=5)
    result = Match(still("w"), still("e"), rules=rules, scenario=_roll(x, y, 0.0, 0.0)).run()
    free = [e for e in result.events if e.kind == "free_ball"]
    assert free, "the ball never moved but was not freed"
    assert free[0].time == pytest.approx(rules.free_ball_time, abs=rules.step)
    assert free[0].data["to"] == pytest.approx(list(quarter))


def test_with_free_ball_spot_centre_a_stopped_ball_goes_to_the_centre_spot_robots_unmoved():
    """SoccerBots' own rule (examples/teambots.rules.yaml): the centre spot, nobody cleared."""
    rules = QUIET.replace(duration=5, free_ball_spot="centre", free_ball_clearance=0.0)

    def scenario(world):
        _roll(-0.9, -0.45, 0.0, 0.0)(world)
        world.place_robot("east", 3, 0.15, 0.0, 0.0)  # within the default clearance: stays

    log = FrameLog()
    result = Match(still("w"), still("e"), rules=rules, scenario=scenario, recorder=log).run()
    free = [e for e in result.events if e.kind == "free_ball"]
    assert free and free[0].data["to"] == [0.0, 0.0] and "cleared" not in free[0].data
    assert log.frames[free[0].step]["x"][8] == pytest.approx(0.15)


def test_a_ball_pinned_against_the_wall_is_freed():
    """West player 2 drives north into the ball on the north wall and keeps pushing."""

    def pusher(player, p, inbox):
        if player != 2:
            return Command(p.heading, 0.0)
        return Command(math.pi / 2, 1.0)

    def scenario(world):
        world.place_robot("west", 2, -0.3, 0.55, math.pi / 2)
        world.place_ball(-0.3, 0.7425)

    log = FrameLog()
    rules = QUIET.replace(duration=6)
    result = Match(
        scripted("p", pusher), still(), rules=rules, recorder=log, scenario=scenario
    ).run()
    free = [e for e in result.events if e.kind == "free_ball"]
    assert free and free[0].data["to"] == pytest.approx([-0.685, 0.38125])
    assert free[0].time < 3.0


def test_a_stopped_robot_stays_stopped():
    log = FrameLog()
    fault_at = 5.0
    result = Match(
        chasers("a"),
        chasers("b"),
        rules=Rules(duration=20, noise=0.0),
        seed=3,
        faults=[Fault("home", 3, fault_at)],
        recorder=log,
    ).run()
    i = 3
    fault = [e for e in result.events if e.kind == "fault"]
    assert [(e.side, e.player, e.time) for e in fault] == [("west", 3, fault_at)]
    resets = {f["step"] for f in log.frames if any(e.kind == "kickoff" for e in f["events"])}
    start = round(fault_at / 0.05)
    moved_before = any(log.frames[k]["x"][i] != log.frames[k - 1]["x"][i] for k in range(1, start))
    assert moved_before
    for k in range(start, len(log.frames)):
        if k in resets:
            continue  # the referee carries every robot to the kick-off formation
        assert (log.frames[k]["x"][i], log.frames[k]["y"][i]) == (
            log.frames[k - 1]["x"][i],
            log.frames[k - 1]["y"][i],
        )


def test_a_free_ball_clears_robots_from_around_its_spot():
    """Robots jammed beside the quarter centre (where a free ball goes) are moved out to the
    clearance, so the next touch is a race to the ball, not the same jam again."""
    spot = (-0.685, -0.38125)

    def scenario(world):
        world.place_ball(-0.9, -0.45)
        world.place_robot("west", 1, spot[0] + 0.05, spot[1], 0.0)
        world.place_robot("east", 2, spot[0] - 0.1, spot[1] + 0.05, math.pi)
        world.place_robot("east", 3, spot[0], spot[1] - 0.13, math.pi)

    log = FrameLog()
    rules = QUIET.replace(duration=2.5)
    result = Match(still("w"), still("e"), rules=rules, recorder=log, scenario=scenario).run()
    free = next(e for e in result.events if e.kind == "free_ball")
    assert free.data["to"] == pytest.approx(list(spot))
    assert free.data["cleared"] == [["west", 1], ["east", 2], ["east", 3]]
    frame = next(f for f in log.frames if any(e.kind == "free_ball" for e in f["events"]))
    places = list(zip(frame["x"], frame["y"]))
    for place in places:
        assert math.dist(place, spot) >= rules.free_ball_clearance - 1e-9
    for i in range(10):  # and no two robots overlap after it
        for j in range(i):
            assert math.dist(places[i], places[j]) >= 2 * rules.robot_radius


def test_a_free_ball_waits_for_a_touch_and_the_shot_clock_runs_on():
    """Two still teams: the stopped ball goes to its quarter centre; untouched, it is not freed
    again (no run of free balls nobody plays); free balls no longer hold the shot clock back,
    so it fires at 60 s, and the ball left at the centre is freed 2 s later."""
    rules = QUIET.replace(duration=65)
    result = Match(still("w"), still("e"), rules=rules, scenario=_roll(-0.9, -0.45, 0, 0)).run()
    calls = [(e.kind, round(e.time, 1)) for e in result.events if e.kind != "kickoff"]
    assert calls == [("free_ball", 2.0), ("shot_clock", 60.0), ("free_ball", 62.0)]
    free = [e for e in result.events if e.kind == "free_ball"]
    assert free[0].data["to"] == pytest.approx([-0.685, -0.38125])


def test_the_free_ball_loop_of_the_issue_is_gone():
    """go-to-ball v market, seed 5: robots of both teams stood jammed beside the quarter centre
    and the ball went back there every 2 s (284 free balls and one goal in ten minutes)."""
    from teamplay.dsl.pipeline import compile_file

    home, away = compile_file("go-to-ball"), compile_file("market")
    result = Match(home, away, seed=5).run()
    free = [e for e in result.events if e.kind == "free_ball"]
    assert len(free) < 60 and result.count("goal") >= 5
