"""The auction on known answers: counts, thresholds, ties, hysteresis, silence, team profit."""

from __future__ import annotations

import math

import pytest

from teamplay.dsl.runtime.auction import PlanStep, _assign, _optimal
from teamplay.dsl.runtime.state import RobotState
from teamplay.dsl.vocabulary import FUNCTIONS

NOTHING = (None, math.inf, 0.0, None)


def _heard(keys: dict[int, float]) -> RobotState:
    """A robot that heard each teammate's key `k` this step (inf: heard nothing from it)."""
    state = RobotState(memory_steps=5)
    state.heard = {q: (0, {"k": k}) for q, k in keys.items() if k != math.inf}
    return state


def test_greedy_assignment_with_counts_thresholds_and_ties():
    """Player 0 is the goalie; then the two lowest keys below 3.0; then everyone else."""
    key_of = {0: 5.0, 1: 1.0, 2: 1.0, 3: 9.0, 4: 0.5}
    plan = (
        PlanStep("players", 0, (0,)),
        PlanStep("keys", 1, winners=2, heard="k"),
        PlanStep("rest", 2),
    )
    roles = {}
    for me in range(5):
        mates = tuple(q for q in range(5) if q != me)
        state = _heard({q: key_of[q] for q in mates})
        values = (*NOTHING, key_of[me], 3.0, 0.0, None, *NOTHING)
        roles[me] = _assign(me, mates, plan, values, None, state)
    # 4 (0.5) and 1 (1.0) win; 2 ties with 1 at 1.0 and loses to the lower number
    assert roles == {0: 0, 1: 1, 2: 2, 3: 2, 4: 1}


def test_hysteresis_keeps_the_last_winner_until_beaten_by_the_margin():
    memory: dict = {}
    plan = (PlanStep("keys", 0, heard="k"), PlanStep("rest", 1))

    def winner(my_key, mate_key, margin):
        values = (my_key, math.inf, margin, None, *NOTHING)
        return _assign(0, (1,), plan, values, memory, _heard({1: mate_key})) == 0

    assert winner(1.0, 2.0, 0.5)  # I win outright
    assert winner(1.3, 1.0, 0.5)  # a better rival, but not by more than the margin
    assert not winner(1.6, 1.0, 0.5)  # beaten by more than the margin: it changes hands
    assert not winner(1.3, 1.0, 0.5)  # and now the rival has the bonus


def test_unheard_teammates_cannot_win_and_total_silence_falls_back_on_sensing():
    inf = math.inf
    plan = (PlanStep("keys", 0, heard="k", fallback=True), PlanStep("rest", 1))

    def role(mine, heard, distances):
        # the fallback point is `distances[0]` from me and each teammate's distance from it
        point = complex(distances[0], 0.0)
        robots = [point - complex(d, 0.0) for d in distances[1:]]
        values = (mine, inf, 0.0, point, *NOTHING)
        return _assign(0, (1, 2), plan, values, None, _heard(heard), robots)

    # teammate 1 is silent (maybe failed); teammate 2 bids less than me: 2 wins
    assert role(3.0, {1: inf, 2: 2.0}, [0.1, 0.5, 0.9]) == 1
    assert role(3.0, {1: inf, 2: inf}, [0.1, 0.5, 0.9]) == 0  # fallback: I am closest
    assert role(3.0, {1: inf, 2: inf}, [0.9, 0.5, 0.1]) == 1


def test_closest_step_ranks_by_sensed_distance_to_the_point():
    plan = (PlanStep("keys", 0), PlanStep("rest", 1))
    point = complex(0.4, 0.0)
    robots = [complex(0.5, 0.0), complex(-1.0, 0.0)]  # mate 1 is 0.1 from the point, I 0.4
    assert _assign(0, (1, 2), plan, (point, math.inf, 0.0, None, *NOTHING), None, None, robots) == 1
    assert (
        _assign(0, (1, 2), plan, (point, math.inf, 0.5, None, *NOTHING), {0: (0,)}, None, robots)
        == 0
    )  # I won it last time: a 0.5 margin keeps it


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
    free = FUNCTIONS["free_direction"].call
    target = complex(1.0, 0.0)
    assert free(target, [], 0.3, 0.14, 0.06) == target
    blocked = free(target, [complex(0.2, 0.0)], 0.3, 0.14, 0.06)
    assert abs(blocked) == pytest.approx(1.0)
    assert abs(math.atan2(blocked.imag, blocked.real)) == pytest.approx(math.asin(0.14 / 0.2))
    behind = free(target, [complex(-0.2, 0.0)], 0.3, 0.14, 0.06)
    assert behind == target  # a robot behind me does not block
