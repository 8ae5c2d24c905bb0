"""What the native code is worth: the same full matches with it and with TEAMPLAY_PURE_PYTHON=1.

    python benchmarks/native_speed.py [--repeat 3]

Plays (a) AIKHomoG v SchemaNewHetero and (b) a training match of `market-ql-grid` (learning)
against MarketTeam, each in a fresh process with the native code and in one without it,
alternating, and prints the medians and their ratio. Both give the same result (printed, and
tested in tests/dsl/test_kernels.py); only the time differs.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_PLAY = """
import sys, time
sys.path.insert(0, {root!r})
from teamplay.dsl import native
from teamplay.dsl.teams import resolve_team
from teamplay.engine.match import Match
home, away, learn = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
team = resolve_team(home)
if learn:
    team.learner = team.new_learner()
    team.training = True
opponent = resolve_team(away)
started = time.perf_counter()
result = Match(team, opponent, seed=1).run()
print(time.perf_counter() - started, f"{{result.home_goals}}:{{result.away_goals}}", native.ACTIVE)
"""


def play(home: str, away: str, learn: bool, pure: bool) -> tuple[float, str, str]:
    env = {**os.environ, "TEAMPLAY_PURE_PYTHON": "1" if pure else "0"}
    code = _PLAY.format(root=str(ROOT))
    done = subprocess.run(
        [sys.executable, "-c", code, home, away, "1" if learn else "0"],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    seconds, score, active = done.stdout.split()
    return float(seconds), score, active


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    for label, home, away, learn in (
        ("AIKHomoG v SchemaNewHetero", "aik-homog", "schema-new-hetero", False),
        ("market-ql-grid learning v MarketTeam", "market-ql-grid", "market", True),
    ):
        times: dict[bool, list[float]] = {False: [], True: []}
        scores = set()
        for _ in range(args.repeat):
            for pure in (False, True):
                seconds, score, active = play(home, away, learn, pure)
                if not pure and active != "True":
                    sys.exit("the native code is not built: reinstall teamplay with a C compiler")
                times[pure].append(seconds)
                scores.add(score)
        native, python = statistics.median(times[False]), statistics.median(times[True])
        print(
            f"{label}, full match: native {native:.3f} s, pure Python {python:.3f} s "
            f"(medians of {args.repeat}); {python / native:.2f}x faster; "
            f"score {', '.join(sorted(scores))} both ways"
        )


if __name__ == "__main__":
    main()
