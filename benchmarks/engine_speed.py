"""Engine speed: a full 10-minute match with simple Python controllers, next to bare pymunk.

    python benchmarks/engine_speed.py [--repeat 5]

Prints the median wall time and steps/s of (a) a full match (12 001 steps) of two chasing teams,
(b) pymunk stepping the same eleven bodies with the same velocities set each step, and their
ratio. Target: the full match in under 1.5 s on one core (TeamBots in Java: about 1.5 s).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from teamplay.engine.match import Match  # noqa: E402
from teamplay.engine.rules import Rules  # noqa: E402
from teamplay.engine.world import World  # noqa: E402
from tests.pyteams import chasers  # noqa: E402


def full_match(seed: int) -> float:
    started = time.perf_counter()
    Match(chasers("a"), chasers("b"), rules=Rules(), seed=seed).run()
    return time.perf_counter() - started


def bare_pymunk(steps: int) -> float:
    """The physics alone: the same space, velocities set on the 11 bodies, one step each."""
    world = World(Rules())
    world.place_formation("west")
    bodies = [*world.robot_bodies, world.ball]
    started = time.perf_counter()
    for k in range(steps):
        v = 0.3 if k % 200 < 100 else -0.3
        for body in bodies:
            body.velocity = (v, 0.0)
        world.space.step(0.05)
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    steps = Rules().steps
    match_times = [full_match(seed) for seed in range(args.repeat)]
    physics_times = [bare_pymunk(steps) for _ in range(args.repeat)]
    m, p = statistics.median(match_times), statistics.median(physics_times)
    print(
        f"full match, {steps} steps, 10 Python controllers: median {m:.3f} s "
        f"({steps / m:,.0f} steps/s) over {args.repeat} runs"
    )
    print(
        f"bare pymunk, same 11 bodies, {steps} steps:      median {p:.3f} s "
        f"({steps / p:,.0f} steps/s)"
    )
    print(
        f"ratio match / bare pymunk: {m / p:.1f}x; target full match < 1.5 s: "
        f"{'met' if m < 1.5 else 'NOT met'}"
    )


if __name__ == "__main__":
    main()
