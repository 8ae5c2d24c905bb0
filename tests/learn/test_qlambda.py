"""Learners on problems with known answers."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest

from teamplay.learn.qlambda import QLambda, Settings
from teamplay.learn.tiles import Feature, IndexTable, TileCoder
from teamplay.util.errors import ModelError


@dataclass
class ChainWorld:
    """A test problem with a known answer: states 0..n-1, `left`/`right`, reward 1 at the end.

    Used by the tests; small enough to learn in a few hundred episodes.
    """

    length: int = 6
    slip: float = 0.0
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))

    def step(self, state: int, action: int) -> tuple[int | None, float]:
        move = 1 if action == 1 else -1
        if self.slip and self.rng.random() < self.slip:
            move = -move
        nxt = min(max(state + move, 0), self.length - 1)
        if nxt == self.length - 1:
            return None, 1.0
        return nxt, 0.0


@pytest.mark.parametrize("separate", [False, True], ids=["joint", "separate"])
def test_tile_coding_approximates_a_known_function(separate):
    """Supervised updates of a CMAC toward f(x, y) = sin(x) + cos(y) on [0, 2π]² (a sum, so
    tiling each feature separately can represent it too)."""
    features = [Feature(0, 2 * math.pi, 10), Feature(0, 2 * math.pi, 10)]
    coder = TileCoder(features, tilings=8, table=IndexTable(1 << 14), separate=separate)
    assert coder.active == (16 if separate else 8)
    weights = np.zeros(1 << 14)
    rng = np.random.default_rng(3)
    step = 0.2 / coder.active
    for _ in range(30000):
        x, y = rng.uniform(0, 2 * math.pi, 2)
        tiles = coder.tiles((x, y), 0)
        error = math.sin(x) + math.cos(y) - weights[tiles].sum()
        weights[tiles] += step * error
    test = rng.uniform(0, 2 * math.pi, (500, 2))
    errors = [math.sin(x) + math.cos(y) - weights[coder.tiles((x, y), 0)].sum() for x, y in test]
    assert math.sqrt(np.mean(np.square(errors))) < 0.08


def test_tilings_are_offset_so_nearby_states_share_some_tiles_not_all():
    coder = TileCoder([Feature(0, 1, 4)], tilings=4, table=IndexTable(1000))
    a, b, far = coder.tiles((0.50,), 0), coder.tiles((0.60,), 0), coder.tiles((0.95,), 0)
    assert 0 < len(set(a) & set(b)) < 4
    assert not set(a) & set(far)
    assert set(coder.tiles((0.5,), 1)).isdisjoint(a)  # actions have their own tiles


def _learn_chain(settings: Settings, episodes: int, seed: int = 1) -> QLambda:
    world = ChainWorld(length=6)
    features = [Feature(0, 5, 5)] if settings.approximator == "cmac" else []
    learner = QLambda(settings, actions=2, features=features, seed=seed)
    for _ in range(episodes):
        state = 0
        action = learner.start((state,))
        for _ in range(100):
            nxt, reward = world.step(state, action)
            action = learner.step(reward, None if nxt is None else (nxt,))
            if nxt is None:
                break
            state = nxt
    return learner


@pytest.mark.parametrize("traces", ["watkins", "peng"])
@pytest.mark.parametrize("approximator", ["tabular", "cmac", "cmac-separate"])
def test_q_lambda_finds_the_optimal_policy_of_a_chain(traces, approximator):
    approximator, _, coding = approximator.partition("-")
    settings = Settings(
        coding=coding or "joint",
        alpha=0.3,
        gamma=0.9,
        lam=0.8,
        epsilon=0.2,
        traces=traces,
        approximator=approximator,
        tilings=4,
        table_size=4096,
    )
    learner = _learn_chain(settings, episodes=300)
    for state in range(5):
        left, right = learner.values((state,))
        assert right > left, f"state {state}: {left:.3f} >= {right:.3f}"
    # the values approach the discounted return of walking right: 0.9^(steps to go - 1)
    assert learner.value((4,), 1) == pytest.approx(1.0, abs=0.1)
    assert learner.value((3,), 1) == pytest.approx(0.9, abs=0.15)


def _one_exploratory_step(traces: str) -> tuple[int, int]:
    """Trace counts after a greedy step, then after an exploratory one."""
    learner = QLambda(
        Settings(alpha=0.1, epsilon=0.0, traces=traces, approximator="tabular"), actions=2, seed=0
    )
    learner.start((0,))
    learner.step(0.0, (1,))
    after_greedy = len(learner.traces)
    # force the next choice to be exploratory: make action 1 clearly greedy, then pick 0
    learner.settings = Settings(alpha=0.1, epsilon=1.0, traces=traces, approximator="tabular")
    for i in learner.coder.tiles((2,), 1):
        learner.weights[i] = 5.0
    while True:
        learner._state, learner._action = (1,), 0
        saved = dict(learner.traces)
        learner.step(0.0, (2,))
        if not learner.last.greedy:
            break
        learner.traces = saved
    return after_greedy, len(learner.traces)


def test_watkins_cuts_traces_after_an_exploratory_action_and_peng_does_not():
    greedy, exploratory = _one_exploratory_step("watkins")
    assert greedy >= 1 and exploratory == 0
    greedy, exploratory = _one_exploratory_step("peng")
    assert greedy >= 1 and exploratory >= 2


def test_save_then_load_gives_identical_values(tmp_path):
    settings = Settings(alpha=0.3, gamma=0.9, lam=0.8, epsilon=0.2, tilings=4, table_size=4096)
    learner = _learn_chain(settings, episodes=50)
    path = tmp_path / "model.npz"
    learner.save(path)
    loaded = QLambda.load(path)
    for state in np.linspace(0, 5, 23):
        assert loaded.values((state,)) == learner.values((state,))
    assert loaded.settings == learner.settings
    assert list(tmp_path.iterdir()) == [path]  # no temporary file left behind


def test_same_seed_and_experience_same_model_bytes(tmp_path):
    settings = Settings(alpha=0.3, gamma=0.9, lam=0.8, epsilon=0.3, tilings=4, table_size=4096)
    paths = []
    for n in range(2):
        learner = _learn_chain(settings, episodes=40, seed=9)
        paths.append(tmp_path / f"m{n}.npz")
        learner.save(paths[-1])
    np.testing.assert_array_equal(np.load(paths[0])["weights"], np.load(paths[1])["weights"])
    other = _learn_chain(settings, episodes=40, seed=10)
    assert not np.array_equal(other.weights, QLambda.load(paths[0]).weights[: other.weights.size])


def test_a_full_index_table_falls_back_to_a_stable_hash():
    table = IndexTable(4)
    first = [table.index((i,)) for i in range(4)]
    assert first == [0, 1, 2, 3] and not table.overflowed
    spill = [table.index((i,)) for i in range(4, 40)]
    assert table.overflowed and all(0 <= i < 4 for i in spill)
    again = IndexTable(4)
    for i in range(4):
        again.index((i,))
    assert [again.index((i,)) for i in range(4, 40)] == spill
    import subprocess
    import sys

    code = (
        "from teamplay.learn.qlambda import IndexTable\n"
        "t = IndexTable(4)\n"
        "print([t.index((i,)) for i in range(40)][4:])"
    )
    for seed in ("1", "2"):  # Python's own hash differs per process; ours must not
        env = {"PYTHONHASHSEED": seed, "PATH": ""}
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
        assert out.stdout.strip() == str(spill), out.stderr


@pytest.mark.parametrize("content", [b"", b"not a model", b"PK\x03\x04junk"])
def test_bad_model_files_are_refused(tmp_path, content):
    path = tmp_path / "bad.npz"
    path.write_bytes(content)
    with pytest.raises(ModelError):
        QLambda.load(path)


@pytest.mark.parametrize(
    "bad", [{"alpha": 2}, {"traces": "sarsa"}, {"approximator": "net"}, {"gamma": -0.1}]
)
def test_settings_out_of_range_are_refused(bad):
    with pytest.raises(ValueError):
        Settings(**bad)


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"table_size": 10**12}, "table_size must be a whole number from 1 to 16777216"),
        ({"tilings": 0}, "tilings must be a whole number from 1 to 256"),
        ({"table_size": 1.5}, "table_size must be a whole number"),
        ({"alpha": float("nan")}, "alpha must be in [0, 1]"),
    ],
)
def test_settings_out_of_range_are_refused_before_allocating(changes, message):
    with pytest.raises(ValueError) as caught:
        Settings(**changes)
    assert message in str(caught.value)
