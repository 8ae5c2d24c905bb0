"""The PettingZoo environment's speed against `Match.run()` of the same teams, same run.

    python benchmarks/env_speed.py [--repeat 3]

(a) control="roles": market-ql-grid (its learn step's robots, driven by random actions) v riy,
a full match through the environment, and the same match played by Match.run(): environment
steps per second and the ratio (target <= 1.3x). (b) control="motors": the five robots of the
west side driven by random motor actions v riy, against a full match of go-to-ball v riy
played by Match.run() (target <= 2x). Medians, interleaved.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from teamplay import Match, compile_file  # noqa: E402
from teamplay.env import soccer_v0  # noqa: E402


def episode(env, seed: int) -> tuple[float, int]:
    """A full match through the environment, its random actions drawn beforehand (the
    environment's cost, not the sampler's): a pool of 256 per agent, taken in turn."""
    env.reset(seed=seed)
    pool = {a: [env.action_space(a).sample() for _ in range(256)] for a in env.possible_agents}
    started = time.perf_counter()
    env.reset(seed=seed)
    steps = 0
    while env.agents:
        env.step({a: pool[a][steps % 256] for a in env.agents})
        steps += 1
    return time.perf_counter() - started, steps


def played(home: str, away: str, seed: int) -> float:
    h, a = compile_file(home), compile_file(away)
    started = time.perf_counter()
    Match(h, a, seed=seed).run()
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    for control, home, reference, target in (
        ("roles", "market-ql-grid", "market-ql-grid", 1.3),
        ("motors", "go-to-ball", "go-to-ball", 2.0),
    ):
        env = soccer_v0.parallel_env(team=home, opponent="riy", control=control)
        times, plain, steps = [], [], 0
        for seed in range(1, args.repeat + 1):
            elapsed, steps = episode(env, seed)
            times.append(elapsed)
            plain.append(played(reference, "riy", seed))
        t, p = statistics.median(times), statistics.median(plain)
        print(
            f"{control}: a full match through the environment {t:.2f} s ({steps} environment "
            f"steps, {steps / t:,.0f} a second), Match.run() of {reference} v riy {p:.2f} s: "
            f"{t / p:.2f}x (target <= {target}x)"
        )


if __name__ == "__main__":
    main()
