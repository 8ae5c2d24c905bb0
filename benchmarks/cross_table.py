"""The TeamBots cross table: the seven TeamBots teams on this engine beside the original program.

    python benchmarks/cross_table.py [--seeds 8] [--workers 1] [--rules FILE] [--out FILE.json]

Every pairing of aik-homog, schema-new-hetero, schema-demo, basic-team, go-to-ball, dteam and
dave-hetero-g, full ten-minute matches over seeds 1..N from both ends (the same fixtures the
original's table in tests/fixtures/fidelity/original_cross_table.json was played with), by
default with the original's rules (examples/teambots.rules.yaml: no sensing noise, SoccerBots'
push turn and stuck ball; `--rules` another match file, an empty one for teamplay's defaults).
Prints
each pairing's wins, draws, losses and goals on both engines, and the two acceptance counts of
docs/fidelity.md: the pairings whose better team (more wins) is the same on both, and those whose
mean goal difference per match is within 3 goals of the original's. `--out` writes our table in
the fixture's form (tests/fixtures/fidelity/cross_table.json is one such run).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from teamplay.apps import tournament  # noqa: E402
from teamplay.dsl.teams import shipped_teams  # noqa: E402
from teamplay.engine.rules import Rules, load_match_file  # noqa: E402
from tests.fidelity import ORIGINAL, compare, summary  # noqa: E402

TEAMBOTS_RULES = ROOT / "examples" / "teambots.rules.yaml"


def play(seeds: int, workers: int, rules: Rules | None = None) -> dict:
    """Our table, in the fixture's form: every pairing of the original's, both ends, and the
    rules that differ from the defaults."""
    rules = rules or Rules()
    original = json.loads(ORIGINAL.read_text())
    paths = shipped_teams()
    fixtures = []
    for pairing in original["pairings"]:
        a, b = pairing["teams"]
        for seed in range(1, seeds + 1):
            for west, east in ((a, b), (b, a)):
                fixtures.append(
                    tournament.Fixture(
                        len(fixtures), str(paths[west]), str(paths[east]), seed, rules
                    )
                )
    results = tournament.run(fixtures, tournament.LocalPool(workers))
    names = {str(path): name for name, path in paths.items()}
    pairings: dict[tuple[str, str], list] = {tuple(p["teams"]): [] for p in original["pairings"]}
    for played in results:
        west, east = names[played.fixture.home], names[played.fixture.away]
        key = (west, east) if (west, east) in pairings else (east, west)
        pairings[key].append(
            {
                "seed": played.fixture.seed,
                "west": west,
                "east": east,
                "score": [played.home_goals, played.away_goals],
            }
        )
    return {
        "source": "teamplay, benchmarks/cross_table.py",
        "rules": {k: v for k, v in rules.as_dict().items() if v != Rules().as_dict()[k]},
        "pairings": [{"teams": list(k), "matches": v} for k, v in pairings.items()],
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, default=8)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument(
        "--rules",
        type=Path,
        default=TEAMBOTS_RULES,
        help="a match file (default: the original's rules, examples/teambots.rules.yaml)",
    )
    parser.add_argument("--out", type=Path, help="write our table here (JSON)")
    args = parser.parse_args()
    setup = load_match_file(args.rules)
    started = time.perf_counter()
    ours = play(args.seeds, args.workers, setup.rules)
    if args.out:
        args.out.write_text(json.dumps(ours, indent=1) + "\n")
    original = json.loads(ORIGINAL.read_text())
    rows, same_winner, close = compare(original, ours)
    played = sum(len(p["matches"]) for p in ours["pairings"])
    print(f"{played} full matches ({time.perf_counter() - started:.0f} s), rules {ours['rules']}")
    print(f"{'pairing':40} {'original':>18} {'ours':>18}   goal diff a match")
    for row in rows:
        a, b, theirs, mine = row["a"], row["b"], row["original"], row["ours"]
        print(
            f"{a + ' v ' + b:40} {summary(theirs):>18} {summary(mine):>18}   "
            f"{theirs['diff']:+6.2f} {mine['diff']:+6.2f}"
            f"{'' if row['same_winner'] else '  (winner differs)'}"
        )
    total = len(rows)
    print(f"same better team: {same_winner} of {total} (target 19)")
    print(f"mean goal difference within 3 of the original's: {close} of {total} (target 17)")


if __name__ == "__main__":
    main()
