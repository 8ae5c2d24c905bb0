"""Training and evaluation speed of the learning teams.

    python benchmarks/train_speed.py [--matches 6]

(a) Training matches per minute: `market-ql-grid` learning against the training opponents in
turn (schema-new-hetero, aik-homog, riy, market), full 10-minute matches, next to the same
matches with the team playing its untrained values greedily (the baseline: what learning costs
on top of playing), and `market-ql`'s rate (the slower of the two trainings decides how long
`reproduce` trains). (b) Evaluation matches per minute, the grid team against Table 1's
opponents, with 1 and 2 workers. From these, the time `teamplay reproduce` needs with its
defaults (two trainings side by side, then 450 evaluation matches on two workers); target:
under 30 minutes on 2 cores.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from teamplay.apps import tournament  # noqa: E402
from teamplay.apps.experiments import find_experiment, load_experiment  # noqa: E402
from teamplay.apps.training import Trainer  # noqa: E402
from teamplay.dsl.teams import find_strategy, resolve_team  # noqa: E402

PAPER = load_experiment(find_experiment("paper"))
TRAINING_OPPONENTS, TABLE_OPPONENTS = PAPER.train_against, PAPER.against


def training_rate(matches: int, learning: bool, name: str = "market-ql-grid") -> float:
    team = resolve_team(name)
    opponents = [resolve_team(name) for name in TRAINING_OPPONENTS]
    with tempfile.TemporaryDirectory() as folder:
        trainer = Trainer(team, opponents, Path(folder) / "m.npz", seed=1, checkpoint_every=10)
        team.training = learning
        started = time.perf_counter()
        for index in range(matches):
            trainer.play(index)
        return matches / (time.perf_counter() - started) * 60


def evaluation_rate(matches: int, workers: int) -> float:
    grid = str(find_strategy("market-ql-grid"))
    names = [str(find_strategy(n)) for n in TABLE_OPPONENTS]
    fixtures = [
        tournament.Fixture(i, grid, names[i % len(names)], seed=i + 1) for i in range(matches)
    ]
    started = time.perf_counter()
    tournament.run(fixtures, tournament.LocalPool(workers))
    return matches / (time.perf_counter() - started) * 60


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--matches", type=int, default=6, help="matches per measurement")
    parser.add_argument("--train-matches", type=int, default=500, help="as `reproduce` uses")
    args = parser.parse_args()
    learning = training_rate(args.matches, learning=True)
    playing = training_rate(args.matches, learning=False)
    print(
        f"training, {args.matches} full matches: {learning:.1f} matches/min learning, "
        f"{playing:.1f} playing the same matches greedily (learning costs "
        f"{playing / learning:.2f}x)"
    )
    other = training_rate(args.matches, learning=True, name="market-ql")
    print(f"training market-ql (the 33-value state): {other:.1f} matches/min learning")
    one = evaluation_rate(args.matches * 2, 1)
    two = evaluation_rate(args.matches * 2, 2)
    print(
        f"evaluation, {args.matches * 2} full matches: {one:.1f} matches/min with 1 worker, "
        f"{two:.1f} with 2 ({two / one:.2f}x)"
    )
    # reproduce: the two trainings run side by side (one core each; the slower one decides),
    # then 450 matches on two
    training_minutes = args.train_matches / min(learning, other)
    evaluation_minutes = 5 * 90 / two
    total = training_minutes + evaluation_minutes
    print(
        f"teamplay reproduce (estimated): training {training_minutes:.1f} min + evaluation "
        f"{evaluation_minutes:.1f} min = {total:.1f} min; target < 30 min: "
        f"{'met' if total < 30 else 'NOT met'}"
    )


if __name__ == "__main__":
    main()
