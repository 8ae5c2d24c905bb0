"""Test a strategy in a situation you set up: does it score from in front of the goal?

The same pattern works in a pytest test of your own strategy file. Run:

    python examples/scenario.py [--team schema-new-hetero] [--quick]
"""

from __future__ import annotations

import argparse

from teamplay.dsl.pipeline import compile_file
from teamplay.dsl.teams import find_strategy
from teamplay.engine.match import Match
from teamplay.engine.rules import Rules


def ball_at_the_penalty_spot(world) -> None:
    """West attacks east: put the ball 40 cm in front of the east goal, an attacker behind it."""
    world.place_ball(0.97, 0.05)
    world.place_robot("west", 3, 0.75, 0.05, heading=0.0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--team", default="schema-new-hetero")
    parser.add_argument("--against", default="go-to-ball")
    parser.add_argument("--quick", action="store_true", help="fewer trials")
    parser.add_argument("--out", default="out", help="unused; for the examples smoke test")
    args = parser.parse_args()

    team = compile_file(find_strategy(args.team))
    opponent = compile_file(find_strategy(args.against))
    trials = 3 if args.quick else 20
    rules = Rules(duration=10.0)
    scored = 0
    for seed in range(trials):
        result = Match(
            team, opponent, rules=rules, seed=seed, scenario=ball_at_the_penalty_spot
        ).run()
        first = next((e for e in result.events if e.kind == "goal"), None)
        if first is not None and first.side == "west":
            scored += 1
    print(f"{team.name} scored within 10 s in {scored} of {trials} trials against {opponent.name}")


if __name__ == "__main__":
    main()
