"""Tuning speed: `teamplay tune` trials a minute with 1 and 2 workers.

    python benchmarks/tune_speed.py [--trials 4] [--matches 1] [--duration 600]

Both runs tune the market's nine cost weights against aik-homog and schema-new-hetero (each
trial: --matches seeds against each from both ends, so 4 matches a trial by default) in a
fresh study file with the same seed, so they play the same trials, matches and all; the
figures are trials a minute (the study file's writes and the sampler included) and the ratio
of the two. Run in one process, one after the other.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from teamplay.apps import tournament, tuning  # noqa: E402
from teamplay.dsl.teams import find_strategy  # noqa: E402
from teamplay.engine.rules import Rules  # noqa: E402

TEAM, OPPONENTS = "market", ("aik-homog", "schema-new-hetero")
PARAMS = [f"mu{i}" for i in range(1, 10)]


def rate(setup: tuning.Setup, trials: int, workers: int) -> tuple[float, list[float]]:
    """Trials a minute, and the values of the trials (the same for any number of workers)."""
    with tempfile.TemporaryDirectory() as folder:
        study = tuning.open_study(Path(folder) / "s.db", setup)
        try:
            started = time.perf_counter()
            tuning.Tuner(study, setup, workers).run(trials)
            wall = time.perf_counter() - started
            values = [t.value for t in sorted(study.get_trials(), key=lambda t: t.number)]
        finally:
            tuning.close_study(study)
    return trials / wall * 60, values


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--trials", type=int, default=4, help="trials per measurement")
    parser.add_argument("--matches", type=int, default=1, help="seeds per opponent and end")
    parser.add_argument("--duration", type=float, default=600.0, help="match length (s)")
    args = parser.parse_args()
    team = find_strategy(TEAM)
    setup = tuning.Setup(
        str(team),
        tuning.opponent_specs(OPPONENTS),
        tuple(tuning.search_space(team, PARAMS)),
        args.matches,
        Rules(duration=args.duration),
    )
    for opponent in setup.opponents:  # (compiled once, as the command does before trials)
        tournament.compiled(opponent)
    per_trial = len(setup.fixtures(()))
    print(
        f"{TEAM} tuning {len(PARAMS)} params against {', '.join(OPPONENTS)}: {args.trials} "
        f"trials of {per_trial} matches of {args.duration:g} s"
    )
    one, values_one = rate(setup, args.trials, 1)
    print(f"1 worker:  {one:6.2f} trials a minute")
    two, values_two = rate(setup, args.trials, 2)
    print(f"2 workers: {two:6.2f} trials a minute")
    print(f"ratio 2/1: {two / one:.2f}x (same trials: {values_one == values_two})")


if __name__ == "__main__":
    main()
