"""The auction on known answers: counts, thresholds, ties, hysteresis, silence, team profit."""

from __future__ import annotations

import math

import pytest

from teamplay.dsl.runtime.auction import PlanStep, _assign, _claims, _optimal
from teamplay.dsl.runtime.auction import claims as native_claims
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


def test_hysteresis_favours_the_robot_that_claims_the_role():
    """`memory` holds the claimers of each step's role (`_claims`): the holder keeps the role
    until a rival is better by more than the margin."""
    plan = (PlanStep("keys", 0, heard="k"), PlanStep("rest", 1))

    def winner(my_key, mate_key, margin, holders):
        values = (my_key, math.inf, margin, None, *NOTHING)
        return _assign(0, (1,), plan, values, {0: holders}, _heard({1: mate_key})) == 0

    assert winner(1.0, 2.0, 0.5, ())  # I win outright
    assert winner(1.3, 1.0, 0.5, (0,))  # a better rival, but not by more than my margin
    assert not winner(1.6, 1.0, 0.5, (0,))  # beaten by more than the margin
    assert not winner(1.3, 1.0, 0.5, (1,))  # the rival claims it: the margin is its own


def test_two_claimers_are_resolved_the_same_way_by_every_robot():
    """Robots 2 and 4 both claim the role (each took the hysteresis off its own view): only the
    lower-numbered one keeps the margin, on every robot that heard both claims, so they agree
    on one holder at once."""
    plan = (PlanStep("keys", 0, heard="k"), PlanStep("rest", 1))
    keys = {2: 1.2, 4: 1.0, 1: 5.0}
    views = {}
    for me in (2, 4, 1):
        mates = tuple(q for q in keys if q != me)
        values = (keys[me], math.inf, 0.5, None, *NOTHING)
        state = _heard({q: keys[q] for q in mates})
        views[me] = [q for q in (me,) if _assign(me, mates, plan, values, {0: (2, 4)}, state) == 0]
    assert views == {2: [2], 4: [], 1: []}  # 2 keeps it (1.2 - 0.5 < 1.0): everyone agrees


def test_claims_are_what_the_team_broadcast_at_its_last_step():
    state = RobotState(memory_steps=5)
    state.step, state.current = 10, 1
    state.heard = {
        1: (10, {"@role": 1, "k": 2.0}),
        2: (9, {"@role": 2}),
        3: (2, {"@role": 1}),  # heard too long ago: forgotten
        4: (10, {"k": 1.0}),  # claims nothing
    }
    claims = _claims(state, 0, (1, 2, 3, 4), ((0, 1, "keys"), (2, 2, "keys")))
    assert claims == {0: (0, 1), 2: (2,)}
    assert native_claims(state, 0, (1, 2, 3, 4), ((0, 1, "keys"), (2, 2, "keys"))) == claims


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
    )  # I claim it: a 0.5 margin keeps it


def test_optimal_assignment_maximises_team_profit_not_greedy_choice():
    # the paper's Fig. 2 idea: robot 0 is cheapest for both roles, but giving it the role it is
    # much better at and the other role to robot 1 costs less in all
    costs = [
        [1.0, 1.2, 9.0],  # attacker: robots 0, 1, 2
        [2.0, 9.0, 2.5],
    ]  # defender
    chosen = _optimal((10, 20), costs, (0, 1, 2), {0, 1, 2})
    assert chosen == {1: 10, 0: 20}  # total 1.2 + 2.0 = 3.2 < greedy 1.0 + 2.5 = 3.5
    # robot 2 holds the defender's role: a margin of 0.6 keeps it (2.5 - 0.6 < 2.0)
    kept = _optimal((10, 20), costs, (0, 1, 2), {0, 1, 2}, held={(2, 20)}, margin=0.6)
    assert kept == {0: 10, 2: 20}  # 1.0 + 1.9 = 2.9 < 3.2


def test_a_match_step_pairs_each_winner_with_a_distinct_target():
    """Two markers for three opponents: the pairs of least total distance, each robot's row
    as broadcast (or sensed, for a teammate not heard)."""
    inf = math.inf
    plan = (PlanStep("match", 0, winners=2, heard="@m0"), PlanStep("rest", 1))
    rows = {
        0: (0.2, 1.0, 3.0, inf, inf),
        1: (0.3, 0.4, 0.5, inf, inf),
        2: (2.0, 2.0, 2.0, inf, inf),
    }
    marks = {}
    for me in range(3):
        mates = tuple(q for q in range(3) if q != me)
        state = RobotState(memory_steps=5)
        state.heard = {q: (0, {"@m0": rows[q]}) for q in mates}
        points = [None] * 5
        values = (rows[me], inf, 0.0, points, *NOTHING)
        role = _assign(me, mates, plan, values, None, state, [0j, 0j])
        marks[me] = (role, state.marked)
    # 0 takes target 0 (0.2), 1 takes target 1 (0.4): 0.6; 2 is left to the rest step
    assert marks == {0: (0, 0), 1: (0, 1), 2: (1, -1)}


def test_free_direction_steers_around_a_robot_in_the_way():
    """AIKHomoG's avoider: a robot near the path turns me to the nearer edge of what it
    blocks, its bearing moved `clearance` back toward me; one off the path, or behind me, does
    not; of two blocked arcs only the counter-clockwise one deflects."""
    free = FUNCTIONS["free_direction"].call
    target = complex(1.0, 0.0)
    assert free(target, [], 0.3, 0.14, 0.06) == target
    blocked = free(target, [complex(0.2, 0.01)], 0.3, 0.14, 0.06)
    assert abs(blocked) == pytest.approx(1.0)
    assert math.atan2(blocked.imag, blocked.real) == pytest.approx(math.atan2(0.01, 0.2 - 0.14))
    mirrored = free(target, [complex(0.2, -0.01)], 0.3, 0.14, 0.06)
    assert math.atan2(mirrored.imag, mirrored.real) == pytest.approx(-math.atan2(0.01, 0.06))
    assert free(target, [complex(0.2, 0.15)], 0.3, 0.14, 0.06) == target  # off the path
    behind = free(target, [complex(-0.2, 0.0)], 0.3, 0.14, 0.06)
    assert behind == target  # a robot behind me does not block
    # a robot ahead on my left, off the path, and one on my path to the right
    # (which blocks, alone): only the left one's arc counts, and it does not hold the target
    pair = [complex(0.1, 0.25), complex(0.25, -0.02)]
    alone = free(target, pair[1:], 0.3, 0.14, 0.06)
    assert alone != target
    assert free(target, pair, 0.3, 0.14, 0.06) == target
