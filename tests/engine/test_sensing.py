"""Percepts: noise of the right size, broadcasts one step late, message loss."""

from __future__ import annotations

import statistics

import pytest

from teamplay.engine.match import Match
from teamplay.engine.protocol import Command
from teamplay.engine.rules import Rules
from tests.pyteams import FrameLog, chasers, scripted, still


def test_measured_sensing_noise_matches_sigma():
    sigma = 0.04
    seen = []

    def script(player, p, inbox):
        seen.append(
            (p.step, p.side, player, p.position, p.ball, p.teammates, p.opponents, p.opp_goal)
        )
        return Command(p.heading, 0.0)

    log = FrameLog()
    rules = Rules(duration=10, noise=sigma)
    Match(scripted("w", script), still(), rules=rules, recorder=log, seed=11).run()
    errors, goal_errors = [], []
    for step, _side, player, (x, y), ball, mates, opps, opp_goal in seen:
        state = log.frames[step - 1] if step else None
        if state is None:
            continue
        bx, by = state["ball"]
        errors += [ball[0] - (bx - x), ball[1] - (by - y)]
        for j, (mx, my) in zip([q for q in range(5) if q != player], mates):
            errors += [mx - (state["x"][j] - x), my - (state["y"][j] - y)]
        for j, (ox, oy) in enumerate(opps):
            errors += [ox - (state["x"][5 + j] - x), oy - (state["y"][5 + j] - y)]
        goal_errors.append(opp_goal[0] - (rules.half_length - x))
    assert len(errors) > 5000
    assert statistics.fmean(errors) == pytest.approx(0.0, abs=0.003)
    assert statistics.pstdev(errors) == pytest.approx(sigma, rel=0.05)
    assert max(map(abs, goal_errors)) < 1e-12  # goals are known exactly: robots know their pose


def test_broadcasts_arrive_one_step_late_and_only_to_teammates():
    got = []

    def talker(player, p, inbox):
        if player == 1:
            got.append((p.step, dict(inbox)))
        return Command(p.heading, 0.0, False, {"step": p.step, "from": player})

    Match(scripted("w", talker), scripted("e", talker), rules=Rules(duration=1)).run()
    west_player_1 = got[0::2]
    assert west_player_1[0] == (0, {})
    step, inbox = west_player_1[5]
    assert sorted(inbox) == [0, 2, 3, 4]  # not its own
    assert all(m["step"] == step - 1 for m in inbox.values())


@pytest.mark.parametrize("loss", [0.0, 0.3, 1.0])
def test_message_loss_drops_that_share_of_messages(loss):
    received = []

    def talker(player, p, inbox):
        if p.step:
            received.append(len(inbox))
        return Command(p.heading, 0.0, False, {"x": 1.0})

    Match(scripted("w", talker), still(), rules=Rules(duration=30, message_loss=loss)).run()
    share = sum(received) / (4 * len(received))
    assert share == pytest.approx(1 - loss, abs=0.02)


def test_same_seed_same_percepts_different_seed_different():
    def record(store):
        def script(player, p, inbox):
            store.append(p.ball)
            return Command(p.heading, 0.0)

        return scripted("w", script)

    a, b, c = [], [], []
    for store, seed in ((a, 5), (b, 5), (c, 6)):
        Match(
            record(store), chasers(), rules=Rules(duration=5), seed=seed, recorder=FrameLog()
        ).run()
    assert a == b
    assert a != c


def test_a_muted_robot_is_not_heard_after_its_fault():
    from teamplay.engine.rules import Fault

    heard = []

    def talker(player, p, inbox):
        if player == 1:
            heard.append((p.step, sorted(inbox)))
        return Command(p.heading, 0.0, False, {"x": 1.0})

    result = Match(
        scripted("w", talker),
        still(),
        rules=Rules(duration=2),
        faults=[Fault("home", 2, 1.0, "mute")],
    ).run()
    assert [(e.player, e.time, e.data) for e in result.events if e.kind == "fault"] == [
        (2, 1.0, {"fault": "mute"})
    ]
    assert heard[10][1] == [0, 2, 3, 4]
    assert heard[30][1] == [0, 3, 4]


@pytest.mark.parametrize("bad", [None, (0.0,), (0.0, None), ("north", 1.0), (1j, 1.0)])
def test_a_controller_returning_garbage_is_a_controller_error(bad):
    from teamplay.util.errors import ControllerError

    def script(player, p, inbox):
        return bad if player == 2 else Command(p.heading, 0.0)

    with pytest.raises(ControllerError, match="w, player 2, step 0"):
        Match(scripted("w", script), still(), rules=Rules(duration=1)).run()
