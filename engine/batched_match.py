"""B matches stepped at once: sense, commands in, kick, move, referee (engine/match.py's step
over a batch). Commands come in as arrays (B × robots: heading, speed, kick); state, percepts
and what happened go out as arrays (docs/batched.md).

Each match has the random streams Match gives a match of its seed (one SeedSequence spawned
into physics, sensing, radio and the two teams' streams), drawn in the same order, so a match's
noise and its result do not depend on the batch it is in nor on the batch's size.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy

from teamplay.util.errors import MatchFileError

from .batched import Array, BatchedWorld
from .batched_referee import BatchedReferee, Judged
from .protocol import Event
from .rules import FAULT_AT, SIDES, Fault, Rules, validate_rules
from .sensing import NOISE_BLOCK

NEVER_STEP = 1 << 62  # a fault that never strikes


class Percepts(NamedTuple):
    """What every robot of every match senses at one step: the state the last step left."""

    x: Array  # (B, robots) its own pose, exact
    y: Array
    heading: Array
    to_x: Array  # (B, robots, robots + 1): robot i's noisy vector to robot j, the ball last
    to_y: Array
    can_kick: Array  # (B, robots) the ball in its kick spot (exact)
    awake: Array  # (B, robots) False for a robot that has stopped
    score: Array  # (B, 2) goals (west, east)
    just_scored: Array  # (B, 2) +1 / -1 for one step after a goal


class StepEvents(NamedTuple):
    """What happened in one step of every match."""

    kicked: Array  # (B, robots) the robots whose kick went off
    stopped: Array  # (B, robots) a `stop` fault struck this step
    muted: Array  # (B, robots) a `mute` fault struck this step
    judged: Judged  # goals, passes, free balls, the shot clock


class BatchedMatches:
    """B matches on one set of rules; match b plays with `seeds[b]` and `faults[b]`.

    `start()` places every match's kick-off formation (`scenario(world)` may then set up a
    situation), `sense()` gives this step's percepts, `step(heading, speed, kick)` plays it.
    `world` holds the state (engine/batched.py); `referee.score` the goals."""

    def __init__(
        self,
        rules: Rules,
        seeds: Sequence[int],
        faults: Sequence[Sequence[Fault]] | None = None,
        xp: Any = None,
    ) -> None:
        validate_rules(rules)
        for seed in seeds:
            if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
                raise ValueError(f"seed must be a whole number, 0 or more; got {seed!r}")
        self.rules = rules
        self.seeds = list(seeds)
        batch = len(self.seeds)
        streams = [numpy.random.SeedSequence(seed).spawn(5) for seed in self.seeds]
        self.physics_rngs = [numpy.random.default_rng(s[0]) for s in streams]
        self.sense_rngs = [numpy.random.default_rng(s[1]) for s in streams]
        self.radio_rngs = [numpy.random.default_rng(s[2]) for s in streams]
        # each team's own stream, as Match hands it to the team's controllers
        self.team_rngs = [
            (numpy.random.default_rng(s[3]), numpy.random.default_rng(s[4])) for s in streams
        ]
        self.world = BatchedWorld(rules, batch, self.physics_rngs, xp)
        self.xp = xp = self.world.xp
        self.referee = BatchedReferee(rules, self.world)
        self.batch, self.count = batch, self.world.count
        self._faults(faults or [()] * batch)
        self.k = xp.zeros((batch,), dtype=xp.int64)
        self.just_scored = xp.zeros((batch, 2), dtype=xp.int64)
        self._block: Array = None
        self._at = NOISE_BLOCK
        self._percepts: Percepts | None = None
        self._faulted = xp.zeros((batch, self.count), dtype=xp.bool)
        self._silent = xp.zeros((batch, self.count), dtype=xp.bool)
        self._columns = xp.arange(self.count)

    def _faults(self, faults: Sequence[Sequence[Fault]]) -> None:
        if len(faults) != self.batch:
            raise ValueError(f"{len(faults)} fault lists for {self.batch} matches")
        n, dt = self.rules.team_size, self.rules.step
        stop = numpy.full((self.batch, self.count), NEVER_STEP, dtype=numpy.int64)
        mute = stop.copy()
        for b, listed in enumerate(faults):
            for fault in listed:
                problem = FAULT_AT.problem(fault.at)
                if problem is not None:
                    raise MatchFileError(f"fault `at` {problem}")
                i = (0 if fault.team == "home" else n) + fault.player
                step = math.ceil(fault.at / dt - 1e-9)
                target = stop if fault.kind == "stop" else mute
                target[b, i] = min(target[b, i], step)
        self._stop_at = self.xp.asarray(stop)
        self._mute_at = self.xp.asarray(mute)

    @property
    def over(self) -> bool:
        return bool(self.xp.all(self.k >= self.rules.steps))

    def start(self, scenario: Callable[[BatchedWorld], None] | None = None) -> None:
        """Every match's kick-off formation, then the scenario's set-up when given."""
        self.world.place_formation(self.rules.first_kickoff)
        if scenario is not None:
            scenario(self.world)
        self.referee.start(self.world)

    # ------------------------------------------------------------------ sensing

    def _noise(self) -> tuple[Array, Array]:
        """This step's sensing noise of every match, drawn as Senses draws it."""
        xp = self.xp
        shape = (self.batch, self.count, self.count + 1)
        if not self.rules.noise > 0.0:
            zero = xp.zeros(shape, dtype=xp.float64)
            return zero, zero
        if self._at == NOISE_BLOCK:
            # Senses' block of each match, its normal(0, σ) drawn as σ times standard normals
            # (numpy's normal is loc + scale * the standard normal: the same bits)
            drawn = numpy.empty((self.batch, NOISE_BLOCK, self.count, self.count + 1, 2))
            for b, rng in enumerate(self.sense_rngs):
                rng.standard_normal(out=drawn[b])
            drawn *= self.rules.noise
            self._block = xp.asarray(drawn)
            self._at = 0
        at = self._at
        self._at += 1
        return self._block[:, at, ..., 0], self._block[:, at, ..., 1]

    def sense(self) -> Percepts:
        """This step's percepts of every robot of every match (Senses.percepts)."""
        if self._percepts is not None:
            return self._percepts
        xp, w = self.xp, self.world
        noise_x, noise_y = self._noise()
        px = xp.concat([w.x, w.ball_x[:, None]], axis=1)
        py = xp.concat([w.y, w.ball_y[:, None]], axis=1)
        to_x = (px[:, None, :] - w.x[:, :, None]) + noise_x
        to_y = (py[:, None, :] - w.y[:, :, None]) + noise_y
        awake = self.k[:, None] < self._stop_at
        self._percepts = Percepts(
            w.x,
            w.y,
            w.heading,
            to_x,
            to_y,
            w.can_kick(),
            awake,
            self.referee.score,
            self.just_scored,
        )
        return self._percepts

    # ------------------------------------------------------------------ one step

    def commands(
        self, heading: Array, speed: Array, kick: Array, awake: Array
    ) -> tuple[Array, ...]:
        """The commands as Match takes them: speed clamped to [0, 1] (NaN is 0), a heading that
        is not finite keeps the current one; a stopped robot holds still and does not kick."""
        xp = self.xp
        current = self.world.heading
        heading = xp.asarray(heading, dtype=xp.float64)
        speed = xp.asarray(speed, dtype=xp.float64)
        speed = xp.where(speed > 0.0, xp.minimum(speed, 1.0), 0.0)
        heading = xp.where(xp.isfinite(heading), heading, current)
        heading = xp.where(awake, heading, current)
        return heading, xp.where(awake, speed, 0.0), xp.asarray(kick, dtype=xp.bool) & awake

    def step(self, heading: Array, speed: Array, kick: Array) -> StepEvents:
        """Play one step of every match with these commands (B × robots each)."""
        xp = self.xp
        percepts = self.sense()
        self._percepts = None
        heading, speed, kick = self.commands(heading, speed, kick, percepts.awake)
        stopped = ~percepts.awake & ~self._faulted
        self._faulted = self._faulted | stopped
        silent = percepts.awake & (self.k[:, None] >= self._mute_at)
        muted = silent & ~self._silent
        self._silent = self._silent | silent
        self.just_scored = xp.zeros_like(self.just_scored)
        kicked = kick & percepts.can_kick
        if bool(xp.any(kicked)):
            self._kick(kicked)
        world = self.world
        world.move_robots(heading, speed)
        world.advance()
        judged = self.referee.judge(world, self.k)
        goal = judged.goal
        self.just_scored = xp.where(
            (goal >= 0)[:, None],
            2 * xp.astype(goal[:, None] == xp.arange(2)[None, :], xp.int64) - 1,
            self.just_scored,
        )
        self.k = self.k + 1
        return StepEvents(kicked, stopped, muted, judged)

    def _kick(self, kicked: Array) -> None:
        """Each kick goes off along its robot's heading, turned by the kick noise and the push
        turn drawn from its match's physics stream, robot by robot; the last one wins."""
        xp, r = self.xp, self.rules
        flags = numpy.asarray(kicked)
        headings = numpy.asarray(self.world.heading)
        direction = numpy.zeros(self.batch)
        last = numpy.full(self.batch, -1, dtype=numpy.int64)
        for b in numpy.flatnonzero(flags.any(axis=1)):
            rng = self.physics_rngs[b]
            for i in numpy.flatnonzero(flags[b]):
                d = float(headings[b, i])
                if r.kick_noise > 0.0:
                    d += rng.uniform(-r.kick_noise, r.kick_noise)
                if r.push_turn > 0.0:
                    d += rng.uniform(0.0, r.push_turn)
                direction[b], last[b] = d, i
        going = xp.asarray(last >= 0)
        self.world.kick_ball(xp.asarray(direction), going)
        self.referee.kicked(xp.asarray(last))

    # ------------------------------------------------------------------ for people

    def events(self, b: int, happened: StepEvents, step: int) -> list[Event]:
        """Match b's events of one step as Match records them (engine/protocol.Event), in its
        order: faults, kicks, a pass, a goal and its kick-off or a free ball, the shot clock."""
        n, t = self.rules.team_size, step * self.rules.step
        out: list[Event] = []
        arrays = [numpy.asarray(a)[b] for a in (happened.stopped, happened.muted, happened.kicked)]
        for i in range(self.count):
            for kind, flags in (("stop", arrays[0]), ("mute", arrays[1])):
                if flags[i]:
                    out.append(Event(step, t, "fault", SIDES[i // n], i % n, {"fault": kind}))
        for kicker in numpy.flatnonzero(arrays[2]).tolist():
            out.append(Event(step, t, "kick", SIDES[kicker // n], kicker % n))
        out += _judged_events(happened.judged, b, step, t, n)
        return out


def _judged_events(j: Judged, b: int, step: int, t: float, n: int) -> list[Event]:
    def at(a: Array) -> Any:
        return numpy.asarray(a)[b].item()

    out: list[Event] = []
    giver, taker = at(j.pass_from), at(j.pass_to)
    if giver >= 0:
        out.append(Event(step, t, "pass", SIDES[taker // n], giver % n, {"to": taker % n}))
    side = at(j.goal)
    if side >= 0:
        data: dict[str, Any] = {"score": [int(v) for v in numpy.asarray(j.score)[b]]}
        by = at(j.goal_by)
        if by >= 0:
            data.update(by=by % n, by_side=SIDES[by // n], own_goal=by // n != side)
        data["ball"] = [round(at(j.goal_ball[0]), 5), round(at(j.goal_ball[1]), 5)]
        out.append(Event(step, t, "goal", SIDES[side], None, data))
        out.append(Event(step, t, "kickoff", side=SIDES[1 - side]))
    if at(j.free_ball):
        to = [at(j.free_to[0]), at(j.free_to[1])]
        data = {"from": [round(at(j.free_from[0]), 5), round(at(j.free_from[1]), 5)], "to": to}
        if b in j.cleared:
            data["cleared"] = [[SIDES[i // n], i % n] for i in j.cleared[b]]
        out.append(Event(step, t, "free_ball", data=data))
    if at(j.shot_clock):
        data = {"from": [round(at(j.clock_from[0]), 5), round(at(j.clock_from[1]), 5)]}
        data["to"] = [0.0, 0.0]
        out.append(Event(step, t, "shot_clock", data=data))
    return out
