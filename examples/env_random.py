"""A random policy in teamplay's PettingZoo environment, both control modes.

python examples/env_random.py
"""

from __future__ import annotations

from teamplay.engine.rules import Rules
from teamplay.env import soccer_v0


def episode(**options) -> tuple[int, int, float]:
    env = soccer_v0.parallel_env(**options)
    observations, infos = env.reset(seed=1)
    total = 0.0
    while env.agents:
        actions = {agent: env.action_space(agent).sample() for agent in env.agents}
        observations, rewards, terminations, truncations, infos = env.step(actions)
        total += sum(rewards.values())
    goals = env.match.referee.score
    return goals[0], goals[1], total


if __name__ == "__main__":
    rules = Rules(duration=120)
    west, east, reward = episode(
        team="market-ql-grid", opponent="riy", control="roles", rules=rules
    )
    print(
        f"roles: random role choices for market-ql-grid v riy, {west}:{east}, reward {reward:.2f}"
    )
    west, east, reward = episode(team="go-to-ball", opponent="riy", control="motors", rules=rules)
    print(f"motors: random motor commands v riy, {west}:{east}, reward {reward:.2f}")
