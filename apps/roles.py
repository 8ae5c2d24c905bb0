"""Who held which role: stretches in which a role meant for one robot was held by two.

A role is meant for one robot when every assign step that can give it gives it to one: a
`closest` or `lowest` step with `count` 1, or an `optimal` step. Read from a traced replay
(`doubled`), or watched while a match is played (`RoleProbe`, for tournaments and benchmarks):
the decision trace's roles, as each robot gave itself them.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from teamplay.engine.match import MatchResult, Note
from teamplay.engine.protocol import Event
from teamplay.engine.replay import Replay
from teamplay.engine.replay_schema import JsonLike
from teamplay.engine.rules import Rules
from teamplay.engine.world import World

SINGLE = ("closest", "lowest", "optimal", "match")
SIDES = ("west", "east")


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


def single_roles(team: JsonLike) -> set[str]:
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


class Agreement:
    """Finds the stretches frame by frame: `feed` each frame's records, then `close`."""

    def __init__(self, teams: Sequence[JsonLike | None], robots: Sequence[JsonLike]):
        self.robots = robots
        self.names = [None if team is None else team["roles"] for team in teams]
        self.single = [set() if team is None else single_roles(team) for team in teams]
        self.open: dict[tuple[str, str], tuple[int, tuple[int, ...]]] = {}
        self.found: list[Doubled] = []
        self.frames = 0

    def feed(self, index: int, records: Iterable[dict[str, Any] | None]) -> None:
        """Frame `index`: each robot's decision record (None: none), in roster order."""
        self.frames = index + 1
        now: dict[tuple[str, str], list[int]] = {}
        for info, record in zip(self.robots, records):
            t = SIDES.index(info["side"])
            names = self.names[t]
            if names is None or not record or "role" not in record:
                continue
            role = names[record["role"]]
            if role in self.single[t]:
                now.setdefault((info["side"], role), []).append(info["player"])
        held = {key: tuple(players) for key, players in now.items() if len(players) > 1}
        for key, (start, players) in list(self.open.items()):
            if held.get(key) != players:
                self.found.append(Doubled(key[0], key[1], start, index - 1, players))
                del self.open[key]
        for key, players in held.items():
            if key not in self.open:
                self.open[key] = (index, players)

    def close(self) -> list[Doubled]:
        """Every stretch, the open ones ending with the last frame fed."""
        end = self.frames - 1
        out = self.found + [
            Doubled(side, role, start, end, players)
            for (side, role), (start, players) in self.open.items()
        ]
        self.open.clear()
        self.found = out
        return sorted(out, key=lambda d: (d.start, d.side, d.role))


def doubled(replay: Replay) -> list[Doubled]:
    """Every stretch of a traced replay in which a role meant for one robot was held by more
    than one."""
    agreement = Agreement(replay.header.get("teams") or [None, None], replay.robots)
    for index, records in enumerate(replay.decisions()):
        agreement.feed(index, records)
    return agreement.close()


@dataclass(frozen=True)
class Held:
    """What a probed match showed of one side: steps it played with a decision trace, steps
    in which some single role was held by two or more robots, the longest such stretch."""

    steps: int
    doubled_steps: int
    longest_steps: int


class _Watcher:
    """A recorder that asks for the trace and feeds each step's roles to an Agreement."""

    wants_notes = True

    def __init__(self) -> None:
        self.agreement: Agreement | None = None
        self.index = 0

    def start(self, header: dict[str, Any], world: World) -> None:
        self.agreement = Agreement(header.get("teams") or [None, None], header["robots"])

    def frame(
        self,
        world: World,
        step: int,
        time: float,
        score: Sequence[int],
        events: list[Event],
        notes: list[Note | None],
    ) -> None:
        assert self.agreement is not None
        records = [None if n is None or n[0] is None else {"role": n[0][0]} for n in notes]
        self.agreement.feed(self.index, records)
        self.index += 1

    def finish(self, result: MatchResult) -> None:
        pass


class RoleProbe:
    """A tournament probe (`apps/tournament.Fixture.probe`): how well each side's robots
    agreed on who holds which single role."""

    def recorder(self, rules: Rules) -> _Watcher:
        return _Watcher()

    def summary(self, recorder: Any) -> dict[str, Held]:
        assert isinstance(recorder, _Watcher) and recorder.agreement is not None
        stretches = recorder.agreement.close()
        out = {}
        for side in SIDES:
            mine = [d for d in stretches if d.side == side]
            frames: set[int] = set()
            for d in mine:
                frames.update(range(d.start, d.end + 1))
            longest = max((d.end - d.start + 1 for d in mine), default=0)
            out[side] = Held(recorder.index, len(frames), longest)
        return out
