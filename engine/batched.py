"""The batched world: B matches' robots and balls, stepped at once as arrays (docs/batched.md).

`BatchedWorld` is `World` (engine/world.py) over a batch: every state is an array with the
matches on its first axis, (B,) for the ball, (B, robots) for the robots, and each step is a
fixed sequence of array operations written against the Python array API standard (through
array-api-compat), so the same code runs on numpy, the default, and on any namespace that
follows the standard. The robots move in World's order, west 0..n then east, one robot a
column at a time (a robot's move sees the ones before it already moved), as SoccerBots and the
native kernel do; the ball rolls, bounces, brakes, is pushed and is kept inside as World does.

The reference rolls the ball with pymunk; here `_roll` does what chipmunk's step does for one
dynamic circle among static shapes: move it along its velocity, find the walls, goal-box walls,
corner circles and robots (where they stood before this step's move) it overlaps, and run
chipmunk's sequential-impulse solver on those contacts, its cached impulses and their
persistence over three steps included. With one contact (nearly every bounce) that is
chipmunk's arithmetic; with two or more at once the order chipmunk solves them in comes from
its bounding-box tree's history and is not reproduced: docs/batched.md measures what follows.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import array_api_compat
import numpy

from teamplay.util.angles import wrap_angle

from .rules import SIDES, Rules

Array = Any  # an array of the namespace the world was made with

BALL_MASS = 0.046  # as World's ball body
ITERATIONS = 10  # World's `space.iterations`
SLOP = float(numpy.float32(0.1))  # pymunk's default collision slop, a single-precision 0.1
BIAS = math.pow(1.0 - 0.1, 60.0)  # and its default collision bias
PERSISTENCE = 3  # steps a contact's impulse is remembered after it ends (chipmunk's default)
WALL_THICKNESS = 0.05  # the walls' radius, as World._build_field lays them
NEVER = 1 << 20  # a contact's age before it has ever touched


def default_namespace() -> Any:
    """The array namespace a batched world uses unless given one: numpy, array-API compatible."""
    return array_api_compat.array_namespace(numpy.zeros(1))


def segments(rules: Rules) -> list[tuple[float, float, float, float]]:
    """The walls as World._build_field lays them, in its order: (ax, ay, bx, by)."""
    hl, hw, hg, depth = rules.half_length, rules.half_width, rules.goal_width / 2, rules.goal_depth
    thick = WALL_THICKNESS
    out = [
        (-hl - depth, hw + thick, hl + depth, hw + thick),
        (-hl - depth, -hw - thick, hl + depth, -hw - thick),
    ]
    for sign in (-1.0, 1.0):
        line = sign * (hl + thick)
        back = sign * (hl + depth + thick)
        out += [
            (line, hg + thick, line, hw + thick),
            (line, -hg - thick, line, -hw - thick),
            (sign * hl, hg + thick, back, hg + thick),
            (sign * hl, -hg - thick, back, -hg - thick),
            (back, -hg - thick, back, hg + thick),
        ]
    return out


def corners(rules: Rules) -> list[tuple[float, float]]:
    cx, cy = rules.corner_centre
    return [(sx * cx, sy * cy) for sx in (-1, 1) for sy in (-1, 1)]


def static_order(rules: Rules) -> list[int]:
    """The walls and corners (indexed as `segments` then `corners` list them) in the order
    chipmunk's static bounding-box tree visits them for World's field: the order it finds a
    moving ball's contacts with them in, so the order its solver takes them in."""
    import pymunk

    from .world import World

    world = World(rules)
    fixed = pymunk.Body.STATIC
    static = [s for s in world.space.shapes if s.body is not None and s.body.body_type == fixed]
    index = {id(shape): k for k, shape in enumerate(static)}
    everything = pymunk.BB(-math.inf, -math.inf, math.inf, math.inf)
    found = world.space.bb_query(everything, pymunk.ShapeFilter())
    return [index[id(shape)] for shape in found if id(shape) in index]


