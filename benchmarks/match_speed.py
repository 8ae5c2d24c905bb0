"""Match speed with shipped strategy files, and tournament throughput.

    python benchmarks/match_speed.py [--repeat 5] [--matches 8]

(a) A full 10-minute AIKHomoG v SchemaNewHetero match: median wall time and steps/s, next to
bare pymunk stepping the same bodies in the same run. Target: under 1.5 s on one core (the Java
TeamBots plays a full match in about 1.5 s). (b) Tournament throughput, matches per minute with
1 and 2 workers, on full-length matches.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.engine_speed import bare_pymunk  # noqa: E402
from teamplay.apps import tournament  # noqa: E402
from teamplay.dsl.pipeline import compile_file  # noqa: E402
from teamplay.dsl.teams import shipped_teams  # noqa: E402
from teamplay.engine.match import Match  # noqa: E402
from teamplay.engine.rules import Rules  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=9)
    parser.add_argument("--matches", type=int, default=8, help="matches per throughput run")
    args = parser.parse_args()
    teams = shipped_teams()
    aik, snh = compile_file(teams["aik-homog"]), compile_file(teams["schema-new-hetero"])
    steps = Rules().steps
    times = []
    for seed in range(args.repeat):
        started = time.perf_counter()
        Match(aik, snh, seed=seed).run()
        times.append(time.perf_counter() - started)
    physics = statistics.median(bare_pymunk(steps) for _ in range(args.repeat))
    m = statistics.median(times)
    print(
        f"AIKHomoG v SchemaNewHetero, full match ({steps} steps): median {m:.3f} s "
        f"({steps / m:,.0f} steps/s), best {min(times):.3f} s, over {args.repeat} runs; "
        f"bare pymunk {physics:.3f} s; ratio {m / physics:.1f}x; "
        f"target < 1.5 s (median): {'met' if m < 1.5 else 'NOT met'}"
    )

    paths = [str(teams["aik-homog"]), str(teams["schema-new-hetero"])]
    fixtures = [tournament.Fixture(i, *paths, seed=i + 1) for i in range(args.matches)]
    rates = {}
    for workers in (1, 2):
        started = time.perf_counter()
        tournament.run(fixtures, tournament.LocalPool(workers))
        rates[workers] = args.matches / (time.perf_counter() - started) * 60
    print(
        f"tournament, {args.matches} full matches: {rates[1]:.1f} matches/min with 1 worker, "
        f"{rates[2]:.1f} with 2 ({rates[2] / rates[1]:.2f}x)"
    )


if __name__ == "__main__":
    main()
