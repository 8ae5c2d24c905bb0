"""Python teams for tests and benchmarks only: every shipped team is a strategy file."""

from __future__ import annotations

import math

from teamplay.engine.protocol import Command


class _Team:
    def __init__(self, name, make):
        self.name = name
        self._make = make

    def controllers(self, side, rules, rng):
        return [self._make(player, side, rules) for player in range(rules.team_size)]


class Chaser:
    """Runs at the ball, kicks whenever it can; the goalie keeps near its goal."""

    def __init__(self, player, side, rules):
        self.player = player

    def step(self, p, inbox):
        if self.player == 0:
            gx, gy = p.own_goal
            tx, ty = p.ball[0] * 0.3 + gx * 0.7, p.ball[1] * 0.3 + gy * 0.7
            return Command(math.atan2(ty, tx), min(1.0, math.hypot(tx, ty) * 5), p.can_kick)
        bx, by = p.ball
        gx, gy = p.opp_goal
        # aim for a spot just behind the ball, opposite their goal
        ux, uy = bx - gx, by - gy
        d = math.hypot(ux, uy) or 1.0
        sx, sy = bx + 0.07 * ux / d, by + 0.07 * uy / d
        if math.hypot(bx, by) < 0.12:
            sx, sy = bx, by
        return Command(math.atan2(sy, sx), 1.0, p.can_kick, {"d": math.hypot(bx, by)})


class Still:
    def __init__(self, player, side, rules):
        pass

    def step(self, p, inbox):
        return Command(p.heading, 0.0)


def chasers(name="chasers"):
    return _Team(name, Chaser)


def still(name="still"):
    return _Team(name, Still)


def scripted(name, script):
    """A team whose every robot calls script(player, percept, inbox) -> Command."""

    class Scripted:
        def __init__(self, player, side, rules):
            self.player = player

        def step(self, p, inbox):
            return script(self.player, p, inbox)

    return _Team(name, Scripted)


class FrameLog:
    """A recorder that keeps every frame in memory: true positions after each step."""

    def __init__(self):
        self.frames = []

    def start(self, header, world):
        self.header = header

    def frame(self, world, step, time, score, events, notes):
        self.frames.append(
            {
                "step": step,
                "x": list(world.x),
                "y": list(world.y),
                "heading": list(world.heading),
                "ball": (world.ball_x, world.ball_y),
                "ball_v": (world.ball_vx, world.ball_vy),
                "score": tuple(score),
                "events": list(events),
            }
        )

    def finish(self, result):
        self.result = result
