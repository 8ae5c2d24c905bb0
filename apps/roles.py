"""Who held which role: stretches in which a role meant for one robot was held by two.

A role is meant for one robot when every assign step that can give it gives it to one: a
`closest` or `lowest` step with `count` 1, or an `optimal` step. Read from a traced replay
(the decision trace's roles, as each robot gave itself them).
"""

from __future__ import annotations

from dataclasses import dataclass

from teamplay.engine.replay import Replay

SINGLE = ("closest", "lowest", "optimal")


@dataclass(frozen=True)
class Doubled:
    """A stretch of frames [start, end] in which `robots` of `side` all held `role`."""

    side: str
    role: str
    start: int
    end: int
    robots: tuple[int, ...]  # player numbers

    def seconds(self, step: float) -> float:
        return (self.end - self.start + 1) * step


def single_roles(team: dict) -> set[str]:
    """The roles of a team (its replay description) that only one robot should hold."""
    given: dict[str, set[bool]] = {}
    for step in team.get("steps", []):
        single = step["kind"] in SINGLE and step.get("count", 1) == 1
        for role in step["roles"]:
            given.setdefault(role, set()).add(single)
    if team.get("learn"):
        for role in team["learn"]:
            given.setdefault(role, set()).add(False)
    return {role for role, kinds in given.items() if kinds == {True}}


def doubled(replay: Replay) -> list[Doubled]:
    """Every stretch in which a role meant for one robot was held by more than one."""
    teams = replay.header.get("teams") or []
    robots = replay.robots
    sides = [("west", 0), ("east", 1)]
    open_: dict[tuple[str, str], tuple[int, tuple[int, ...]]] = {}
    out: list[Doubled] = []
    for index, records in enumerate(replay.decisions()):
        now: dict[tuple[str, str], list[int]] = {}
        for side, t in sides:
            team = teams[t] if t < len(teams) else None
            if not team:
                continue
            single = single_roles(team)
            for i, info in enumerate(robots):
                record = records[i]
                if info["side"] != side or not record or "role" not in record:
                    continue
                role = team["roles"][record["role"]]
                if role in single:
                    now.setdefault((side, role), []).append(info["player"])
        held = {key: tuple(players) for key, players in now.items() if len(players) > 1}
        for key, (start, players) in list(open_.items()):
            if held.get(key) != players:
                out.append(Doubled(key[0], key[1], start, index - 1, players))
                del open_[key]
        for key, players in held.items():
            if key not in open_:
                open_[key] = (index, players)
    end = len(replay.frames) - 1
    out += [
        Doubled(side, role, start, end, players) for (side, role), (start, players) in open_.items()
    ]
    return sorted(out, key=lambda d: (d.start, d.side, d.role))
