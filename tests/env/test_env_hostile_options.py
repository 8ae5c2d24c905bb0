"""The environment's options, seeds and actions as an attacker gives them: each bad one is an
OptionError at construction (or at the call) naming the option and what it takes, never
Python's own error, never taken silently; and an episode cut short by a reset leaves no file,
thread or open file behind."""

from __future__ import annotations

import math
import os
import threading
from pathlib import Path

import numpy as np
import pytest

from teamplay.engine.rules import Fault, Rules
from teamplay.env import soccer_v0
from teamplay.env.soccer import OptionError

SHORT = Rules(duration=15)
ROLES = {"team": "market-ql-grid", "opponent": "riy", "control": "roles", "rules": SHORT}
MOTORS = {"team": "go-to-ball", "opponent": "riy", "control": "motors", "rules": SHORT}


@pytest.mark.parametrize(
    "options, message",
    [
        ({"faults": ["x"]}, "faults: each a Fault(team, player, at, kind), not 'x'"),
        ({"faults": Fault("home", 1, 1.0)}, "faults: a list of Fault"),
        ({"faults": [Fault("home", 99, 1.0)]}, "faults: a fault names player 99; players are 0"),
        ({"faults": [Fault("north", 1, 1.0)]}, "faults: a fault's team is home or away"),
        ({"faults": [Fault("home", 1, 1.0, "explode")]}, "faults: a fault's kind is one of stop"),
        ({"faults": [Fault("home", 1, math.nan)]}, "faults: a fault's `at` must be"),
        ({"max_cycles": True}, "max_cycles: a whole number of steps, 1 to"),
        ({"max_cycles": 2.5}, "max_cycles: a whole number of steps, 1 to"),
        ({"message_size": True, "control": "motors"}, "message_size: 0 to 16"),
        ({"rules": {"step": -1}}, "rules: rule `step`: must be a number from 0.001 to 1 s"),
        ({"rules": {"step": "fast"}}, "rules: rule `step` takes a number"),
        ({"rules": Rules(duration=-5)}, "rules: rule `duration`: must be"),
        ({"rules": "fast"}, "rules: a Rules or a mapping"),
        ({"seed": -1}, "seed: a whole number from 0 to 9007199254740991"),
        ({"seed": "abc"}, "seed: a whole number from 0"),
        ({"seed": 2**64}, "seed: a whole number from 0"),
        ({"replay": 3}, "replay: a file name"),
        ({"replay": "/no/such/folder/r.jsonl.gz"}, "replay: /no/such/folder/r.jsonl.gz: cannot"),
    ],
)
def test_bad_options_are_option_errors_at_construction(options, message):
    with pytest.raises(OptionError) as caught:
        soccer_v0.parallel_env(**ROLES | options)
    assert message in str(caught.value)


@pytest.mark.parametrize(
    "shaping, message",
    [
        ("x", "shaping: a mapping of term names to weights, not 'x'"),
        ({"kick": math.nan}, "shaping: kick must be a number"),
        ({"kick": math.inf}, "shaping: kick must be a number"),
        ({"kick": "1"}, "shaping: kick must be a number"),
        ({3: 1.0}, "shaping: 3"),
    ],
)
def test_bad_shaping_is_an_option_error_at_construction(shaping, message):
    with pytest.raises(OptionError) as caught:
        soccer_v0.parallel_env(**MOTORS | {"shaping": shaping})
    assert message in str(caught.value)


@pytest.mark.parametrize("seed", ["abc", -1, True, 1.5, 2**60])
def test_a_bad_reset_seed_is_an_option_error(seed):
    env = soccer_v0.parallel_env(**ROLES)
    with pytest.raises(OptionError, match=r"reset\(seed\): a whole number"):
        env.reset(seed=seed)


@pytest.mark.parametrize("mode", ["roles", "motors"])
@pytest.mark.parametrize("actions", [None, 5, "west_1", ["west_1"]])
def test_actions_that_are_not_a_mapping_are_an_option_error(mode, actions):
    env = soccer_v0.parallel_env(**{"roles": ROLES, "motors": MOTORS}[mode])
    env.reset(seed=1)
    with pytest.raises(OptionError, match="actions: a mapping of agent names to actions"):
        env.step(actions)


@pytest.mark.parametrize(
    "mode, action",
    [
        ("roles", 1 + 2j),
        ("roles", "1"),
        ("roles", 1.0),
        ("roles", None),
        ("motors", np.array([1j, 0.5, 0.0])),
        ("motors", [0.1, 0.5, None]),
        ("motors", "abc"),
        ("motors", 1 + 2j),
    ],
)
def test_an_action_of_the_wrong_type_is_an_option_error(mode, action):
    env = soccer_v0.parallel_env(**{"roles": ROLES, "motors": MOTORS}[mode])
    env.reset(seed=1)
    agent = env.agents[0]
    with pytest.raises(OptionError, match=rf"actions\['{agent}'\]: .* is not in its space"):
        env.step({agent: action})


def _open_files() -> int:
    return len(os.listdir(f"/proc/{os.getpid()}/fd"))


@pytest.mark.skipif(not Path("/proc/self/fd").is_dir(), reason="counts open files in /proc")
def test_resets_before_an_episodes_end_leave_no_file_thread_or_open_file(tmp_path):
    replay = tmp_path / "episode.jsonl.gz"
    env = soccer_v0.parallel_env(**ROLES | {"replay": str(replay)})
    env.reset(seed=0)
    env.step({a: 0 for a in env.agents})
    threads, files = threading.active_count(), _open_files()
    for seed in range(1, 6):  # each cut short by the next reset
        env.reset(seed=seed)
        for _ in range(3):
            env.step({a: 0 for a in env.agents})
    assert threading.active_count() == threads
    assert _open_files() == files
    assert len(list(tmp_path.iterdir())) == 1  # the one episode being written, no more
    env.close()
    assert threading.active_count() == threads - 1 and _open_files() == files - 1
    assert list(tmp_path.iterdir()) == []  # (no episode finished: no replay kept)


def test_an_episode_played_to_its_end_keeps_its_replay_after_a_reset(tmp_path):
    replay = tmp_path / "episode.jsonl.gz"
    env = soccer_v0.parallel_env(**ROLES | {"replay": str(replay), "max_cycles": 3})
    env.reset(seed=0)
    while env.agents:
        env.step({a: 0 for a in env.agents})
    kept = replay.read_bytes()
    env.reset(seed=1)
    env.close()
    assert replay.read_bytes() == kept and [p.name for p in tmp_path.iterdir()] == [replay.name]
