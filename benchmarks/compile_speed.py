"""Language speed: lint and compile every shipped strategy; compiled versus hand-written steps.

    python benchmarks/compile_speed.py [--repeat 7]

The per-step comparison feeds both controllers the same recorded percepts (a minute of
SchemaNewHetero against GoToBall) and reports the median time per call. The hand-written
controller is SchemaNewHetero in plain Python with the same formulas and the same helpers, as a
careful Python programmer would write it. Target: compiled within 1.2x of hand-written.
"""

from __future__ import annotations

import argparse
import cmath
import math
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from teamplay.dsl.pipeline import check_file, compile_file  # noqa: E402
from teamplay.dsl.teams import shipped_teams  # noqa: E402
from teamplay.dsl.vocabulary import FUNCTIONS  # noqa: E402
from teamplay.engine.match import Match  # noqa: E402
from teamplay.engine.rules import Rules  # noqa: E402

avoid, swirl = FUNCTIONS["avoid"].call, FUNCTIONS["swirl"].call
linear, unit = FUNCTIONS["linear_attraction"].call, FUNCTIONS["unit"].call
behind = FUNCTIONS["behind"].impl


class HandWrittenSchemaNewHetero:
    """SchemaNewHetero written directly in Python (benchmark baseline only)."""

    def __init__(self, player: int):
        self.player = player

    def step(self, p, inbox):
        ball, own, opp = complex(*p.ball), complex(*p.own_goal), complex(*p.opp_goal)
        mates = [complex(x, y) for x, y in p.teammates]
        opps = [complex(x, y) for x, y in p.opponents]
        sweet = behind(ball, opp, 0.06)
        half = (own + ball) / 2.0
        behind_ball = ball.real * opp.real > 0.0 and abs(ball.real) >= 0.03
        near = abs(ball) < 0.05
        nearest = min((abs(m - 0.06 * unit(m) - ball) for m in mates), default=math.inf)
        closest = abs(ball) < nearest
        avoid_team = avoid(mates, 1.0, 0.16, 0.06)
        state = 4 * closest + 2 * near + behind_ball
        if self.player == 0:
            table = ("behind", "back", "behind", "back", "behind", "ball", "behind", "ball")
        else:
            table = ("behind", "ball", "behind", "ball", "behind", "ball", "behind", "down")
        action = table[state]
        if action == "behind":
            move = 0.8 * avoid_team + 1.2 * swirl(ball, half, 0.5, 0.0) + unit(half)
        elif action == "ball":
            move = 0.8 * avoid_team + unit(sweet)
        elif action == "back":
            move = unit(ball) + 1.2 * linear(own, 0.3, 0.2)
        else:
            move = avoid(opps, 0.2, 0.05, 0.06) + 1.2 * linear(opp, 0.3, 0.2)
        heading = cmath.phase(move) if move else p.heading
        speed = min(1.0, abs(move))
        return (heading, speed, p.can_kick and behind_ball, None)


class Recorder:
    """Wraps a team and keeps every percept its controllers see."""

    def __init__(self, team):
        self.team, self.name, self.percepts = team, team.name, []

    def controllers(self, side, rules, rng):
        inner = self.team.controllers(side, rules, rng)
        outer = self

        class Wrapped:
            def __init__(self, c):
                self.c = c

            def step(self, p, inbox):
                outer.percepts.append((p, inbox))
                return self.c.step(p, inbox)

        return [Wrapped(c) for c in inner]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()

    files = sorted((Path(__file__).resolve().parents[1] / "strategies").rglob("*.yaml"))
    lint_times, compile_times = [], []
    for _ in range(args.repeat):
        started = time.perf_counter()
        for path in files:
            check_file(path)
        lint_times.append(time.perf_counter() - started)
        started = time.perf_counter()
        for path in shipped_teams().values():
            team = compile_file(path)
            team.compiled(Rules())  # code generation and Python compile
        compile_times.append(time.perf_counter() - started)
    print(
        f"lint {len(files)} files: median {statistics.median(lint_times) * 1e3:.1f} ms; "
        f"load+check+compile {len(shipped_teams())} teams: "
        f"median {statistics.median(compile_times) * 1e3:.1f} ms"
    )

    compiled = compile_file(shipped_teams()["schema-new-hetero"])
    recorder = Recorder(compiled)
    Match(
        recorder, compile_file(shipped_teams()["go-to-ball"]), rules=Rules(duration=60), seed=1
    ).run()
    percepts = recorder.percepts
    rules = Rules()
    compiled_controllers = compiled.controllers("west", rules, None)
    hand = [HandWrittenSchemaNewHetero(player) for player in range(5)]
    for p, inbox in percepts[:200]:  # same decisions, or the comparison means nothing
        a = compiled_controllers[p.player].step(p, inbox)
        b = hand[p.player].step(p, inbox)
        assert math.isclose(a[0], b[0], abs_tol=1e-9) and math.isclose(a[1], b[1]), (a, b)
        assert a[2] == b[2]

    def per_call(controllers) -> float:
        started = time.perf_counter()
        for p, inbox in percepts:
            controllers[p.player].step(p, inbox)
        return (time.perf_counter() - started) / len(percepts)

    compiled_times, hand_times = [], []
    for _ in range(args.repeat):
        compiled_times.append(per_call(compiled_controllers))
        hand_times.append(per_call(hand))
    c, h = statistics.median(compiled_times), statistics.median(hand_times)
    print(
        f"SchemaNewHetero step over {len(percepts)} recorded percepts: compiled "
        f"{c * 1e6:.2f} us, hand-written {h * 1e6:.2f} us, ratio {c / h:.2f}x "
        f"(target <= 1.2x: {'met' if c / h <= 1.2 else 'NOT met'})"
    )


if __name__ == "__main__":
    main()
