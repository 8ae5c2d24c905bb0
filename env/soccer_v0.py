"""`teamplay.env.soccer_v0`: a teamplay match as a PettingZoo environment.

    from teamplay.env import soccer_v0

    env = soccer_v0.parallel_env(team="market-ql-grid", opponent="riy", control="roles")
    observations, infos = env.reset(seed=1)
    while env.agents:
        actions = {a: env.action_space(a).sample() for a in env.agents}
        observations, rewards, terminations, truncations, infos = env.step(actions)

`parallel_env(...)` is the parallel form, `env(...)` the AEC form (with PettingZoo's wrappers),
`raw_env` the AEC class. docs/env.md has every option, the spaces and the rewards.
"""

from __future__ import annotations

from typing import Any

from pettingzoo import AECEnv
from pettingzoo.utils import conversions, wrappers

from .soccer import SoccerEnv

metadata = SoccerEnv.metadata


def parallel_env(**options: Any) -> SoccerEnv:
    """The parallel environment (see `SoccerEnv` for the options)."""
    return SoccerEnv(**options)


def raw_env(**options: Any) -> AECEnv:
    """The AEC environment, unwrapped."""
    return conversions.parallel_to_aec(SoccerEnv(**options))


def env(**options: Any) -> AECEnv:
    """The AEC environment with PettingZoo's order and output checks."""
    aec = raw_env(**options)
    return wrappers.OrderEnforcingWrapper(wrappers.AssertOutOfBoundsWrapper(aec))
