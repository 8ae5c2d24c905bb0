"""Play one match from Python: compile two strategy files, play, save a replay, print events.

python examples/play_match.py [--home schema-new-hetero] [--away go-to-ball] [--quick]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from teamplay.dsl.pipeline import compile_file
from teamplay.dsl.teams import find_strategy
from teamplay.engine.match import Match
from teamplay.engine.replay import ReplayWriter
from teamplay.engine.rules import Rules


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--home", default="schema-new-hetero")
    parser.add_argument("--away", default="go-to-ball")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--quick", action="store_true", help="a 30-second match")
    parser.add_argument("--out", default="out", help="folder for the replay")
    args = parser.parse_args()

    home = compile_file(find_strategy(args.home))
    away = compile_file(find_strategy(args.away))
    rules = Rules(duration=30.0 if args.quick else 600.0)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    replay = out / "example-match.jsonl.gz"
    result = Match(home, away, rules=rules, seed=args.seed, recorder=ReplayWriter(replay)).run()

    print(f"{result.home} {result.home_goals} : {result.away_goals} {result.away}")
    for event in result.events:
        if event.kind == "goal":
            print(f"  {event.time:6.1f} s  goal for {event.side}, score {event.data['score']}")
    print(f"replay: {replay} (draw it with `teamplay render {replay} --gif match.gif`)")


if __name__ == "__main__":
    main()
