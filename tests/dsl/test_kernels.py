"""The native kernels (dsl/_kernels.c) give what their Python references give, bit for bit:
the same floats, the same complex numbers, the same auction winners and memory, the same errors;
and a match played with them is the match played without them."""

from __future__ import annotations

import copy
import hashlib
import math
import os
import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teamplay.dsl import native
from teamplay.dsl.runtime import auction
from teamplay.dsl.runtime.state import RobotState
from teamplay.dsl.vocabulary import costs, geometry, schemas
from tests.bits import outcome

KERNELS = native._kernels


def test_the_native_kernels_are_built():
    """`make test` installs teamplay with a C compiler: the kernels must be there, not skipped."""
    assert native.ACTIVE, "teamplay was installed without its native kernels (no C compiler?)"


def _same(name, reference, *args):
    assert outcome(getattr(KERNELS, name), *args) == outcome(reference, *args), args


_ODD = st.sampled_from([0.0, -0.0, math.inf, -math.inf, math.nan, 1e308, -1e308, 5e-324, 1e-160])
_COORD = st.one_of(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0), st.floats(-3.0, 3.0), _ODD)
_POINT = st.builds(complex, _COORD, _COORD)
_NEAR = st.builds(complex, st.floats(-0.5, 0.5), st.floats(-0.5, 0.5))  # within avoid's reach
_ROBOTS = st.one_of(
    st.lists(_POINT, max_size=9),
    st.lists(_NEAR, max_size=9),
    st.lists(_POINT, max_size=4).map(tuple),
    st.lists(st.one_of(_POINT, st.floats(-1, 1), st.integers(-1, 1)), max_size=4),  # not complex
)
_NUMBER = st.one_of(st.sampled_from([0.06, 2.74, 0.3, 0.13, 1.0, 0.0]), st.floats(-1, 3), _ODD)


@settings(max_examples=600, deadline=None)
@given(v=_POINT, robots=_ROBOTS, start=st.one_of(st.just(0j), _POINT), radius=_NUMBER, cap=_NUMBER)
def test_clearance_is_its_reference(v, robots, start, radius, cap):
    _same("clearance", costs._clearance, v, robots, start, radius, cap)


@settings(max_examples=400, deadline=None)
@given(
    v=_POINT,
    then=st.one_of(st.none(), _POINT),
    heading=st.one_of(st.floats(-4, 4), _ODD, st.integers(-3, 3)),
    rate=st.one_of(st.just(2 * math.pi), _NUMBER),
)
def test_t_align_is_its_reference(v, then, heading, rate):
    _same("t_align", costs._t_align, v, then, heading, rate)


@settings(max_examples=400, deadline=None)
@given(
    point=st.one_of(st.builds(complex, st.floats(-2, 2), st.floats(-1, 1)), _POINT),
    attack=st.one_of(st.sampled_from([1.0, -1.0]), _NUMBER, st.just(1)),
    half_length=st.one_of(st.just(1.37), _NUMBER),
    half_width=st.one_of(st.just(0.7625), _NUMBER),
)
def test_cell_is_its_reference(point, attack, half_length, half_width):
    _same("cell", geometry._cell, point, attack, half_length, half_width)


@settings(max_examples=600, deadline=None)
@given(robots=_ROBOTS, sphere=_NUMBER, safety=_NUMBER, radius=_NUMBER)
def test_avoid_is_its_reference(robots, sphere, safety, radius):
    _same("avoid", schemas._avoid, robots, sphere, safety, radius)
    _same("avoid", schemas._avoid, robots, 0.3, 0.13, 0.06)


# ------------------------------------------------------------------ the auction

_KEY = st.one_of(st.floats(-3, 3), st.sampled_from([math.inf, math.nan, 1.0]), st.integers(0, 2))
_MESSAGE = st.dictionaries(st.sampled_from(["c", "d"]), _KEY, max_size=2)
_HEARD = st.dictionaries(
    st.integers(0, 5), st.tuples(st.integers(90, 100), _MESSAGE), max_size=5
)  # player -> (step heard, message); the state's step is 100 and its memory 5 steps
_LET = st.sampled_from(["c", "d"])
_STEP = st.one_of(
    st.builds(
        auction.PlanStep,
        st.just("players"),
        st.integers(0, 3),
        st.lists(st.integers(-1, 6), max_size=3).map(tuple),
    ),
    st.builds(
        auction.PlanStep,
        st.just("keys"),
        st.integers(0, 3),
        winners=st.sampled_from([1, 1, 1, 2]),
        heard=st.one_of(st.none(), _LET),
        fallback=st.booleans(),
    ),
    st.builds(auction.PlanStep, st.just("rest"), st.sampled_from([-1, 2])),
    st.builds(
        auction.PlanStep,
        st.just("optimal"),
        roles=st.just((0, 1)),
        costs=st.tuples(_LET, _LET),
    ),
)


