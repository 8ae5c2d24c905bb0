"""`teamplay trace REPLAY`: a traced replay's decisions as a table, for terminals and scripts."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import Any

import orjson

from teamplay.dsl.runtime.records import encode
from teamplay.dsl.trace import Decision, TeamInfo, read_trace, text
from teamplay.engine.replay_schema import JsonLike
from teamplay.util.errors import TeamplayError

from .common import EXIT_OK


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    trace = commands.add_parser(
        "trace",
        help="print a replay's decisions (roles, auctions, branches) as a table or JSON",
        description="Print what each robot decided, from a replay written by `teamplay match "
        "--replay`: its role, the auction steps (the winner's price against the best rival's, "
        "its own, the hysteresis), the branch of its behaviour with file and line, and what it "
        "broadcast. The table shows a row when a robot's role, branch or the winners of its "
        "auctions change (--every-step: every step); --json gives every step in the range.",
    )
    trace.add_argument("replay", help="a replay written by `teamplay match --replay`")
    trace.add_argument(
        "--robot",
        action="append",
        metavar="SIDE:N",
        help="home:3, away:0, west:2 or east:4 (repeatable; default: every robot)",
    )
    trace.add_argument("--from", dest="start", type=float, default=0.0, help="first second")
    trace.add_argument("--to", dest="end", type=float, default=None, help="last second")
    trace.add_argument("--every-step", action="store_true", help="a row for every step")
    trace.add_argument("--json", action="store_true", help="JSON Lines, one record a robot a step")


def _robots(specs: list[str] | None, robots: Sequence[JsonLike]) -> list[int]:
    if not specs:
        return list(range(len(robots)))
    sides = {"home": "west", "away": "east", "west": "west", "east": "east"}
    out = []
    for spec in specs:
        side, _, number = spec.partition(":")
        if side not in sides or not (number.isascii() and number.isdigit()):
            raise TeamplayError(f"--robot takes SIDE:N such as home:3 or east:0, not {spec!r}")
        found = [
            i
            for i, r in enumerate(robots)
            if r["side"] == sides[side] and r["player"] == int(number)
        ]
        if not found:
            raise TeamplayError(f"--robot {spec}: the replay has no such robot")
        out += found
    return out


def _thousandths(value: Any) -> str:
    return "-" if value is None else f"{value / 1000:.3f}"


def why_text(decision: Decision, team: TeamInfo, player: int) -> str:
    """The auction steps of a record, one short phrase each (as each step's kind says it)."""
    return "; ".join(filter(None, (text(record, team, player) for record in decision.why)))


def run(args: argparse.Namespace) -> int:
    trace = read_trace(args.replay)
    replay = trace.replay
    if not replay.traced:
        raise TeamplayError(
            f"{args.replay} holds no decision trace: record one with teamplay match --replay"
        )
    robots = replay.robots
    chosen = _robots(args.robot, robots)
    last: dict[int, Any] = {}
    rows = [("t", "robot", "role", "auctions", "branch", "broadcast")]
    for frame, records in zip(replay.frames, trace.frames):
        t = frame["t"]
        if t < args.start or (args.end is not None and t > args.end):
            continue
        for i in chosen:
            record, info, team = records[i], robots[i], trace.team_of(i)
            if record is None or team is None:
                continue
            role = team.roles[record.role] if record.role is not None else ""
            branch = team.branches[record.branch] if record.branch >= 0 else None
            if args.json:
                line = {"t": t, "side": info["side"], "player": info["player"], "role": role}
                why = [encode(r) for r in record.why]
                line.update(why=why, branch=branch, values=record.values, sent=record.sent)
                sys.stdout.write(orjson.dumps(line, option=orjson.OPT_APPEND_NEWLINE).decode())
                continue
            key = (role, record.branch, tuple(e.outcome for e in record.why))
            if not args.every_step and last.get(i) == key:
                continue
            last[i] = key
            sent = ", ".join(
                f"{k}={_thousandths(v) if isinstance(v, int) and not isinstance(v, bool) else v}"
                for k, v in (record.sent or {}).items()
            )
            where = f"{branch[0]} ({branch[1]}:{branch[2]})" if branch else ""
            rows.append(
                (
                    f"{t:.2f}",
                    f"{info['side']} #{info['player']}",
                    role,
                    why_text(record, team, info["player"]),
                    where,
                    sent,
                )
            )
    if not args.json:
        widths = [max(len(r[k]) for r in rows) for k in range(len(rows[0]) - 1)]
        for row in rows:
            print("  ".join(c.ljust(w) for c, w in zip(row, widths)) + "  " + row[-1])
    return EXIT_OK
