"""The project's own Q(lambda) learning the paper's role assignment through the PettingZoo
environment (what `teamplay train` does, written against the environment's API).

    python examples/env_qlambda.py [--matches 20] [--duration 600] [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np

from teamplay.engine.rules import Rules
from teamplay.env import soccer_v0

OPTIONS = {"team": "market-ql-grid", "opponent": "riy", "control": "roles"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--matches", type=int, default=20)
    parser.add_argument("--duration", type=float, default=600.0, help="seconds a match")
    parser.add_argument("--quick", action="store_true", help="two 60-second matches")
    parser.add_argument("--out", help="(unused: this example writes nothing)")
    args = parser.parse_args()
    if args.quick:
        args.matches, args.duration = 2, 60.0
    env = soccer_v0.parallel_env(**OPTIONS, rules=Rules(duration=args.duration))
    learner = env.team.new_learner(env.rules)  # the learn step's settings, all values 0
    agents = {
        name: learner.agent(np.random.default_rng(i), learning=True)
        for i, name in enumerate(env.possible_agents)
    }
    points = []
    for match in range(args.matches):
        observations, infos = env.reset(seed=match)
        earned = dict.fromkeys(env.agents, 0.0)
        while env.agents:
            actions = {}
            for name in env.agents:
                if infos[name]["deciding"]:
                    agent, state = agents[name], tuple(observations[name])
                    if agent.active and infos[name]["starts"]:  # a goal ended the episode
                        agent.step(earned[name], None)
                    elif agent.active:
                        actions[name] = agent.step(earned[name], state)
                    if not agent.active:
                        actions[name] = agent.start(state)
                    earned[name] = 0.0
            observations, rewards, terminations, truncations, infos = env.step(actions)
            for name, reward in rewards.items():
                earned[name] += reward
        for name, agent in agents.items():
            if agent.active:
                agent.step(earned[name], None)  # the match is over: the end of the episode
        ours, theirs = env.match.referee.score
        points.append(3 if ours > theirs else 1 if ours == theirs else 0)
        print(f"match {match + 1:3d}: {ours}:{theirs}")
    half = len(points) // 2
    print(f"points, first half {sum(points[:half])}, second half {sum(points[half:])}")


if __name__ == "__main__":
    main()