@st.composite
def _plans(draw):
    """A plan and, for each step, values of the kinds compiled code passes: my key (a
    broadcast value, or a point), below, margin, and a fallback point."""
    plan = tuple(draw(st.lists(_STEP, min_size=1, max_size=4)))
    values: list = []
    for step in plan:
        if step.kind == "keys":
            key = draw(_KEY) if step.heard is not None else draw(_POINT)
            below = draw(st.one_of(st.just(math.inf), st.floats(-1, 3)))
            margin = draw(st.sampled_from([0.0, 0.3, 0.05]))
            values += [key, below, margin, draw(_POINT) if step.fallback else None]
        elif step.kind == "optimal":
            values += [(draw(_KEY), draw(_KEY)), math.inf, 0.0, None]
        else:
            values += [None, math.inf, 0.0, None]
    return plan, tuple(values)


@settings(max_examples=800, deadline=None)
@given(
    me=st.integers(0, 4),
    plan_values=_plans(),
    heard=_HEARD,
    remembered=st.one_of(
        st.none(),
        st.dictionaries(st.integers(0, 3), st.sets(st.integers(0, 4), max_size=1).map(tuple)),
    ),
    robots=st.lists(_POINT, min_size=3, max_size=4),
)
def test_the_auction_is_its_reference(me, plan_values, heard, remembered, robots):
    """The same role for me, and the same winners remembered for next step, whether the native
    auction decides or hands the call over (an unheard team, sensed keys, several winners),
    with every input of the interface compiled code passes (strict: no decline)."""
    plan, values = plan_values
    mates = tuple(q for q in range(5) if q != me)
    outcomes = []
    with native.strict():
        for assign in (KERNELS.assign, auction._assign):
            for traced in (False, True):
                state = RobotState(memory_steps=5)
                state.step = 100
                state.heard = copy.deepcopy(heard)
                memory = copy.deepcopy(remembered)
                why: list | None = [] if traced else None
                args = (me, mates, plan, values, memory, state, robots)
                result = outcome(assign, *args, *([why] if traced else []))
                outcomes.append((result, memory, state.heard, repr(why)))
    assert outcomes[0][:3] == outcomes[1][:3]  # the trace changes nothing
    assert outcomes[0] == outcomes[2] and outcomes[1] == outcomes[3]  # and the C writes the same


def test_a_plan_without_the_interface_is_an_error_when_strict():
    """A plan of bare tuples, or values of the wrong length: handed to the reference (which
    gives its own answer or error), and under strict an error naming the kernel."""
    plan = (auction.PlanStep("keys", 0, heard="c"), auction.PlanStep("rest", 1))
    values = (1.0, math.inf, 0.0, None, None, math.inf, 0.0, None)
    state = RobotState(memory_steps=5)
    assert KERNELS.assign(0, (1,), plan, values, None, state, []) == 0
    with native.strict(), pytest.raises(RuntimeError, match="kernel `assign`"):
        KERNELS.assign(0, (1,), plan, values[:4], None, state, [])
    with native.strict(), pytest.raises(RuntimeError, match="kernel `clearance`"):
        KERNELS.clearance(1j, {1j}, 0j, 0.06, 2.74)  # a set: not a list or tuple of robots


@settings(max_examples=300, deadline=None)
@given(heard=_HEARD, player=st.integers(0, 5), name=st.sampled_from(["c", "d"]))
def test_heard_is_its_reference(heard, player, name):
    state = RobotState(memory_steps=5)
    state.step = 100
    state.heard = heard
    _same("heard", auction._heard, state, player, name)


_CLAIM = st.one_of(st.integers(0, 3), st.none(), st.floats(0, 3), st.booleans())
_CLAIMED = st.dictionaries(
    st.integers(0, 4),
    st.tuples(
        st.integers(90, 100),
        st.dictionaries(st.sampled_from(["@role", "c"]), _CLAIM, max_size=2),
    ),
    max_size=4,
)
_CLAIM_STEPS = st.lists(
    st.tuples(st.integers(0, 5), st.integers(0, 3), st.sampled_from(["keys", "keys", "optimal"])),
    max_size=3,
).map(lambda steps: tuple((i, (r,) if k == "optimal" else r, k) for i, r, k in steps))


