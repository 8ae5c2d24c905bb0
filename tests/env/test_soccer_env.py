"""The PettingZoo environment: PettingZoo's own conformance tests in both control modes, the
same match as `teamplay match` under the model's policy, seeding, rendering, bad options."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import (
    api_test,
    max_cycles_test,
    parallel_api_test,
    parallel_seed_test,
    render_test,
    seed_test,
)

from teamplay import Match, compile_file
from teamplay.engine.replay import ReplayWriter
from teamplay.engine.rules import Rules
from teamplay.env import soccer_v0
from teamplay.env.soccer import OptionError

SHORT = Rules(duration=15)
MODES = {
    "roles": {"team": "market-ql-grid", "opponent": "riy", "control": "roles", "rules": SHORT},
    "motors": {"team": "go-to-ball", "opponent": "riy", "control": "motors", "rules": SHORT},
}


@pytest.fixture(autouse=True)
def _quiet_pettingzoo_notes(recwarn):
    """PettingZoo's tests warn about what they do not check (no warning is an error here)."""


@pytest.mark.parametrize("mode", sorted(MODES))
def test_pettingzoo_conformance(mode):
    options = MODES[mode]
    parallel_api_test(soccer_v0.parallel_env(**options), num_cycles=200)
    api_test(soccer_v0.env(**options), num_cycles=100)
    seed_test(lambda **kw: soccer_v0.env(**options, **kw), num_cycles=60)
    parallel_seed_test(lambda **kw: soccer_v0.parallel_env(**options, **kw), num_cycles=60)
    render_test(lambda **kw: soccer_v0.env(**options, **kw))


class _Module:
    """soccer_v0 with short matches, for PettingZoo's max_cycles test."""

    @staticmethod
    def parallel_env(**kw):
        return soccer_v0.parallel_env(**MODES["motors"], **kw)

    @staticmethod
    def env(**kw):
        return soccer_v0.env(**MODES["motors"], **kw)


def test_max_cycles_truncates_the_episode():
    max_cycles_test(_Module)


def test_the_models_policy_plays_the_same_match_as_teamplay_match(tmp_path):
    """Roles mode is the paper's problem itself: driven by the greedy action of the shipped
    market-ql-grid model, the environment plays `teamplay match market-ql-grid riy`, the same
    replay to the byte, trace and all."""
    rules = Rules(duration=90)
    played, driven = tmp_path / "match.jsonl", tmp_path / "env.jsonl"
    home, away = compile_file("market-ql-grid"), compile_file("riy")
    Match(home, away, rules=rules, seed=3, recorder=ReplayWriter(played)).run()
    env = soccer_v0.parallel_env(**MODES["roles"] | {"rules": rules, "replay": str(driven)})
    observations, infos = env.reset(seed=3)
    decisions = 0
    while env.agents:
        actions = {a: env.greedy(a, observations[a]) for a in env.agents if infos[a]["deciding"]}
        decisions += len(actions)
        observations, rewards, terminations, truncations, infos = env.step(actions)
    assert decisions > 500
    assert played.read_bytes() == driven.read_bytes()


def test_roles_mode_agents_decide_from_the_learn_steps_state():
    env = soccer_v0.parallel_env(**MODES["roles"])
    observations, infos = env.reset(seed=1)
    assert env.agents == ["west_1", "west_2", "west_3", "west_4"]  # 0 is the goalie
    space = env.observation_space("west_1")
    assert space.shape == (18,) and env.action_space("west_1").n == 3
    rewards_seen, steps = 0.0, 0
    while env.agents and steps < 300:
        actions = {a: 1 for a in env.agents if infos[a]["deciding"]}  # everyone defends
        observations, rewards, _, _, infos = env.step(actions)
        rewards_seen += sum(abs(r) for r in rewards.values())
        assert all(space.contains(o) for o in observations.values())
        steps += 1
    roles = {info["role"] for info in infos.values()}
    assert roles <= {"attacker", "defender"}  # whoever the market does not make attacker
    assert rewards_seen > 0  # the step's shaping reaches the agents


def test_motors_mode_moves_the_robots_as_told():
    env = soccer_v0.parallel_env(**MODES["motors"] | {"message_size": 2})
    observations, _ = env.reset(seed=2)
    assert observations["west_3"].shape == (32 + 2 * 4,)
    start = env.match.world.x[0]
    for _ in range(40):  # everyone drives toward the opponents' goal, sending (0.5, -0.5)
        observations, *_ = env.step({a: np.array([0.0, 1.0, 0.0, 0.5, -0.5]) for a in env.agents})
    # 0.3 m/s for 2 s, for the goalie, whom nobody stands in front of
    assert env.match.world.x[0] - start > 0.55
    # teammates' messages arrive by the radio: west_3 hears each of the four
    assert observations["west_3"][32:].tolist() == [0.5, -0.5] * 4


def test_same_seed_same_episode_and_rgb_frames():
    def run(seed):
        env = soccer_v0.parallel_env(**MODES["motors"], render_mode="rgb_array")
        env.reset(seed=seed)
        for action_space in map(env.action_space, env.agents):
            action_space.seed(seed)
        frames = []
        for _ in range(20):
            env.step({a: env.action_space(a).sample() for a in env.agents})
        frames.append(env.render())
        return env.match.world.x[:], frames

    a, b, c = run(5), run(5), run(6)
    assert a[0] == b[0] and a[0] != c[0]
    frame = a[1][0]
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert np.array_equal(frame, b[1][0])


@pytest.mark.parametrize(
    "options, message",
    [
        ({"team": "nobody"}, "team: no strategy file or shipped team named 'nobody'"),
        ({"team": "riy", "control": "roles"}, "team: riy has no `learn` step"),
        ({"control": "joystick"}, "control: one of roles, motors"),
        ({"side": "north"}, "side: one of west, east"),
        ({"max_cycles": 0}, "max_cycles: a whole number of steps"),
        ({"rules": {"durration": 5}}, "rules:"),
        ({"control": "motors", "shaping": {"goals": 1}}, "shaping: goals"),
    ],
)
def test_bad_options_say_which_option(options, message):
    with pytest.raises(OptionError) as caught:
        soccer_v0.parallel_env(**MODES["roles"] | options)
    assert message in str(caught.value)


def test_an_action_outside_its_space_says_which_agent():
    env = soccer_v0.parallel_env(**MODES["motors"])
    env.reset(seed=1)
    with pytest.raises(OptionError, match=r"actions\['west_1'\]: .* is not in its space"):
        env.step({"west_1": np.array([0.0, 2.0, 0.0])})
    with pytest.raises(OptionError, match="no agent called 'east_1'"):
        env.step({"east_1": np.array([0.0, 0.5, 0.0])})
