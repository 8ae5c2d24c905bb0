"""The referee: who touched the ball and who passed, goals and kick-offs, the free ball on
deadlock and the shot clock (docs/engine.md has the rules and the reasons)."""

from __future__ import annotations

import math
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
        self.untouched = False  # a free ball was called and nobody has touched the ball since
        self.clearance = rules.free_ball_clearance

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
            if (bx - ax) ** 2 + (by - ay) ** 2 > self.free_distance2 or self.untouched:
                self.anchor = (bx, by, k)  # (a free ball nobody has touched yet waits for one)
            elif k - since >= self.free_steps:
                self._free_ball(world, k, t, events)
        if self.clock_steps and k - self.clock_start >= self.clock_steps:
            data = {"from": [round(world.ball_x, 5), round(world.ball_y, 5)], "to": [0.0, 0.0]}
            world.place_ball(0.0, 0.0)
            events.append(Event(k, t, "shot_clock", data=data))
            self.anchor, self.clock_start = (0.0, 0.0, k), k
            self.last_kicker = -1
            self.untouched = False
        return scored

    def _free_ball(self, world: World, k: int, t: float, events: list[Event]) -> None:
        """The ball to the centre of its quarter (or the centre spot), robots cleared from around
        it; no other free ball until a robot has touched this one (docs/engine.md)."""
        bx, by = world.ball_x, world.ball_y
        qx, qy = self.rules.free_ball_point(bx, by)
        world.place_ball(qx, qy)
        cleared = self._clear(world, qx, qy)
        data: dict[str, Any] = {"from": [round(bx, 5), round(by, 5)], "to": [qx, qy]}
        if cleared:
            data["cleared"] = [[self.sides[i], self.players[i]] for i in cleared]
        events.append(Event(k, t, "free_ball", data=data))
        self.anchor = (qx, qy, k)  # (the shot clock runs on: free balls do not stop it)
        self.last_kicker = -1
        self.untouched = True

    def _clear(self, world: World, qx: float, qy: float) -> list[int]:
        """Move every robot within `free_ball_clearance` of (qx, qy) straight out to that
        distance (turning the direction in steps of 15° until the spot is free of robots),
        nearest first; returns the robots moved."""
        reach = self.clearance
        if reach <= 0:
            return []
        xs, ys = world.x, world.y
        near = sorted(
            (math.hypot(xs[i] - qx, ys[i] - qy), i)
            for i in range(len(xs))
            if math.hypot(xs[i] - qx, ys[i] - qy) < reach
        )
        moved = []
        for d, i in near:
            if d > 1e-9:
                angle = math.atan2(ys[i] - qy, xs[i] - qx)
            else:  # on the spot: back toward its own goal
                angle = math.pi if self.sides[i] == "west" else 0.0
            for turn in range(24):
                sign = 1 if turn % 2 else -1
                a = angle + sign * ((turn + 1) // 2) * math.pi / 12
                x, y = qx + reach * math.cos(a), qy + reach * math.sin(a)
                if self._room(world, i, x, y):
                    world.place_robot(self.sides[i], self.players[i], x, y, world.heading[i])
                    moved.append(i)
                    break
        return sorted(moved)

    def _room(self, world: World, i: int, x: float, y: float) -> bool:
        """Robot i fits at (x, y): inside the walls, clear of every other robot."""
        r = self.rules.robot_radius
        if abs(x) > self.half_length - r or abs(y) > self.rules.field_width / 2 - r:
            return False
        gap2 = (2 * r + 0.005) ** 2
        return all(
            j == i or (world.x[j] - x) ** 2 + (world.y[j] - y) ** 2 >= gap2
            for j in range(len(world.x))
        )

    def _touches(self, world: World, k: int, t: float, events: list[Event]) -> None:
        """A robot that comes into contact with the ball touches it; a teammate's touch after a
        kick is a pass."""
        xs, ys = world.x, world.y
        bx, by = world.ball_x, world.ball_y
        sides, players, touching = self.sides, self.players, self.touching
        for i in range(len(touching)):
            close = (xs[i] - bx) ** 2 + (ys[i] - by) ** 2 <= self.touch2
            if close:
                self.untouched = False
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
        self.untouched = False
