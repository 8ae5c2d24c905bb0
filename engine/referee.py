"""The referee: who touched the ball and who passed, goals and kick-offs, the free ball on
deadlock and the shot clock (docs/engine.md has the rules and the reasons)."""

from __future__ import annotations

from typing import Any

from .protocol import Event
from .rules import SIDES, Rules
from .world import World


class Referee:
    """Watches one match; `judge` after every physics step."""

    def __init__(self, rules: Rules):
        self.rules = rules
        n = rules.team_size
        self.team_size = n
        self.sides = [SIDES[i // n] for i in range(2 * n)]
        self.players = [i % n for i in range(2 * n)]
        dt = rules.step
        self.touch2 = (rules.robot_radius + rules.ball_radius + 0.005) ** 2
        self.half_length, self.half_goal = rules.half_length, rules.goal_width / 2
        self.free_steps = max(1, round(rules.free_ball_time / dt))
        self.free_distance2 = rules.free_ball_distance**2
        self.clock_steps = round(rules.shot_clock / dt) if rules.shot_clock > 0 else 0
        self.score = [0, 0]
        self.last_kicker = -1
        self.last_toucher = -1
        self.touching = [False] * (2 * n)
        self.anchor = (0.0, 0.0, 0)  # where the ball has stayed near, and since which step
        self.clock_start = 0

    def start(self, world: World) -> None:
        """Play starts (after any scenario has placed the ball)."""
        self.anchor = (world.ball_x, world.ball_y, 0)

    def kicked(self, i: int) -> None:
        self.last_kicker = i

    def judge(self, world: World, k: int, t: float, events: list[Event]) -> int | None:
        """Touches and passes, then a goal, a free ball or the shot clock; returns the team
        (0 west, 1 east) that scored this step, or None."""
        self._touches(world, k, t, events)
        bx, by = world.ball_x, world.ball_y
        scored = None
        if abs(by) < self.half_goal and abs(bx) > self.half_length:
            scored = 0 if bx > 0 else 1
            self._goal(world, scored, k, t, events)
        else:
            ax, ay, since = self.anchor
            if (bx - ax) ** 2 + (by - ay) ** 2 > self.free_distance2:
                self.anchor = (bx, by, k)
            elif k - since >= self.free_steps:
                qx, qy = self.rules.quarter_centre(bx, by)
                world.place_ball(qx, qy)
                data: dict[str, Any] = {"from": [round(bx, 5), round(by, 5)], "to": [qx, qy]}
                events.append(Event(k, t, "free_ball", data=data))
                self.anchor, self.clock_start = (qx, qy, k), k
                self.last_kicker = -1
        if self.clock_steps and k - self.clock_start >= self.clock_steps:
            data = {"from": [round(world.ball_x, 5), round(world.ball_y, 5)], "to": [0.0, 0.0]}
            world.place_ball(0.0, 0.0)
            events.append(Event(k, t, "shot_clock", data=data))
            self.anchor, self.clock_start = (0.0, 0.0, k), k
            self.last_kicker = -1
        return scored

    def _touches(self, world: World, k: int, t: float, events: list[Event]) -> None:
        """A robot that comes into contact with the ball touches it; a teammate's touch after a
        kick is a pass."""
        xs, ys = world.x, world.y
        bx, by = world.ball_x, world.ball_y
        sides, players, touching = self.sides, self.players, self.touching
        for i in range(len(touching)):
            close = (xs[i] - bx) ** 2 + (ys[i] - by) ** 2 <= self.touch2
            if close and not touching[i]:
                kicker = self.last_kicker
                if kicker >= 0 and kicker != i:
                    if sides[kicker] == sides[i]:
                        data = {"to": players[i]}
                        events.append(Event(k, t, "pass", sides[i], players[kicker], data))
                    self.last_kicker = -1
                self.last_toucher = i
            touching[i] = close

    def _goal(self, world: World, scorer: int, k: int, t: float, events: list[Event]) -> None:
        score = self.score
        score[scorer] += 1
        data: dict[str, Any] = {"score": list(score)}
        if self.last_toucher >= 0:
            data["by"] = self.players[self.last_toucher]
            data["by_side"] = self.sides[self.last_toucher]
            data["own_goal"] = (self.last_toucher // self.team_size) != scorer
        data["ball"] = [round(world.ball_x, 5), round(world.ball_y, 5)]  # where it crossed
        events.append(Event(k, t, "goal", SIDES[scorer], None, data))
        kicking = SIDES[1 - scorer]
        world.place_formation(kicking)
        events.append(Event(k, t, "kickoff", side=kicking))
        self.anchor, self.clock_start = (0.0, 0.0, k), k
        self.last_kicker = self.last_toucher = -1
