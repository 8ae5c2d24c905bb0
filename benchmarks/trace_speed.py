"""What the decision trace costs, how big a traced replay is, and what rendering one takes.

    python benchmarks/trace_speed.py [--repeat 5]

(a) Full matches of two pairings (MarketQLGrid v RIYTeam: two auctions and a learner a robot
a step; AIKHomoG v SchemaNewHetero: branches only), each played with no recording, with a
replay without the trace, and with the traced replay `teamplay match --replay` writes,
interleaved; medians, the replays' sizes, and the ratios: the trace against the replay
without it, and the traced replay against no recording at all. (b) `teamplay render --gif`
of the whole traced MarketQLGrid match in a fresh process: its peak memory (ru_maxrss) and
time.
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from teamplay import Match, compile_file  # noqa: E402
from teamplay.engine.replay import ReplayWriter  # noqa: E402

PAIRS = [("market-ql-grid", "riy"), ("aik-homog", "schema-new-hetero")]


def play(home, away, recorder) -> float:
    started = time.perf_counter()
    Match(home, away, seed=1, recorder=recorder).run()
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    folder = Path(tempfile.mkdtemp())
    for home_name, away_name in PAIRS:
        home, away = compile_file(home_name), compile_file(away_name)
        plain, traced = folder / f"{home_name}-plain.jsonl.gz", folder / f"{home_name}.jsonl.gz"
        times: dict[str, list[float]] = {"none": [], "replay": [], "traced": []}
        for _ in range(args.repeat):  # interleaved, so the machine's drift hits all three
            times["none"].append(play(home, away, None))
            times["replay"].append(play(home, away, ReplayWriter(plain, trace=False)))
            times["traced"].append(play(home, away, ReplayWriter(traced)))
        m = {k: statistics.median(v) for k, v in times.items()}
        print(
            f"{home.name} v {away.name}, full match, medians of {args.repeat}: no recording "
            f"{m['none']:.2f} s, replay {m['replay']:.2f} s ({plain.stat().st_size / 1e6:.1f} "
            f"MB), traced replay {m['traced']:.2f} s ({traced.stat().st_size / 1e6:.1f} MB); "
            f"the trace costs {m['traced'] / m['replay']:.2f}x the replay without it "
            f"(target <= 1.3x), the traced replay {m['traced'] / m['none']:.2f}x no recording"
        )
    replay = folder / "market-ql-grid.jsonl.gz"
    started = time.perf_counter()
    subprocess.run(
        [
            sys.executable,
            "-m",
            "teamplay.cli.main",
            "render",
            str(replay),
            "--gif",
            str(folder / "m.gif"),
            "--quiet",
        ],
        check=True,
        capture_output=True,
    )
    wall = time.perf_counter() - started
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024  # kB -> MB
    size = (folder / "m.gif").stat().st_size / 1e6
    print(
        f"render --gif of the whole traced match (every 10th frame): {wall:.1f} s, peak RSS "
        f"{peak:.0f} MB (target < 300 MB), {size:.1f} MB GIF"
    )


if __name__ == "__main__":
    main()
