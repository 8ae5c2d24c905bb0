"""Free balls: how long play can stall in a run of free balls that nobody touches.

    python benchmarks/free_balls.py [--seeds 4] [--workers 1] [--teams NAME ...]

Every pairing of the shipped teams and the fixture teams of tests/fixtures/ (wall, wall-tie),
from both ends, over seeds 1..N, full matches. For each match: the free balls called, and the
longest run of free balls with no robot touching the ball between one and the next (a robot
touches the ball when its centre comes within robot + ball radius + 5 mm of the ball's, as
the referee counts touches). Printed: the worst pairings, the longest run over all, and how
many matches had a run longer than 3. Target: no run longer than 3.
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from teamplay.apps import tournament  # noqa: E402
from teamplay.dsl.teams import shipped_teams  # noqa: E402
from teamplay.engine.rules import Rules  # noqa: E402

FIXTURES = ROOT / "tests" / "fixtures"


class _Watcher:
    def __init__(self, rules: Rules) -> None:
        self.reach2 = (rules.robot_radius + rules.ball_radius + 0.005) ** 2
        self.free_balls = 0
        self.run = 0
        self.longest = 0

    def start(self, header, world) -> None:
        pass

    def frame(self, world, step, time, score, events, notes) -> None:
        bx, by = world.ball_x, world.ball_y
        touched = any(
            (x - bx) ** 2 + (y - by) ** 2 <= self.reach2 for x, y in zip(world.x, world.y)
        )
        for event in events:
            if event.kind == "free_ball":
                self.free_balls += 1
                self.run += 1
                self.longest = max(self.longest, self.run)
            elif event.kind in ("goal", "shot_clock"):
                self.run = 0
        if touched and not any(e.kind == "free_ball" for e in events):
            self.run = 0

    def finish(self, result) -> None:
        pass


@dataclass(frozen=True)
class Stalls:
    """A tournament probe: free balls and the longest untouched run of them."""

    def recorder(self, rules: Rules) -> _Watcher:
        return _Watcher(rules)

    def summary(self, recorder: _Watcher) -> tuple[int, int]:
        return recorder.free_balls, recorder.longest


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--teams", nargs="*", help="only these teams (default: all)")
    args = parser.parse_args()
    teams = {name: str(path) for name, path in shipped_teams().items()}
    teams |= {name: str(FIXTURES / f"{name}.yaml") for name in ("wall", "wall-tie")}
    if args.teams:
        teams = {n: p for n, p in teams.items() if n in args.teams}
    names = {path: name for name, path in teams.items()}
    fixtures = []
    for home, away in itertools.permutations(teams.values(), 2):  # both ends
        for seed in range(1, args.seeds + 1):
            fixtures.append(tournament.Fixture(len(fixtures), home, away, seed, probe=Stalls()))
    started = time.perf_counter()
    results = tournament.run(fixtures, tournament.LocalPool(args.workers))
    rows = []
    for played in results:
        free, longest = played.probed
        pairing = f"{names[played.fixture.home]} v {names[played.fixture.away]}"
        rows.append((longest, free, pairing, played.fixture.seed))
    rows.sort(reverse=True)
    print(f"{len(rows)} full matches ({time.perf_counter() - started:.0f} s); the worst:")
    for longest, free, pairing, seed in rows[:8]:
        print(f"  {pairing:>36} seed {seed}: {free:3d} free balls, longest untouched run {longest}")
    over = sum(1 for r in rows if r[0] > 3)
    total = sum(r[1] for r in rows)
    print(
        f"longest untouched run of free balls: {rows[0][0]} (target <= 3); matches with a run "
        f"longer than 3: {over} of {len(rows)}; free balls in all: {total} "
        f"({total / len(rows):.1f} a match)"
    )


if __name__ == "__main__":
    main()
