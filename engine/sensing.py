"""Sensing: every robot's percept of the state the last step left, with Gaussian noise.

Noise is drawn for all robots at once, `NOISE_BLOCK` steps at a time, as complex numbers: each
robot's vector to every other robot and to the ball gets σ = `rules.noise` on each axis. Goals
and the robot's own pose are exact (robots are localised).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .protocol import Percept
from .rules import SIDES, Rules
from .world import World

NOISE_BLOCK = 64  # steps of sensing noise drawn per call to the generator


class Senses:
    """Builds the ten percepts of a step."""

    def __init__(self, rules: Rules, rng: np.random.Generator):
        self.rules = rules
        self.rng = rng
        n = rules.team_size
        self.count = 2 * n
        self.sigma = rules.noise
        self._block: Any = None
        self._at = NOISE_BLOCK
        self._zero = np.zeros((self.count, self.count + 1), dtype=complex)
        goals = {side: complex(*rules.goal_point(side)) for side in SIDES}
        # what the percept of robot i needs that never changes, in one tuple:
        # (team, first teammate's index, first opponent's index, side, player number,
        # teammates' numbers, own goal, their goal)
        self.robots = [
            (
                i // n,
                (i // n) * n,
                n - (i // n) * n,
                SIDES[i // n],
                i % n,
                tuple(p for p in range(n) if p != i % n),
                goals[SIDES[i // n]],
                goals[SIDES[1 - i // n]],
            )
            for i in range(self.count)
        ]

    def noise(self) -> np.ndarray:
        """This step's noise: one complex number per (robot, other robot or ball)."""
        if not self.sigma > 0.0:
            return self._zero
        if self._at == NOISE_BLOCK:
            shape = (NOISE_BLOCK, self.count, self.count + 1, 2)
            drawn = self.rng.normal(0.0, self.sigma, shape)
            self._block = drawn[..., 0] + 1j * drawn[..., 1]
            self._at = 0
        noise: np.ndarray = self._block[self._at]
        self._at += 1
        return noise

    def percepts(
        self,
        world: World,
        k: int,
        t: float,
        awake: list[bool],
        score: list[int],
        just_scored: list[int],
    ) -> list[Percept | None]:
        """Each robot's percept (None for a robot that has stopped); `can_kick` as World's."""
        rules, count = self.rules, self.count
        n = rules.team_size
        xs, ys, hs = world.x, world.y, world.heading
        bx, by = world.ball_x, world.ball_y
        noise = self.noise()
        # rel[i][j]: robot i's noisy vector to robot j (j < count) or to the ball (j == count)
        points = np.array(xs + [bx]) + 1j * np.array(ys + [by])
        rel = (points - points[:count, None] + noise).tolist()
        spot_distance = rules.kick_spot_distance
        spot_radius2 = rules.kick_spot_radius**2
        cos, sin = math.cos, math.sin
        out: list[Percept | None] = []
        for i, (s, start, other, side, player, mates, og, tg) in enumerate(self.robots):
            if not awake[i]:
                out.append(None)
                continue
            x, y, h = xs[i], ys[i], hs[i]
            row = rel[i]
            here = complex(x, y)
            # the ball's centre within kick_spot_radius of the spot just ahead of me
            # (the same arithmetic as World.can_kick, so both always agree)
            kx = bx - (x + spot_distance * cos(h))
            ky = by - (y + spot_distance * sin(h))
            out.append(
                Percept(
                    k,
                    t,
                    side,
                    player,
                    here,
                    h,
                    row[count],
                    og - here,
                    tg - here,
                    row[start:i] + row[i + 1 : start + n],
                    mates,
                    row[other : other + n],
                    kx * kx + ky * ky <= spot_radius2,
                    just_scored[s],
                    score[s],
                    score[1 - s],
                    rules,
                )
            )
        return out
