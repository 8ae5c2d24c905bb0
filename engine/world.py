"""The physical world: a pymunk space with walls, corner panels, goal boxes, ten robots and a ball.

Robots move by the SoccerBots kinematics (turn at most `robot_turn_rate`, speed at most
`robot_speed`, walls clamp each axis, a step that would overlap another robot or a corner panel is
cancelled), computed here so that those limits hold exactly. The ball is the one dynamic body:
each step it first rolls, braking linearly and bouncing elastically off walls, corners and the
robots where they stood; then the robots move, and a robot that comes into contact with it
pushes it as SoccerBots does: the ball is put at contact distance on the robot-to-ball line and
given the robot's speed along it. See docs/engine.md for every choice.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pymunk

from teamplay.util.angles import TWO_PI, wrap_angle

from .native import load
from .rules import SIDES, Rules


class _Bodies:
    """Sets and reads body state through chipmunk's C functions when pymunk exposes them.

    pymunk 7 routes every property assignment through a Python-level ``__setattr__``; on the hot
    path (30 assignments a step) that doubles the engine's cost. The C calls below are the ones
    pymunk's own property setters make, so behaviour is identical; without them we fall back to
    the public properties. `handle(body)` is what the raw setters take: the C pointer, or the
    body itself on the fallback.
    """

    def __init__(self) -> None:
        try:
            from pymunk._chipmunk_cffi import lib
        except ImportError:  # pragma: no cover - depends on pymunk's build
            lib = None
        self.lib = lib
        if lib is not None:
            self.raw_set_velocity = lib.cpBodySetVelocity
            self.raw_set_position = lib.cpBodySetPosition
        else:  # pragma: no cover
            self.raw_set_velocity = _fallback_set_velocity
            self.raw_set_position = _fallback_set_position

    def handle(self, body: pymunk.Body) -> object:
        return body._body if self.lib is not None else body

    def set_velocity(self, body: pymunk.Body, vx: float, vy: float) -> None:
        self.raw_set_velocity(self.handle(body), (vx, vy))

    def state(self, body: pymunk.Body) -> tuple[float, float, float, float]:
        if self.lib is not None:
            p = self.lib.cpBodyGetPosition(body._body)
            v = self.lib.cpBodyGetVelocity(body._body)
            return p.x, p.y, v.x, v.y
        p, v = body.position, body.velocity  # pragma: no cover
        return p.x, p.y, v.x, v.y  # pragma: no cover


def _fallback_set_velocity(body: pymunk.Body, v: tuple[float, float]) -> None:  # pragma: no cover
    body.velocity = v


def _fallback_set_position(body: pymunk.Body, p: tuple[float, float]) -> None:  # pragma: no cover
    body.position = p


class Motion(NamedTuple):
    """The constants of `World.move_robots`, as the native kinematics takes them."""

    dt: float
    max_turn: float  # the largest turn in one step
    step_length: float  # the distance a robot at full speed covers in one step
    x_limit: float  # the farthest a robot's centre goes from the long axis, and the short one
    y_limit: float
    min_gap2: float  # the squared distance two robots' centres keep
    corner_gap2: float  # and a robot's centre from a corner circle's centre
    corner_x: float  # the corner circle in the first quadrant
    corner_y: float
    window: float  # robots farther apart in x than this cannot overlap (a cheap first test)


_bodies = _Bodies()


_kinematics = load("teamplay.engine._kinematics")
_move_robots = None if _kinematics is None else _kinematics.move_robots


class World:
    """Positions, headings and the ball; `advance` moves everything by one step."""

    def __init__(self, rules: Rules, rng: np.random.Generator | None = None):
        self.rules = rules
        # draws the turn of each push (`push_turn`); a world that never turns one needs none
        self._rng = rng if rng is not None else np.random.default_rng(0)
        self.team_size = rules.team_size
        self.count = 2 * self.team_size
        # Robot i is side SIDES[i // team_size], player i % team_size: west first.
        self.x = [0.0] * self.count
        self.y = [0.0] * self.count
        self.heading = [0.0] * self.count
        self.speed = [0.0] * self.count
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.iterations = 10
        self._build_field()
        self.robot_bodies = []
        for _ in range(self.count):
            body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            shape = pymunk.Circle(body, rules.robot_radius)
            shape.elasticity = 1.0  # the rolling ball bounces off a robot as off a wall
            shape.friction = 0.0
            self.space.add(body, shape)
            self.robot_bodies.append(body)
        self._handles = [_bodies.handle(body) for body in self.robot_bodies]
        # each robot's velocity at its last move (the bodies themselves stay still in pymunk:
        # the ball rolls against the robots where they stood, then `_push` moves it): a robot
        # that did not move needs no position update
        self._velocity = [(0.0, 0.0)] * self.count
        self._contact = rules.robot_radius + rules.ball_radius
        self._start: tuple[list[float], list[float], list[float]] = ([], [], [0.0] * self.count)
        mass = 0.046
        self.ball = pymunk.Body(mass, pymunk.moment_for_circle(mass, 0, rules.ball_radius))
        ball_shape = pymunk.Circle(self.ball, rules.ball_radius)
        ball_shape.elasticity = 1.0
        ball_shape.friction = 0.0
        self.space.add(self.ball, ball_shape)
        self.ball_x = 0.0
        self.ball_y = 0.0
        self.ball_vx = 0.0
        self.ball_vy = 0.0
        # the four corner circles sit at (±x, ±y): the nearest is the one in the robot's quadrant
        self._corner = (abs(rules.corner_centre[0]), abs(rules.corner_centre[1]))
        self._x_limit = rules.half_length - rules.robot_radius
        self._y_limit = rules.half_width - rules.robot_radius
        # move_robots' constants, in the order the native kernel takes them; the last is the
        # crowding window: a robot whose x is farther than this from mine cannot overlap my new
        # spot (the margin keeps the cheap test on the safe side of the exact one's rounding)
        dt = rules.step
        self._motion = Motion(
            *(
                float(c)
                for c in (
                    dt,
                    rules.robot_turn_rate * dt,
                    rules.robot_speed * dt,
                    self._x_limit,
                    self._y_limit,
                    (2 * rules.robot_radius) ** 2,
                    (rules.corner_radius + rules.robot_radius) ** 2,
                    *self._corner,
                    2 * rules.robot_radius * (1.0 + 1e-6) + 1e-12,
                )
            )
        )

    def _build_field(self) -> None:
        """Walls are thick segments laid outside the lines, so a fast ball cannot tunnel."""
        r = self.rules
        hl, hw, hg, depth = r.half_length, r.half_width, r.goal_width / 2, r.goal_depth
        thick = 0.05
        static = self.space.static_body
        segments = [
            ((-hl - depth, hw + thick), (hl + depth, hw + thick)),  # north
            ((-hl - depth, -hw - thick), (hl + depth, -hw - thick)),  # south
        ]
        for sign in (-1.0, 1.0):
            line = sign * (hl + thick)
            back = sign * (hl + depth + thick)
            segments += [
                ((line, hg + thick), (line, hw + thick)),  # end line beside the mouth
                ((line, -hg - thick), (line, -hw - thick)),
                ((sign * hl, hg + thick), (back, hg + thick)),  # goal box sides
                ((sign * hl, -hg - thick), (back, -hg - thick)),
                ((back, -hg - thick), (back, hg + thick)),  # goal box back
            ]
        for a, b in segments:
            wall = pymunk.Segment(static, a, b, thick)
            wall.elasticity = 1.0
            wall.friction = 0.0
            self.space.add(wall)
        cx, cy = r.corner_centre
        for sx in (-1, 1):
            for sy in (-1, 1):
                corner = pymunk.Circle(static, r.corner_radius, (sx * cx, sy * cy))
                corner.elasticity = 1.0
                corner.friction = 0.0
                self.space.add(corner)

    # ----------------------------------------------------------------- placing

    def place_formation(self, kicking_side: str) -> None:
        """Robots to their kick-off or receiving spots, facing the opponents' goal."""
        for s, side in enumerate(SIDES):
            spots = self.rules.formation(side, kicking_off=(side == kicking_side))
            facing = 0.0 if side == "west" else math.pi
            for player, (x, y) in enumerate(spots):
                i = s * self.team_size + player
                self.x[i], self.y[i], self.heading[i], self.speed[i] = x, y, facing, 0.0
                body = self.robot_bodies[i]
                body.position = (x, y)
                body.velocity = (0.0, 0.0)
                self._velocity[i] = (0.0, 0.0)
        self.place_ball(0.0, 0.0)

    def place_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        self.ball_x, self.ball_y, self.ball_vx, self.ball_vy = x, y, vx, vy
        self.ball.position = (x, y)
        self.ball.velocity = (vx, vy)
        self.ball.angular_velocity = 0.0

    def place_robot(self, side: str, player: int, x: float, y: float, heading: float = 0.0) -> None:
        """Put a robot somewhere (scenarios, tests); the caller keeps robots apart."""
        i = SIDES.index(side) * self.team_size + player
        self.x[i], self.y[i], self.heading[i], self.speed[i] = x, y, wrap_angle(heading), 0.0
        self.robot_bodies[i].position = (x, y)
        self.robot_bodies[i].velocity = (0.0, 0.0)
        self._velocity[i] = (0.0, 0.0)

    def kick_ball(self, direction: float) -> None:
        speed = self.rules.kick_speed
        self.ball_vx = speed * math.cos(direction)
        self.ball_vy = speed * math.sin(direction)
        self.ball.velocity = (self.ball_vx, self.ball_vy)

    # ----------------------------------------------------------------- queries

    def can_kick(self, i: int) -> bool:
        """The ball's centre is within `kick_spot_radius` of the spot just ahead of robot i."""
        r = self.rules
        h = self.heading[i]
        spot_x = self.x[i] + r.kick_spot_distance * math.cos(h)
        spot_y = self.y[i] + r.kick_spot_distance * math.sin(h)
        dx = self.ball_x - spot_x
        dy = self.ball_y - spot_y
        return dx * dx + dy * dy <= r.kick_spot_radius**2

    # ----------------------------------------------------------------- stepping

    def move_robots(self, headings: list[float], speeds: list[float]) -> None:
        """Turn and move every robot in order (west 0..n, then east), SoccerBots style.

        The native kernel does exactly this (tests/engine/test_physics.py compares them); it
        leaves the step to the code below whenever an input is not a finite float.
        """
        self._start = (self.x[:], self.y[:], speeds)  # what `_push` needs of a cancelled move
        if _move_robots is not None and _move_robots(
            self.x,
            self.y,
            self.heading,
            self.speed,
            self._velocity,
            headings,
            speeds,
            self._motion,
        ):
            return
        self._move_robots(headings, speeds)

    def _move_robots(self, headings: list[float], speeds: list[float]) -> None:
        """World's own kinematics, which the native kernel does operation for operation."""
        motion = self._motion
        xs, ys, hs, moved = self.x, self.y, self.heading, self.speed
        velocity = self._velocity
        still = (0.0, 0.0)
        for i in range(self.count):
            h0 = hs[i]
            turn = wrap_angle(headings[i] - h0)
            turn = min(max(turn, -motion.max_turn), motion.max_turn)
            h = h0 + turn
            if h > math.pi:
                h -= TWO_PI
            elif h <= -math.pi:
                h += TWO_PI
            hs[i] = h
            x0, y0 = xs[i], ys[i]
            to = self._destination(i, h, speeds[i] * motion.step_length)
            if to is None:
                moved[i] = 0.0
                velocity[i] = still
                continue
            xs[i], ys[i] = nx, ny = to
            moved[i] = math.hypot(nx - x0, ny - y0) / motion.dt
            v = ((nx - x0) / motion.dt, (ny - y0) / motion.dt)
            velocity[i] = v

    def _destination(self, i: int, h: float, length: float) -> tuple[float, float] | None:
        """Where robot i goes moving `length` along `h`, walls clamping each axis; None when it
        stands still or the move would overlap another robot or a corner circle."""
        if length == 0.0:
            return None
        m = self._motion
        nx = self.x[i] + length * math.cos(h)
        ny = self.y[i] + length * math.sin(h)
        nx = m.x_limit if nx > m.x_limit else -m.x_limit if nx < -m.x_limit else nx
        ny = m.y_limit if ny > m.y_limit else -m.y_limit if ny < -m.y_limit else ny
        if (abs(nx) - m.corner_x) ** 2 + (abs(ny) - m.corner_y) ** 2 < m.corner_gap2:
            return None
        window, ys = m.window, self.y
        for j, xj in enumerate(self.x):
            dx = nx - xj
            if -window < dx < window and j != i and dx * dx + (ny - ys[j]) ** 2 < m.min_gap2:
                return None
        return nx, ny

    def advance(self) -> None:
        """Let pymunk roll the ball against walls, corners and the robots where they stood, then
        brake it (SoccerBots' order: a kicked ball's first step is at full kick speed); then put
        the robot bodies where the kinematics moved them, and push."""
        r = self.rules
        self.space.step(r.step)
        set_position, handles, velocity = _bodies.raw_set_position, self._handles, self._velocity
        still = (0.0, 0.0)
        xs, ys = self.x, self.y
        for i in range(self.count):
            # Our kinematics is the truth; overwrite pymunk's integration rounding (a still
            # robot's position p + 0·dt is already exact).
            if velocity[i] != still:
                set_position(handles[i], (xs[i], ys[i]))
        bx, by, vx, vy = _bodies.state(self.ball)
        speed = math.hypot(vx, vy)
        if speed > 0.0:
            slower = speed - r.ball_braking * r.step
            scale = slower / speed if slower > 0.0 else 0.0
            vx, vy = vx * scale, vy * scale
            _bodies.set_velocity(self.ball, vx, vy)
        bx, by, vx, vy = self._push(bx, by, vx, vy)
        bx, by, vx, vy = self._keep_ball_inside(bx, by, vx, vy)
        self.ball_x, self.ball_y, self.ball_vx, self.ball_vy = bx, by, vx, vy

    def _push(
        self, bx: float, by: float, vx: float, vy: float
    ) -> tuple[float, float, float, float]:
        """SoccerBots' push: each robot driving this step (west 0..n, then east; a later push
        wins) whose spot overlaps the ball puts it at contact distance along the line from that
        spot, with the robot's speed along that line: a ball it carries moves with it. The spot
        is where the robot went or, when another robot or a corner stopped it, where it was
        going (walls clamped): a blocked robot still shoves the ball, as in SoccerBots."""
        contact, xs, ys, moved, hs = self._contact, self.x, self.y, self.speed, self.heading
        from_x, from_y, commanded = self._start
        m = self._motion
        pushed = False
        for i in range(self.count):
            c = commanded[i]
            if not c > 0.0:
                continue
            speed = moved[i]
            px, py = xs[i], ys[i]
            if speed == 0.0:  # stopped by a robot or a corner: the spot it was going to
                length = (c if c < 1.0 else 1.0) * m.step_length
                px = from_x[i] + length * math.cos(hs[i])
                py = from_y[i] + length * math.sin(hs[i])
                px = m.x_limit if px > m.x_limit else -m.x_limit if px < -m.x_limit else px
                py = m.y_limit if py > m.y_limit else -m.y_limit if py < -m.y_limit else py
                speed = math.hypot(px - from_x[i], py - from_y[i]) / m.dt
                if speed == 0.0:
                    continue
            dx, dy = bx - px, by - py
            d2 = dx * dx + dy * dy
            if d2 >= contact * contact or d2 == 0.0:
                continue
            d = math.sqrt(d2)
            ux, uy = dx / d, dy / d
            bx, by = px + contact * ux, py + contact * uy
            vx, vy = speed * ux, speed * uy
            pushed = True
        if pushed:
            turn = self.rules.push_turn
            if turn > 0.0:  # SoccerBots' noisy ball turns every push counter-clockwise
                a = self._rng.uniform(0.0, turn)
                c, s = math.cos(a), math.sin(a)
                vx, vy = vx * c - vy * s, vx * s + vy * c
            self.ball.position = (bx, by)
            self.ball.velocity = (vx, vy)
        return bx, by, vx, vy

    def _keep_ball_inside(
        self, bx: float, by: float, vx: float, vy: float
    ) -> tuple[float, float, float, float]:
        """A ball squeezed between a robot and a wall can be forced through it: put it back."""
        r = self.rules
        limit_y = r.half_width - r.ball_radius
        limit_x = r.half_length - r.ball_radius
        in_mouth = abs(by) < r.goal_width / 2
        changed = False
        if by > limit_y:
            by, vy, changed = limit_y, -abs(vy), True
        elif by < -limit_y:
            by, vy, changed = -limit_y, abs(vy), True
        if not in_mouth:
            if bx > limit_x:
                bx, vx, changed = limit_x, -abs(vx), True
            elif bx < -limit_x:
                bx, vx, changed = -limit_x, abs(vx), True
        else:
            back = r.half_length + r.goal_depth
            if abs(bx) > back:
                bx, vx, changed = math.copysign(back - r.ball_radius, bx), 0.0, True
        if changed:
            self.ball.position = (bx, by)
            self.ball.velocity = (vx, vy)
        return bx, by, vx, vy
