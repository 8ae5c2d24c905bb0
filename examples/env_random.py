"""A random policy in teamplay's PettingZoo environment, both control modes.

python examples/env_random.py [--duration 120] [--quick]
"""

from __future__ import annotations

import argparse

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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration", type=float, default=120.0, help="seconds a match")
    parser.add_argument("--quick", action="store_true", help="30-second matches")
    parser.add_argument("--out", help="(unused: this example writes nothing)")
    args = parser.parse_args()
    rules = Rules(duration=30.0 if args.quick else args.duration)
    west, east, reward = episode(
        team="market-ql-grid", opponent="riy", control="roles", rules=rules
    )
    print(
        f"roles: random role choices for market-ql-grid v riy, {west}:{east}, reward {reward:.2f}"
    )
    west, east, reward = episode(team="go-to-ball", opponent="riy", control="motors", rules=rules)
    print(f"motors: random motor commands v riy, {west}:{east}, reward {reward:.2f}")


if __name__ == "__main__":
    main()
