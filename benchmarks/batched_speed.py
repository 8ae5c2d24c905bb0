"""Batched world speed: B matches stepped at once beside the reference engine, same commands.

    python benchmarks/batched_speed.py [--steps 1200] [--repeat 3]
    python benchmarks/batched_speed.py --divergence 6

The engine alone, without controllers: each step senses (noise on), takes every robot's motor
command, kicks, moves, rolls the ball and referees. The commands are recorded once from a
chasing policy played on the reference engine; then (a) the reference `Match` replays them,
one match, and (b) `BatchedMatches` replays them in every match of a batch of B (seeds 1..B),
for B = 1, 64 and 256. Prints match-steps a second of each, their ratio to the reference, run
in this process, and the memory the batch of 256 allocates (tracemalloc's peak) and holds.

`--divergence N` measures instead how long the two engines agree: N full matches of shipped
teams (each at home against the next in file order, seed = its place from 1, every noise on)
on the reference, the batched world (B = 1) fed each step the commands the reference's robots
gave. For each: the first step at which a robot or the ball is more than 1e-6 m apart, and the
step before it at which the ball's velocity last began to differ (by 1e-9 m/s) with what the
reference's ball was touching then, in chipmunk's solving order. Over all steps: how often the
ball touched two shapes or more, and in which order chipmunk solved them (docs/batched.md).
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
import tracemalloc
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from teamplay import compile_file  # noqa: E402
from teamplay.engine.batched_match import BatchedMatches  # noqa: E402
from teamplay.engine.match import Match  # noqa: E402
from teamplay.engine.protocol import Command  # noqa: E402
from teamplay.engine.rules import Rules  # noqa: E402
from tests.pyteams import still  # noqa: E402

BATCHES = (1, 64, 256)


def record(rules: Rules, steps: int) -> np.ndarray:
    """(steps, robots, 3) commands of a noisy chase of the ball, played on the reference."""
    match = Match(still(), still(), rules=rules, seed=1)
    match.start()
    rng = np.random.default_rng(7)
    out = np.zeros((steps, match.world.count, 3))
    for k in range(steps):
        w = match.world
        for i in range(w.count):
            aim = math.atan2(w.ball_y - w.y[i], w.ball_x - w.x[i]) + rng.normal(0.0, 0.3)
            out[k, i] = aim, min(1.0, abs(rng.normal(0.9, 0.3))), rng.random() < 0.5
        match.step({i: Command(*out[k, i, :2], bool(out[k, i, 2]), None) for i in range(w.count)})
    return out


def reference(rules: Rules, commands: np.ndarray) -> float:
    """Seconds the reference engine takes to play the commands (one match)."""
    steps, count, _ = commands.shape
    given = [
        {i: Command(float(c[i, 0]), float(c[i, 1]), bool(c[i, 2]), None) for i in range(count)}
        for c in commands
    ]
    match = Match(still(), still(), rules=rules, seed=1)
    match.start()
    started = time.perf_counter()
    for step in given:
        match.step(step)
    return time.perf_counter() - started


def batched(rules: Rules, commands: np.ndarray, batch: int) -> float:
    """Seconds the batched engine takes to play the commands in each of `batch` matches."""
    heading = np.repeat(commands[:, None, :, 0], batch, axis=1)
    speed = np.repeat(commands[:, None, :, 1], batch, axis=1)
    kick = np.repeat(commands[:, None, :, 2] > 0.5, batch, axis=1)
    matches = BatchedMatches(rules, list(range(1, batch + 1)))
    matches.start()
    started = time.perf_counter()
    for k in range(commands.shape[0]):
        matches.step(heading[k], speed[k], kick[k])
    return time.perf_counter() - started


def memory(rules: Rules, commands: np.ndarray, batch: int) -> tuple[float, float]:
    """MB tracemalloc saw at its peak while a batch stepped, and what the batch holds after."""
    tracemalloc.start()
    matches = BatchedMatches(rules, list(range(1, batch + 1)))
    matches.start()
    ones = np.ones((batch, commands.shape[1]))
    for k in range(100):
        matches.step(ones * commands[k, :, 0], ones * commands[k, :, 1], ones > 0)
    held, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return peak / 2**20, held / 2**20


class _Recorded:
    """A team whose robots' commands are kept, step by step, in `log`."""

    def __init__(self, team: Any, log: list[Any]) -> None:
        self.name, self.team, self.log = team.name, team, log

    def controllers(self, side: str, rules: Rules, rng: np.random.Generator) -> list[Any]:
        return [_RecordedRobot(c, self.log) for c in self.team.controllers(side, rules, rng)]


class _RecordedRobot:
    def __init__(self, inner: Any, log: list[Any]) -> None:
        self.inner, self.log = inner, log

    def step(self, percept: Any, inbox: Any) -> Any:
        command = self.inner.step(percept, inbox)
        self.log.append(command)
        return command


