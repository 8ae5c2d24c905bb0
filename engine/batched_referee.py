"""The referee of B matches at once: touches and passes, goals and kick-offs, the free ball on
deadlock and the shot clock, as engine/referee.py judges one match (docs/engine.md has the
rules). Everything is an array over the batch except a free ball's clearing of the spot, which
walks its robots one by one as the reference does, for the few matches that call one a step."""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy

from .batched import Array, BatchedWorld
from .rules import SIDES, Rules


class Judged(NamedTuple):
    """What the referee saw in one step, per match (B,): -1 where nothing happened."""

    goal: Array  # the side that scored (0 west, 1 east) or -1
    goal_by: Array  # the robot that last touched the ball before the goal, or -1
    goal_ball: tuple[Array, Array]  # where the ball crossed the line
    pass_from: Array  # a pass's kicker, or -1 (at most one pass a step per match)
    pass_to: Array  # and its receiver
    free_ball: Array  # bool: a free ball was called
    free_from: tuple[Array, Array]  # where the ball was stuck
    free_to: tuple[Array, Array]  # and where it was put
    cleared: dict[int, list[int]]  # match -> the robots the free ball moved
    shot_clock: Array  # bool: the shot clock fired
    clock_from: tuple[Array, Array]  # where the ball was then
    score: Array  # (B, 2) the goals after this step


