"""Learn the paper's role assignment with PPO (Stable-Baselines3) through teamplay's PettingZoo
environment, and compare the policy with random role choices against riy.

    pip install 'teamplay[rl]'        # stable-baselines3 and supersuit (they pull in torch)
    python examples/env_ppo.py [--steps 100000] [--matches 10] [--quick]

The four robots market-ql-grid's learn step covers share one policy (SuperSuit turns the
parallel environment into a vector of single agents); observations are the learn step's
declared state, actions its roles, rewards its own (goals and shaping).
"""

from __future__ import annotations

import argparse

import numpy as np
import supersuit
from stable_baselines3 import PPO
from stable_baselines3.common.utils import set_random_seed

from teamplay.engine.rules import Rules
from teamplay.env import soccer_v0

OPTIONS = {"team": "market-ql-grid", "opponent": "riy", "control": "roles"}


def evaluate(choose, matches: int) -> tuple[tuple[int, int, int], tuple[int, int]]:
    """(wins, draws, losses) and (goals for, against) over full matches, seeds 101..."""
    record, goals = [0, 0, 0], [0, 0]
    for seed in range(101, 101 + matches):
        env = soccer_v0.parallel_env(**OPTIONS)
        observations, infos = env.reset(seed=seed)
        while env.agents:
            actions = {
                a: choose(env, a, observations[a]) for a in env.agents if infos[a]["deciding"]
            }
            observations, rewards, terminations, truncations, infos = env.step(actions)
        ours, theirs = env.match.referee.score
        record[0 if ours > theirs else 1 if ours == theirs else 2] += 1
        goals[0] += ours
        goals[1] += theirs
    return (record[0], record[1], record[2]), (goals[0], goals[1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--matches", type=int, default=10)
    parser.add_argument("--quick", action="store_true", help="1,024 steps, one match each")
    parser.add_argument("--out", help="(unused: this example writes nothing)")
    args = parser.parse_args()
    if args.quick:
        args.steps, args.matches = 1024, 1
    env = soccer_v0.parallel_env(**OPTIONS, rules=Rules(duration=600), seed=1)
    vec = supersuit.pettingzoo_env_to_vec_env_v1(env)
    vec = supersuit.concat_vec_envs_v1(vec, 1, num_cpus=0, base_class="stable_baselines3")
    set_random_seed(1)  # (SuperSuit's vector env has no seed() for PPO(seed=...) to call)
    model = PPO("MlpPolicy", vec, n_steps=512, batch_size=256, learning_rate=3e-4, verbose=0)
    model.learn(total_timesteps=args.steps)

    rng = np.random.default_rng(7)
    trained = evaluate(lambda e, a, o: int(model.predict(o, deterministic=True)[0]), args.matches)
    random = evaluate(lambda e, a, o: int(rng.integers(e.action_space(a).n)), args.matches)
    for name, ((won, drawn, lost), (gf, ga)) in (("PPO", trained), ("random", random)):
        print(f"{name:>6} v riy over {args.matches} matches: {won}-{drawn}-{lost}, goals {gf}:{ga}")
    better = (trained[0][0] - trained[0][2], trained[1][0] - trained[1][1]) > (
        random[0][0] - random[0][2],
        random[1][0] - random[1][1],
    )
    print("PPO beats random" if better else "PPO does not beat random (train longer: --steps)")


if __name__ == "__main__":
    main()