@settings(max_examples=400, deadline=None)
@given(heard=_CLAIMED, me=st.integers(0, 4), current=st.integers(0, 3), steps=_CLAIM_STEPS)
def test_claims_are_their_reference(heard, me, current, steps):
    """Who claims each step's role, as this robot heard it: the same from the kernel (which
    hands optimal steps and claims that are not whole numbers to the reference)."""
    state = RobotState(memory_steps=5)
    state.step, state.current = 100, current
    state.heard = heard
    mates = tuple(q for q in range(5) if q != me)
    with native.strict():
        _same("claims", auction._claims, state, me, mates, steps)


@settings(max_examples=200, deadline=None)
@given(heard=_HEARD, inbox=st.dictionaries(st.integers(0, 5), _MESSAGE, max_size=4))
def test_listen_is_its_reference(heard, inbox):
    class Percept:
        step = 101

    after = []
    for listen in (KERNELS.listen, auction._listen):
        state = RobotState(memory_steps=5)
        state.heard = copy.deepcopy(heard)
        assert listen(state, Percept(), inbox) is None
        after.append((state.step, state.heard))
    assert after[0] == after[1]


# ------------------------------------------------------------------ whole matches

_PLAY = """
import hashlib, sys, tempfile
from pathlib import Path
from teamplay.dsl import native
from teamplay.dsl.teams import resolve_team
from teamplay.apps.training import Trainer
from teamplay.engine.match import Match
from teamplay.engine.rules import Rules

class Frames:
    def __init__(self):
        self.hash = hashlib.sha256()
    def start(self, header, world):
        pass
    def frame(self, world, k, time, score, events, notes):
        seen = (world.x, world.y, world.heading, world.ball_x, world.ball_y)
        self.hash.update(repr(seen).encode())
    def finish(self, result):
        pass

out = [str(native.ACTIVE)]
for home, away in [("market-ql-grid", "market"), ("market-ql", "riy"), ("aik-homog", "market")]:
    frames = Frames()
    result = Match(resolve_team(home), resolve_team(away), rules=Rules(duration=40), seed=5,
                   recorder=frames).run()
    out.append(f"{result.home_goals}:{result.away_goals} {frames.hash.hexdigest()}")
with tempfile.TemporaryDirectory() as folder:
    model = Path(folder) / "m.npz"
    Trainer(resolve_team("market-ql-grid"), [resolve_team("market")], model, seed=2,
            rules=Rules(duration=30)).run(2)
    out.append(hashlib.sha256(model.read_bytes()).hexdigest())
print("\\n".join(out))
"""


def test_matches_and_training_are_the_same_bytes_without_the_kernels():
    """Every frame of three matches and the model bytes of a short training run: the same with
    the kernels (strict: none declines its inputs) as with TEAMPLAY_PURE_PYTHON=1 (the
    references only)."""
    runs = []
    for pure in ("0", "1"):
        # with the kernels, strict: every input a match gives them has their interface
        env = {**os.environ, "TEAMPLAY_PURE_PYTHON": pure, "TEAMPLAY_NATIVE_STRICT": "1"}
        done = subprocess.run(
            [sys.executable, "-c", _PLAY], env=env, capture_output=True, text=True, check=True
        )
        runs.append(done.stdout.splitlines())
    assert [runs[0][0], runs[1][0]] == ["True", "False"]  # one run with them, one without
    assert runs[0][1:] == runs[1][1:]
    assert len(set(runs[0][1:4])) == 3  # three different matches, not one result thrice
    assert hashlib.sha256(b"").hexdigest() not in runs[0]


_HUGE = st.sampled_from([1.7e308, -1.7e308, 1.3e308, 9e307])


@settings(max_examples=600, deadline=None)
@given(x=st.one_of(_POINT, st.builds(complex, _HUGE, _HUGE), _COORD, st.integers(-5, 5)))
def test_length_is_abs_where_abs_gives_a_number_and_inf_where_it_overflows(x):
    from teamplay.dsl.vocabulary.numbers import _length

    _same("length", _length, x)
    expected = outcome(abs, x)
    if expected == ("raises", OverflowError):
        assert KERNELS.length(x) == math.inf
    else:
        assert outcome(KERNELS.length, x) == expected