def _touching(match: Match) -> list[tuple[str, int]]:
    """What the reference's ball touched in its last step, in chipmunk's solving order."""
    world, found = match.world, []
    robots = {id(body): i for i, body in enumerate(world.robot_bodies)}
    world.ball.each_arbiter(lambda arbiter: found.append(arbiter))
    out = []
    for arbiter in reversed(found):  # the body's list is the space's, newest first
        robot = [robots[id(s.body)] for s in arbiter.shapes if id(s.body) in robots]
        out.append(("robot", robot[0]) if robot else ("wall", -1))
    return out


def divergence(matches: int) -> None:
    rules = Rules()
    paths = sorted((Path(__file__).resolve().parents[1] / "strategies").glob("*.yaml"))
    teams = [compile_file(path) for path in paths]
    tally = {"several": 0, "walls first": 0, "walls and robots": 0, "robots": 0, "in order": 0}
    for m in range(matches):
        home, away = m % len(teams), (m + 1) % len(teams)
        log: list[Any] = []
        match = Match(_Recorded(teams[home], log), _Recorded(teams[away], log), rules, m + 1)
        match.start()
        batch = BatchedMatches(rules, [m + 1])
        batch.start()
        first, cause, drifting = None, None, False
        for k in range(rules.steps):
            log.clear()
            match.step()
            c = np.array([[(float(h), float(s), bool(kick)) for h, s, kick, _ in log]])
            batch.step(c[..., 0], c[..., 1], c[..., 2] > 0.5)
            touched = _touching(match)
            _tally(tally, touched)
            w, b = match.world, batch.world
            gap = max(
                float(np.max(np.abs(np.array(w.x) - b.x[0]))),
                float(np.max(np.abs(np.array(w.y) - b.y[0]))),
                abs(w.ball_x - float(b.ball_x[0])),
                abs(w.ball_y - float(b.ball_y[0])),
            )
            drift = max(abs(w.ball_vx - float(b.ball_vx[0])), abs(w.ball_vy - float(b.ball_vy[0])))
            # where the ball's velocity last began to differ (a push or a goal may wipe out a
            # difference: the one that counts is the one the positions then follow)
            if drift > 1e-9 and not drifting:
                cause = (k, drift, touched)
            drifting = drift > 1e-9
            if gap > 1e-6:
                first = (k, gap)
                break
        names = f"{paths[home].stem} v {paths[away].stem}, seed {m + 1}"
        if first is None:
            print(f"{names}: within 1e-6 m for all {rules.steps} steps")
        else:
            k, gap = first
            since = ""
            if cause is not None:
                at, by, touched = cause
                since = f"; the ball's velocity last began to differ ({by:.2g} m/s) at step {at}, "
                since += f"the ball touching {touched}"
            print(f"{names}: apart at step {k} ({gap:.2g} m){since}")
    print(
        f"steps with the ball touching two shapes or more: {tally['several']}; walls and robots "
        f"at once {tally['walls and robots']}, the walls solved first in {tally['walls first']}; "
        f"two robots or more {tally['robots']}, solved in index order in {tally['in order']}"
    )


def _tally(tally: dict[str, int], touched: list[tuple[str, int]]) -> None:
    if len(touched) < 2:
        return
    tally["several"] += 1
    kinds = [kind for kind, _ in touched]
    if "wall" in kinds and "robot" in kinds:
        tally["walls and robots"] += 1
        tally["walls first"] += kinds == sorted(kinds, reverse=True)
    robots = [i for kind, i in touched if kind == "robot"]
    if len(robots) >= 2:
        tally["robots"] += 1
        tally["in order"] += robots == sorted(robots)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--steps", type=int, default=1200)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--divergence", type=int, default=0, metavar="N")
    args = parser.parse_args()
    if args.divergence:
        divergence(args.divergence)
        return
    rules = Rules()
    commands = record(rules, args.steps)
    ref = statistics.median(reference(rules, commands) for _ in range(args.repeat))
    ref_rate = args.steps / ref
    print(f"reference Match, 1 match, {args.steps} steps: {ref_rate:,.0f} match-steps/s")
    for batch in BATCHES:
        took = statistics.median(batched(rules, commands, batch) for _ in range(args.repeat))
        rate = batch * args.steps / took
        print(
            f"batched, B = {batch:>3}: {rate:>10,.0f} match-steps/s "
            f"({args.steps / took:,.0f} batch steps/s), {rate / ref_rate:5.1f}x the reference"
        )
    peak, held = memory(rules, commands, 256)
    print(f"memory at B = 256: peak {peak:.1f} MB allocated while stepping, {held:.1f} MB held")
    print(f"(median of {args.repeat} runs; the engine only, no controllers; one process)")


if __name__ == "__main__":
    main()
