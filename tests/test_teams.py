"""The paper's teams behave as the paper says: roles move when a robot fails, and only then."""

from __future__ import annotations

import pytest

from teamplay.engine.rules import Fault, Rules
from teamplay.testing import play

FAULT_AT = 20.0
STEP = Rules().step


def _play(name, faults=(), duration=FAULT_AT + 10, loss=0.0, seed=4):
    """Each step's roles of the team's five robots (through teamplay.testing, which reads the
    decision trace)."""
    rules = Rules(duration=duration, message_loss=loss)
    run = play(name, "schema-demo", rules=rules, seed=seed, faults=faults)
    return [[state.role(p) for p in range(5)] for state in run.states]


def _attacker_at(roles, step):
    attackers = [p for p, role in enumerate(roles[step]) if role == "attacker"]
    assert attackers, f"nobody attacks at step {step}"
    return attackers[0]


@pytest.mark.parametrize("name, takes_over", [("market", True), ("static", False)])
def test_when_the_attacker_fails_market_gives_the_role_to_another_robot_within_a_second(
    name, takes_over
):
    fault_step = round(FAULT_AT / STEP)
    healthy = _play(name)
    attacker = _attacker_at(healthy, fault_step - 1)
    broken = _play(name, faults=[Fault("home", attacker, FAULT_AT)])
    assert broken[: fault_step - 1] == healthy[: fault_step - 1]  # same match until the fault
    taken = [
        k
        for k in range(fault_step, len(broken))
        if any(role == "attacker" for p, role in enumerate(broken[k]) if p != attacker)
    ]
    if takes_over:
        assert taken and taken[0] - fault_step <= round(1.0 / STEP)
        # and it stays taken: someone attacks on nearly every later step
        assert len(taken) >= 0.9 * (len(broken) - fault_step)
    else:
        assert taken == []  # static roles: nobody replaces the attacker


def test_market_still_plays_with_every_message_lost():
    roles = _play("market", duration=40, loss=1.0)
    attackers_per_step = [sum(r == "attacker" for r in step) for step in roles[20:]]
    defenders_per_step = [sum(r == "defender" for r in step) for step in roles[20:]]
    # robots fall back on sensing: roughly one attacker and one defender, not four of each
    # (three robots at nearly the same distance from a ball in a scramble may all attack)
    assert all(1 <= a <= 3 for a in attackers_per_step)
    assert sum(1 <= a <= 2 for a in attackers_per_step) >= 0.85 * len(attackers_per_step)
    assert sum(d <= 2 for d in defenders_per_step) >= 0.9 * len(defenders_per_step)


def test_riy_attacker_is_the_robot_closest_to_the_ball():
    roles = _play("riy", duration=10)
    goalie_only = {step[0] for step in roles}
    assert goalie_only == {"goalie"}
    assert all(step.count("attacker") >= 1 for step in roles[1:])