class BatchedReferee:
    """Referee (engine/referee.py) over the matches of a BatchedWorld; `judge` after each step."""

    def __init__(self, rules: Rules, world: BatchedWorld) -> None:
        self.rules = rules
        self.xp = xp = world.xp
        n = rules.team_size
        self.team_size = n
        batch, count = world.batch, world.count
        dt = rules.step
        self.touch2 = (rules.robot_radius + rules.ball_radius + 0.005) ** 2
        self.half_length, self.half_goal = rules.half_length, rules.goal_width / 2
        self.free_steps = max(1, round(rules.free_ball_time / dt))
        self.free_distance2 = rules.free_ball_distance**2
        self.clock_steps = round(rules.shot_clock / dt) if rules.shot_clock > 0 else 0
        i64 = xp.int64
        self.score = xp.zeros((batch, 2), dtype=i64)
        self.last_kicker = xp.full((batch,), -1, dtype=i64)
        self.last_toucher = xp.full((batch,), -1, dtype=i64)
        self.touching = xp.zeros((batch, count), dtype=xp.bool)
        self.anchor_x = xp.zeros((batch,), dtype=xp.float64)
        self.anchor_y = xp.zeros((batch,), dtype=xp.float64)
        self.anchor_k = xp.zeros((batch,), dtype=i64)
        self.clock_start = xp.zeros((batch,), dtype=i64)
        self.untouched = xp.zeros((batch,), dtype=xp.bool)
        self.clearance = rules.free_ball_clearance
        self._team = xp.asarray([i // n for i in range(count)], dtype=i64)

    def start(self, world: BatchedWorld) -> None:
        """Play starts (after any scenario has placed the balls)."""
        self.anchor_x, self.anchor_y = world.ball_x, world.ball_y
        self.anchor_k = self.xp.zeros_like(self.anchor_k)

    def kicked(self, kicker: Array) -> None:
        """`kicker` (B,): the robot whose kick sent the ball off this step, or -1."""
        self.last_kicker = self.xp.where(kicker >= 0, kicker, self.last_kicker)

    def judge(self, world: BatchedWorld, k: Array) -> Judged:
        """Touches and passes, then a goal, a free ball or the shot clock, at step `k` (B,)."""
        xp = self.xp
        pass_from, pass_to = self._touches(world)
        bx, by = world.ball_x, world.ball_y
        scored = (xp.abs(by) < self.half_goal) & (xp.abs(bx) > self.half_length)
        goal = xp.where(scored, xp.astype(bx <= 0, xp.int64), -1)  # 0 west scored, 1 east
        goal_by = xp.where(scored, self.last_toucher, -1)
        goal_ball = (bx, by)
        if bool(xp.any(scored)):
            self._goal(world, scored, goal, k)
        dx, dy = bx - self.anchor_x, by - self.anchor_y
        away = (dx * dx + dy * dy > self.free_distance2) | self.untouched
        anchor = ~scored & away  # (a free ball nobody has touched yet waits for one)
        self._anchor(anchor, bx, by, k)
        free = ~scored & ~away & (k - self.anchor_k >= self.free_steps)
        cleared: dict[int, list[int]] = {}
        if bool(xp.any(free)):
            cleared = self._free_ball(world, free, k)
        free_to = (world.ball_x, world.ball_y)
        clock_from = (world.ball_x, world.ball_y)
        clock = xp.zeros_like(free)
        if self.clock_steps:
            clock = k - self.clock_start >= self.clock_steps
            if bool(xp.any(clock)):
                world.place_ball(0.0, 0.0, matches=clock)
                self._anchor(clock, 0.0, 0.0, k)
                self.clock_start = xp.where(clock, k, self.clock_start)
                self.last_kicker = xp.where(clock, -1, self.last_kicker)
                self.untouched = self.untouched & ~clock
        return Judged(
            goal,
            goal_by,
            goal_ball,
            pass_from,
            pass_to,
            free,
            (bx, by),
            free_to,
            cleared,
            clock,
            clock_from,
            self.score,
        )

    def _anchor(self, mask: Array, x: Any, y: Any, k: Array) -> None:
        xp = self.xp
        self.anchor_x = xp.where(mask, x, self.anchor_x)
        self.anchor_y = xp.where(mask, y, self.anchor_y)
        self.anchor_k = xp.where(mask, k, self.anchor_k)

    def _touches(self, world: BatchedWorld) -> tuple[Array, Array]:
        """A robot that comes into contact with the ball touches it; a teammate's touch after a
        kick is a pass (Referee._touches, robot by robot)."""
        xp = self.xp
        dx = world.x - world.ball_x[:, None]
        dy = world.y - world.ball_y[:, None]
        close = dx * dx + dy * dy <= self.touch2
        self.untouched = self.untouched & ~xp.any(close, axis=1)
        # robot by robot, the first new touch by another robot than the last kicker settles
        # the kick (a pass when it is a teammate's); the last new touch is the last touch
        new = close & ~self.touching
        kicker = self.last_kicker
        count = close.shape[1]
        columns = xp.arange(count)
        other = new & (columns[None, :] != kicker[:, None])
        settled = (kicker >= 0) & xp.any(other, axis=1)
        first = xp.argmax(xp.astype(other, xp.int8), axis=1)
        team = xp.where(kicker >= 0, kicker, 0) // self.team_size
        mate = settled & (first // self.team_size == team)
        pass_from = xp.where(mate, kicker, -1)
        pass_to = xp.where(mate, first, -1)
        kicker = xp.where(settled, -1, kicker)
        last = count - 1 - xp.argmax(xp.astype(xp.flip(new, axis=1), xp.int8), axis=1)
        toucher = xp.where(xp.any(new, axis=1), last, self.last_toucher)
        self.last_kicker, self.last_toucher = kicker, toucher
        self.touching = close
        return pass_from, pass_to

    def _goal(self, world: BatchedWorld, scored: Array, goal: Array, k: Array) -> None:
        xp = self.xp
        for side in (0, 1):
            self.score = xp.where(
                ((goal == side)[:, None]) & (xp.arange(2) == side)[None, :],
                self.score + 1,
                self.score,
            )
        world.formation(goal == 1, scored)  # the team scored on kicks off
        self._anchor(scored, 0.0, 0.0, k)
        self.clock_start = xp.where(scored, k, self.clock_start)
        self.last_kicker = xp.where(scored, -1, self.last_kicker)
        self.last_toucher = xp.where(scored, -1, self.last_toucher)
        self.untouched = self.untouched & ~scored

    def _free_ball(self, world: BatchedWorld, free: Array, k: Array) -> dict[int, list[int]]:
        """The ball to the centre of its quarter (or the centre spot), robots cleared from
        around it (Referee._free_ball)."""
        xp, r = self.xp, self.rules
        bx, by = world.ball_x, world.ball_y
        if r.free_ball_spot == "centre":
            qx, qy = xp.zeros_like(bx), xp.zeros_like(by)
        else:
            qx = xp.copysign(xp.full(bx.shape, r.field_length / 4), xp.where(bx == 0, 1.0, bx))
            qy = xp.copysign(xp.full(by.shape, r.field_width / 4), xp.where(by == 0, 1.0, by))
        world.place_ball(qx, qy, matches=free)
        cleared = {}
        if self.clearance > 0:
            qxs, qys = numpy.asarray(qx), numpy.asarray(qy)
            for b in numpy.flatnonzero(numpy.asarray(free)):
                moved = self._clear(world, int(b), float(qxs[b]), float(qys[b]))
                if moved:
                    cleared[int(b)] = moved
        self._anchor(free, qx, qy, k)
        self.last_kicker = xp.where(free, -1, self.last_kicker)
        self.untouched = self.untouched | free
        return cleared

    def _clear(self, world: BatchedWorld, b: int, qx: float, qy: float) -> list[int]:
        """Referee._clear for match b, in the reference's own arithmetic."""
        reach = self.clearance
        xs = [float(v) for v in numpy.asarray(world.x[b])]
        ys = [float(v) for v in numpy.asarray(world.y[b])]
        hs = [float(v) for v in numpy.asarray(world.heading[b])]
        near = sorted(
            (math.hypot(xs[i] - qx, ys[i] - qy), i)
            for i in range(len(xs))
            if math.hypot(xs[i] - qx, ys[i] - qy) < reach
        )
        moved = []
        n = self.team_size
        for d, i in near:
            home = math.pi if i < n else 0.0  # on the spot: back toward its own goal
            angle = math.atan2(ys[i] - qy, xs[i] - qx) if d > 1e-9 else home
            for turn in range(24):
                sign = 1 if turn % 2 else -1
                a = angle + sign * ((turn + 1) // 2) * math.pi / 12
                x, y = qx + reach * math.cos(a), qy + reach * math.sin(a)
                if self._room(xs, ys, i, x, y):
                    world.place_robot(b, SIDES[i // n], i % n, x, y, hs[i])
                    xs[i], ys[i] = x, y
                    moved.append(i)
                    break
        return sorted(moved)

    def _room(self, xs: list[float], ys: list[float], i: int, x: float, y: float) -> bool:
        r = self.rules.robot_radius
        if abs(x) > self.half_length - r or abs(y) > self.rules.field_width / 2 - r:
            return False
        gap2 = (2 * r + 0.005) ** 2
        return all(j == i or (xs[j] - x) ** 2 + (ys[j] - y) ** 2 >= gap2 for j in range(len(xs)))