class BatchedWorld:
    """B matches' positions, headings and balls; `move_robots` then `advance` is one step.

    Robot i of a match is side SIDES[i // team_size], player i % team_size, as in World. The
    state is public and replaced (never written into) by each step: x, y, heading, speed
    (B, robots); ball_x, ball_y, ball_vx, ball_vy (B,). `rngs` are the matches' physics
    generators (the push turn draws from them), one per match, as Match gives World its own.
    """

    def __init__(
        self,
        rules: Rules,
        batch: int,
        rngs: Sequence[numpy.random.Generator] | None = None,
        xp: Any = None,
    ) -> None:
        if batch < 1:
            raise ValueError(f"a batch holds at least one match, got {batch}")
        self.rules = rules
        self.xp = xp = default_namespace() if xp is None else xp
        self.batch = batch
        self.team_size = n = rules.team_size
        self.count = 2 * n
        self._rngs = list(rngs) if rngs is not None else [numpy.random.default_rng(0)] * batch
        if len(self._rngs) != batch:
            raise ValueError(f"{len(self._rngs)} generators for a batch of {batch}")
        f64 = xp.float64
        shape = (batch, self.count)
        self.x = xp.zeros(shape, dtype=f64)
        self.y = xp.zeros(shape, dtype=f64)
        self.heading = xp.zeros(shape, dtype=f64)
        self.speed = xp.zeros(shape, dtype=f64)
        self.ball_x = xp.zeros((batch,), dtype=f64)
        self.ball_y = xp.zeros((batch,), dtype=f64)
        self.ball_vx = xp.zeros((batch,), dtype=f64)
        self.ball_vy = xp.zeros((batch,), dtype=f64)
        # the ball's bias velocity (chipmunk's push out of a deep overlap, spent next step)
        self._bias_x = xp.zeros((batch,), dtype=f64)
        self._bias_y = xp.zeros((batch,), dtype=f64)
        # where each robot stood before this step's move and the speed it was commanded
        self._from = (self.x, self.y, self.speed)
        self._columns = xp.arange(self.count)
        self._column = [(self._columns == i)[None, :] for i in range(self.count)]
        self._off_diagonal = (self._columns[:, None] != self._columns[None, :])[None, :, :]
        self._constants(rules)
        shapes = self._segments[0].shape[0] + self._circle_r.shape[0]
        # per (match, shape): steps since the ball last touched it, and that contact's impulse
        self._age = xp.full((batch, shapes), NEVER, dtype=xp.int64)
        self._impulse = xp.zeros((batch, shapes), dtype=f64)
        self._stepped = False  # chipmunk's first step applies no cached impulse
        # the ball's leaf in chipmunk's tree: its fattened box, redone when the ball leaves it
        self._leaf = [xp.full((batch,), math.inf, dtype=f64) for _ in range(2)] + [
            xp.full((batch,), -math.inf, dtype=f64) for _ in range(2)
        ]

    def _constants(self, rules: Rules) -> None:
        xp = self.xp
        dt = rules.step
        self.dt = dt
        self.max_turn = rules.robot_turn_rate * dt
        self.step_length = rules.robot_speed * dt
        self.x_limit = rules.half_length - rules.robot_radius
        self.y_limit = rules.half_width - rules.robot_radius
        self.min_gap2 = (2 * rules.robot_radius) ** 2
        self.corner_gap2 = (rules.corner_radius + rules.robot_radius) ** 2
        self.corner = (abs(rules.corner_centre[0]), abs(rules.corner_centre[1]))
        self.window = 2 * rules.robot_radius * (1.0 + 1e-6) + 1e-12
        self.contact = rules.robot_radius + rules.ball_radius
        self.m_inv = 1.0 / BALL_MASS
        self.n_mass = 1.0 / (self.m_inv + 0.0)
        self.bias_coef = 1.0 - math.pow(BIAS, dt)
        walls = segments(rules)
        self._segments = tuple(
            xp.asarray([w[k] for w in walls], dtype=xp.float64) for k in range(4)
        )
        ax, ay, bx, by = self._segments
        dx, dy = bx - ax, by - ay
        length = xp.sqrt(dx * dx + dy * dy)
        self._seg_delta = (dx, dy, dx * dx + dy * dy)
        self._seg_normal = (dy / length, -dx / length)  # chipmunk's segment normal
        spots = corners(rules)
        self._corner_xy = (
            xp.asarray([c[0] for c in spots], dtype=xp.float64),
            xp.asarray([c[1] for c in spots], dtype=xp.float64),
        )
        radii = [rules.corner_radius] * len(spots) + [rules.robot_radius] * self.count
        self._circle_r = xp.asarray(radii, dtype=xp.float64)
        batch, walls_n, circles_n = self.batch, len(walls), len(radii)
        self._corner_x = xp.broadcast_to(self._corner_xy[0][None, :], (batch, len(spots)))
        self._corner_y = xp.broadcast_to(self._corner_xy[1][None, :], (batch, len(spots)))
        # per shape: the centre distance that touches the ball, and the normal chipmunk takes
        # for a ball centred on the shape (a segment's own normal, a circle's (1, 0))
        self._reach = (
            xp.concat(
                [
                    xp.full((walls_n,), rules.ball_radius + WALL_THICKNESS, dtype=xp.float64),
                    rules.ball_radius + self._circle_r,
                ]
            )[None, :],
            xp.concat([self._seg_normal[0], xp.ones((circles_n,), dtype=xp.float64)])[None, :],
            xp.concat([self._seg_normal[1], xp.zeros((circles_n,), dtype=xp.float64)])[None, :],
        )
        # the solver's order: a ball whose leaf was redone this step meets the static shapes
        # in the tree's order, one whose leaf stood in the reverse (its cached pairs, newest
        # first); the robots after them, by index (chipmunk's order there is the dynamic tree's)
        visited = static_order(rules)
        statics = len(visited)
        forward = [0] * statics
        for rank, shape in enumerate(visited):
            forward[shape] = rank
        robots = [statics + i for i in range(self.count)]
        self._rank_forward = xp.asarray(forward + robots, dtype=xp.int64)
        self._rank_reverse = xp.asarray([statics - 1 - r for r in forward] + robots)

    # ----------------------------------------------------------------- placing

    def _set(self, name: str, mask: Array, value: Array) -> None:
        setattr(self, name, self.xp.where(mask, value, getattr(self, name)))

    def _robot_mask(self, matches: Array, robot: int) -> Array:
        """(B, robots): True at `robot` of the matches `matches` (a (B,) mask) names."""
        return matches[:, None] & (self._columns == robot)[None, :]

    def place_formation(self, kicking_side: str, matches: Array = None) -> None:
        """Robots of the `matches` mask (every match by default) to their kick-off or receiving
        spots, facing the opponents' goal; the ball to the centre spot (World.place_formation)."""
        xp = self.xp
        every = xp.ones((self.batch,), dtype=xp.bool)
        west_kicks = every if kicking_side == "west" else ~every
        self.formation(west_kicks, every if matches is None else matches)

    def formation(self, west_kicks: Array, matches: Array) -> None:
        """`place_formation` with the kicking side per match: `west_kicks` (B,), for the
        matches of the `matches` mask."""
        xp, n = self.xp, self.team_size
        spots = {}
        for kicking in (True, False):
            table = self.rules.formation("west", kicking), self.rules.formation("east", kicking)
            spots[kicking] = [table[i // n][i % n] for i in range(self.count)]
        # robot i's team kicks off when its side is the kicking one
        west = (self._columns < n)[None, :]
        kicks = xp.where(west, west_kicks[:, None], ~west_kicks[:, None])
        rows = matches[:, None]
        for k, axis in ((0, "x"), (1, "y")):
            on = xp.asarray([spots[True][i][k] for i in range(self.count)], dtype=xp.float64)
            off = xp.asarray([spots[False][i][k] for i in range(self.count)], dtype=xp.float64)
            self._set(axis, rows, xp.where(kicks, on[None, :], off[None, :]))
        facing = xp.asarray([0.0 if i < n else math.pi for i in range(self.count)])
        self._set("heading", rows, xp.broadcast_to(facing[None, :], self.x.shape))
        self._set("speed", rows, 0.0)
        self.place_ball(0.0, 0.0, matches=matches)

    def place_ball(
        self, x: Any, y: Any, vx: Any = 0.0, vy: Any = 0.0, matches: Array = None
    ) -> None:
        """The ball of every match (or of the `matches` mask) to (x, y) rolling at (vx, vy):
        numbers, or (B,) arrays."""
        xp = self.xp
        mask = xp.ones((self.batch,), dtype=xp.bool) if matches is None else matches
        for name, value in (("ball_x", x), ("ball_y", y), ("ball_vx", vx), ("ball_vy", vy)):
            self._set(name, mask, xp.asarray(value, dtype=xp.float64))

    def place_robot(
        self, match: int, side: str, player: int, x: float, y: float, heading: float = 0.0
    ) -> None:
        """One robot of one match somewhere (scenarios, tests, the free ball's clearing)."""
        xp = self.xp
        i = SIDES.index(side) * self.team_size + player
        one = self._robot_mask(xp.arange(self.batch) == match, i)
        wrapped = wrap_angle(heading)
        for name, value in (("x", x), ("y", y), ("heading", wrapped), ("speed", 0.0)):
            self._set(name, one, value)

    def kick_ball(self, direction: Array, matches: Array) -> None:
        """The ball of each match in the `matches` mask leaves at kick speed along `direction`
        (B,)."""
        xp, speed = self.xp, self.rules.kick_speed
        self._set("ball_vx", matches, speed * xp.cos(direction))
        self._set("ball_vy", matches, speed * xp.sin(direction))

    # ----------------------------------------------------------------- queries

    def can_kick(self) -> Array:
        """(B, robots): the ball's centre within `kick_spot_radius` of the spot ahead."""
        xp, r = self.xp, self.rules
        d = r.kick_spot_distance
        kx = self.ball_x[:, None] - (self.x + d * xp.cos(self.heading))
        ky = self.ball_y[:, None] - (self.y + d * xp.sin(self.heading))
        return kx * kx + ky * ky <= r.kick_spot_radius**2

    # ----------------------------------------------------------------- stepping

    def move_robots(self, headings: Array, speeds: Array) -> None:
        """Turn and move every robot, west 0..n then east (World.move_robots): `headings` and
        `speeds` (B, robots), speeds already in [0, 1] and headings finite (the match's
        commands are, BatchedMatches.commands). A robot's turn and the spot it heads for are
        its own; only whether another robot blocks it depends on the order, so that alone
        goes robot by robot."""
        xp = self.xp
        self._from = (self.x, self.y, speeds)
        two_pi = 2 * math.pi
        x0, y0, h0 = self.x, self.y, self.heading
        turn = _clip(xp, _wrap(xp, headings - h0), self.max_turn)
        h = h0 + turn
        h = xp.where(h > math.pi, h - two_pi, xp.where(h <= -math.pi, h + two_pi, h))
        length = speeds * self.step_length
        nx = _clip(xp, x0 + length * xp.cos(h), self.x_limit)
        ny = _clip(xp, y0 + length * xp.sin(h), self.y_limit)
        mx, my = self.corner
        cx, cy = xp.abs(nx) - mx, xp.abs(ny) - my
        blocked = (length == 0.0) | (cx * cx + cy * cy < self.corner_gap2)
        # robot i's spot against robot j where j stood and where j is going: which one j is
        # at when i's turn comes is all the order decides
        against_start = self._overlaps(nx, ny, x0, y0)
        against_spot = self._overlaps(nx, ny, nx, ny)
        moving = xp.zeros(blocked.shape, dtype=xp.bool)
        for i in range(self.count):
            crowded = xp.where(moving, against_spot[:, i, :], against_start[:, i, :])
            go = ~(blocked[:, i] | xp.any(crowded, axis=1))
            moving = moving | (go[:, None] & self._column[i])
        x = xp.where(moving, nx, x0)
        y = xp.where(moving, ny, y0)
        self.heading = h
        self.speed = xp.where(moving, xp.hypot(nx - x0, ny - y0) / self.dt, 0.0)
        self.x, self.y = x, y

    def _overlaps(self, nx: Array, ny: Array, ox: Array, oy: Array) -> Array:
        """(B, i, j): robot i at (nx, ny) would overlap robot j at (ox, oy), j ≠ i (World's
        test: the cheap window on x first, then the squared distance)."""
        xp = self.xp
        dx = nx[:, :, None] - ox[:, None, :]
        dy = ny[:, :, None] - oy[:, None, :]
        near = (xp.abs(dx) < self.window) & self._off_diagonal
        return near & (dx * dx + dy * dy < self.min_gap2)

    def advance(self) -> None:
        """The ball rolls against walls, corners and the robots where they stood (`_roll`),
        brakes, is pushed by the robots driving into it and is kept inside (World.advance)."""
        xp, r = self.xp, self.rules
        bx, by, vx, vy = self._roll()
        speed = xp.hypot(vx, vy)
        slower = speed - r.ball_braking * r.step
        moving = speed > 0.0
        scale = xp.where(slower > 0.0, slower / xp.where(moving, speed, 1.0), 0.0)
        vx = xp.where(moving, vx * scale, vx)
        vy = xp.where(moving, vy * scale, vy)
        bx, by, vx, vy = self._push(bx, by, vx, vy)
        self.ball_x, self.ball_y, self.ball_vx, self.ball_vy = self._keep_inside(bx, by, vx, vy)

    def _push(self, bx: Array, by: Array, vx: Array, vy: Array) -> tuple[Array, ...]:
        """SoccerBots' push, robot by robot in World's order (World._push): each robot's spot
        and speed are its own; where the ball is when its turn comes is what the order does."""
        xp = self.xp
        from_x, from_y, commanded = self._from
        contact = self.contact
        h, speed = self.heading, self.speed
        stopped = speed == 0.0
        # stopped by a robot or a corner: the spot it was going to, walls clamped
        length = xp.minimum(commanded, 1.0) * self.step_length
        sx = _clip(xp, from_x + length * xp.cos(h), self.x_limit)
        sy = _clip(xp, from_y + length * xp.sin(h), self.y_limit)
        px = xp.where(stopped, sx, self.x)
        py = xp.where(stopped, sy, self.y)
        speed = xp.where(stopped, xp.hypot(sx - from_x, sy - from_y) / self.dt, speed)
        driving = (commanded > 0.0) & (speed != 0.0)
        pushed = xp.zeros((self.batch,), dtype=xp.bool)
        reach2 = contact * contact
        for i in range(self.count):
            dx, dy = bx - px[:, i], by - py[:, i]
            d2 = dx * dx + dy * dy
            hit = driving[:, i] & (d2 < reach2) & (d2 != 0.0)
            if not bool(xp.any(hit)):
                continue
            d = xp.sqrt(xp.where(hit, d2, 1.0))
            ux, uy = dx / d, dy / d
            bx = xp.where(hit, px[:, i] + contact * ux, bx)
            by = xp.where(hit, py[:, i] + contact * uy, by)
            vx = xp.where(hit, speed[:, i] * ux, vx)
            vy = xp.where(hit, speed[:, i] * uy, vy)
            pushed = pushed | hit
        turn = self.rules.push_turn
        if turn > 0.0 and bool(xp.any(pushed)):
            # SoccerBots' noisy ball: each pushed match draws its turn from its own generator
            flags = numpy.asarray(pushed)
            angles = numpy.zeros(self.batch)
            for b in numpy.flatnonzero(flags):
                angles[b] = self._rngs[b].uniform(0.0, turn)
            a = xp.asarray(angles, dtype=xp.float64)
            c, s = xp.cos(a), xp.sin(a)
            vx, vy = (
                xp.where(pushed, vx * c - vy * s, vx),
                xp.where(pushed, vx * s + vy * c, vy),
            )
        return bx, by, vx, vy

    def _keep_inside(self, bx: Array, by: Array, vx: Array, vy: Array) -> tuple[Array, ...]:
        """A ball forced through a wall is put back (World._keep_ball_inside)."""
        xp, r = self.xp, self.rules
        limit_y = r.half_width - r.ball_radius
        limit_x = r.half_length - r.ball_radius
        in_mouth = xp.abs(by) < r.goal_width / 2
        north, south = by > limit_y, by < -limit_y
        by = xp.where(north, limit_y, xp.where(south, -limit_y, by))
        vy = xp.where(north, -xp.abs(vy), xp.where(south, xp.abs(vy), vy))
        east = ~in_mouth & (bx > limit_x)
        west = ~in_mouth & (bx < -limit_x)
        bx_in = xp.where(east, limit_x, xp.where(west, -limit_x, bx))
        vx_in = xp.where(east, -xp.abs(vx), xp.where(west, xp.abs(vx), vx))
        back = r.half_length + r.goal_depth
        behind = in_mouth & (xp.abs(bx) > back)
        bx = xp.where(behind, xp.copysign(xp.asarray(back - r.ball_radius), bx), bx_in)
        vx = xp.where(behind, 0.0, vx_in)
        return bx, by, vx, vy

    # ----------------------------------------------------------------- the ball's roll

    def _contacts(self, bx: Array, by: Array, rx: Array, ry: Array) -> tuple[Array, ...]:
        """Every (match, shape) the ball overlaps, shapes in World's order of adding them
        (walls, corners, robots at (rx, ry)): the mask, the normal from the ball toward the
        shape, and the overlap's depth (chipmunk's CircleToSegment and CircleToCircle)."""
        xp = self.xp
        ax, ay, _, _ = self._segments
        sdx, sdy, slen2 = self._seg_delta
        cx, cy = bx[:, None], by[:, None]
        t = xp.maximum(xp.minimum((sdx * (cx - ax) + sdy * (cy - ay)) / slen2, 1.0), 0.0)
        dx = xp.concat([(ax + sdx * t) - cx, self._corner_x - cx, rx - cx], axis=1)
        dy = xp.concat([(ay + sdy * t) - cy, self._corner_y - cy, ry - cy], axis=1)
        reach, fallback_x, fallback_y = self._reach
        d2 = dx * dx + dy * dy
        touching = d2 < reach * reach
        dist = xp.sqrt(d2)
        apart = dist > 0.0
        inverse = 1.0 / xp.where(apart, dist, 1.0)
        nx = xp.where(apart, dx * inverse, fallback_x)
        ny = xp.where(apart, dy * inverse, fallback_y)
        return touching, nx, ny, dist - reach

    def _redo_leaf(self, bx: Array, by: Array) -> Array:
        """(B,): whether the ball's box left its leaf's fattened box this step, which chipmunk
        then refits (cpBBTree's LeafUpdate and GetBB: 10% of the box, or a tenth of a second's
        travel, on each side)."""
        xp, r = self.xp, self.rules.ball_radius
        left, bottom, right, top = self._leaf
        box = (bx - r, by - r, bx + r, by + r)
        inside = (left <= box[0]) & (right >= box[2]) & (bottom <= box[1]) & (top >= box[3])
        redo = ~inside
        mx, my = (box[2] - box[0]) * 0.1, (box[3] - box[1]) * 0.1
        vx, vy = self.ball_vx * 0.1, self.ball_vy * 0.1
        fat = (
            box[0] + xp.minimum(-mx, vx),
            box[1] + xp.minimum(-my, vy),
            box[2] + xp.maximum(mx, vx),
            box[3] + xp.maximum(my, vy),
        )
        self._leaf = [xp.where(redo, f, old) for f, old in zip(fat, self._leaf)]
        return redo

    def _roll(self) -> tuple[Array, Array, Array, Array]:
        """One chipmunk step of the ball: integrate its position, collide, solve (docs/batched.md
        says which parts of chipmunk this is and which it is not)."""
        xp, dt = self.xp, self.dt
        bx = self.ball_x + (self.ball_vx + self._bias_x) * dt
        by = self.ball_y + (self.ball_vy + self._bias_y) * dt
        vx, vy = self.ball_vx, self.ball_vy
        zero = xp.zeros((self.batch,), dtype=xp.float64)
        rx, ry, _ = self._from
        touching, nx, ny, depth = self._contacts(bx, by, rx, ry)
        age = xp.minimum(self._age + 1, NEVER)
        warm = touching & (age == 1) & self._stepped
        remembered = touching & (age <= PERSISTENCE)
        impulse = xp.where(remembered, self._impulse, 0.0)
        self._stepped = True
        count = xp.sum(xp.astype(touching, xp.int64), axis=1)
        most = int(xp.max(count))
        if most == 0:
            self._redo_leaf(bx, by)
            self._age = age
            self._bias_x, self._bias_y = zero, zero
            return bx, by, vx, vy
        # the contacts of each match first, in the solver's order: (B, most) slots
        redone = self._redo_leaf(bx, by)
        rank = xp.where(redone[:, None], self._rank_forward, self._rank_reverse)
        order = xp.argsort(xp.where(touching, rank, NEVER), axis=1, stable=True)

        def take(a: Array) -> Array:
            return xp.take_along_axis(a, order[:, :most], axis=1)

        valid, snx, sny = take(touching), take(nx), take(ny)
        jn, sdepth, swarm = take(impulse), take(depth), take(warm)
        bias = -self.bias_coef * xp.minimum(0.0, sdepth + SLOP) / dt
        bounce = -(vx[:, None] * snx + vy[:, None] * sny)  # the normal relative velocity, e = 1
        m_inv, n_mass = self.m_inv, self.n_mass
        for k in range(most):  # cached impulses of contacts that went on from the last step
            j = xp.where(swarm[:, k], jn[:, k], 0.0)
            vx = xp.where(swarm[:, k], vx - (snx[:, k] * j) * m_inv, vx)
            vy = xp.where(swarm[:, k], vy - (sny[:, k] * j) * m_inv, vy)
        ubx, uby = zero, zero
        columns = [jn[:, k] for k in range(most)]
        biases = [zero] * most
        # no contact deep enough for chipmunk's bias (past the slop): its bias impulses are all
        # exactly 0, and leaving them out changes no bit
        deep = bool(xp.any(bias != 0.0))
        for _ in range(ITERATIONS):
            for k in range(most):
                on, ux, uy = valid[:, k], snx[:, k], sny[:, k]
                if deep:
                    vbn = -(ubx * ux + uby * uy)
                    old_b = biases[k]
                    push = xp.maximum(old_b + (bias[:, k] - vbn) * n_mass, 0.0)
                    new_b = xp.where(on, push, old_b)
                    db = new_b - old_b
                    biases[k] = new_b
                    ubx, uby = ubx - (ux * db) * m_inv, uby - (uy * db) * m_inv
                vrn = -(vx * ux + vy * uy)
                old = columns[k]
                new = xp.where(on, xp.maximum(old + -(bounce[:, k] + vrn) * n_mass, 0.0), old)
                dj = new - old
                columns[k] = new
                vx = xp.where(on, vx - (ux * dj) * m_inv, vx)
                vy = xp.where(on, vy - (uy * dj) * m_inv, vy)
        # back to shape order: slot k of a match holds the shape order[:, k]
        shapes = self._impulse.shape[1]
        rest = xp.zeros((self.batch, shapes - most), dtype=xp.float64)
        solved = xp.concat([xp.stack(columns, axis=1), rest], axis=1)
        by_shape = xp.take_along_axis(solved, xp.argsort(order, axis=1), axis=1)
        self._impulse = xp.where(touching, by_shape, self._impulse)
        self._age = xp.where(touching, 0, age)
        self._bias_x, self._bias_y = ubx, uby
        return bx, by, vx, vy


def _clip(xp: Any, value: Array, limit: float) -> Array:
    """`value` held within ±`limit`, as the reference's min(max(...)) holds it."""
    return xp.minimum(xp.maximum(value, -limit), limit)


def _wrap(xp: Any, angle: Array) -> Array:
    """`angle` wrapped to (-π, π], as util.angles.wrap_angle (numpy's remainder is the C
    library's fmod moved into [0, 2π), the same bits as the reference's fmod and add)."""
    two_pi = 2 * math.pi
    a = xp.remainder(angle + math.pi, two_pi)
    a = xp.where(a <= 0.0, a + two_pi, a)
    return a - math.pi
