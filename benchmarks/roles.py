"""Role agreement: how often a role meant for one robot is held by two robots of one team.

    python benchmarks/roles.py [--seeds 5] [--workers 1] [--loss 0.3]

Full matches of the shipped teams whose roles move (the assignment is not by player number
alone) and of the fixture teams of tests/fixtures/, seeds 1..N, each against aik-homog (and
the zonal team wall-tie also against riy): with every message delivered, and with a share of
the messages lost (`--loss`). For each team: the fraction of its steps in which some single
role (one a `closest`, `lowest` or `optimal` step gives to one robot) was held by two or more
of its robots, and the longest such stretch in seconds (`apps/roles.py`). Targets with every
message delivered: at most 0.5 % of steps, no stretch longer than 1 s.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from teamplay.apps import tournament  # noqa: E402
from teamplay.apps.roles import RoleProbe  # noqa: E402
from teamplay.dsl.pipeline import compile_file  # noqa: E402
from teamplay.dsl.teams import shipped_teams  # noqa: E402
from teamplay.engine.rules import Rules  # noqa: E402

FIXTURES = ROOT / "tests" / "fixtures"


def dynamic_teams() -> dict[str, str]:
    """Shipped teams with a single role that moves, and the fixture teams: name -> path."""
    out = {}
    rules = Rules()
    for name, path in shipped_teams().items():
        describe = compile_file(path).describe(rules)
        if any(s["kind"] not in ("player", "rest") for s in describe["steps"]):
            out[name] = str(path)
    for name in ("wall", "wall-tie"):  # (their -v2 versions play the same)
        out[name] = str(FIXTURES / f"{name}.yaml")
    return out


def measure(pairs, seeds: int, loss: float, workers: int) -> dict[tuple[str, str], list]:
    rules = Rules(message_loss=loss)
    fixtures = []
    for home, away in pairs:
        for seed in range(1, seeds + 1):
            spec = (home, away)
            fixtures.append(
                tournament.Fixture(len(fixtures), spec[0], spec[1], seed, rules, probe=RoleProbe())
            )
    results = tournament.run(fixtures, tournament.LocalPool(workers))
    out: dict[tuple[str, str], list] = {}
    for played in results:
        key = (played.fixture.home, played.fixture.away)
        out.setdefault(key, []).append(played.probed["west"])
    return out


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--loss", type=float, default=0.3)
    args = parser.parse_args()
    teams = dynamic_teams()
    shipped = shipped_teams()
    aik, riy = str(shipped["aik-homog"]), str(shipped["riy"])
    pairs = [(path, aik) for path in teams.values()]
    pairs.append((teams["wall-tie"], riy))
    names = {path: name for name, path in teams.items()} | {aik: "aik-homog", riy: "riy"}
    step = Rules().step
    started = time.perf_counter()
    for loss in (0.0, args.loss):
        held = measure(pairs, args.seeds, loss, args.workers)
        print(f"message loss {loss:.0%}, seeds 1-{args.seeds}, full matches:")
        for (home, away), sides in held.items():
            steps = sum(h.steps for h in sides)
            doubled = sum(h.doubled_steps for h in sides)
            longest = max(h.longest_steps for h in sides) * step
            print(
                f"  {names[home]:>18} v {names[away]:<10} one role held twice in "
                f"{doubled / steps:6.2%} of steps, longest {longest:5.2f} s"
            )
    print(f"({time.perf_counter() - started:.0f} s)")


if __name__ == "__main__":
    main()
