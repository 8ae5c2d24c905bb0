"""The match loop: sense, decide, kick, move, referee, record. Same seed, same match, bit for bit.

One step, in this order (docs/engine.md has the reasons):
1. every robot senses the state the last step left (noisy vectors, last step's broadcasts);
2. every controller decides, west robots then east;
3. kicks: a robot that asks to kick with the ball in its kick spot sends it off at `kick_speed`;
4. robots turn and move (SoccerBots kinematics), the ball brakes and pymunk moves it;
5. the referee: goal, free ball on deadlock, shot clock; events; the replay frame.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from teamplay.util.errors import ControllerError

from .protocol import Controller, Event, Percept, Team
from .rules import SIDES, Fault, Rules
from .world import World

_NO_MESSAGES: dict = {}
_COMMAND_HINT = " (a controller returns Command(heading, speed, kick, message))"
_NOISE_BLOCK = 64  # steps of sensing noise drawn per call to the generator


@dataclass(frozen=True)
class MatchResult:
    """The outcome of a match. `home` played from the west and kicked off first by default."""

    home: str
    away: str
    home_goals: int
    away_goals: int
    seed: int
    steps: int
    sim_seconds: float
    events: tuple[Event, ...] = field(repr=False)

    @property
    def winner(self) -> str | None:
        if self.home_goals == self.away_goals:
            return None
        return "home" if self.home_goals > self.away_goals else "away"

    def count(self, kind: str, side: str | None = None) -> int:
        return sum(1 for e in self.events if e.kind == kind and (side is None or e.side == side))

    def as_dict(self) -> dict[str, Any]:
        return {
            "home": {"team": self.home, "side": "west", "goals": self.home_goals},
            "away": {"team": self.away, "side": "east", "goals": self.away_goals},
            "seed": self.seed,
            "steps": self.steps,
            "sim_seconds": self.sim_seconds,
            "events": [e.as_dict() for e in self.events],
        }


class Recorder:
    """Receives every frame of a match; `engine.replay.ReplayWriter` writes them to a file."""

    def start(self, header: dict[str, Any]) -> None: ...

    def frame(self, world: World, step: int, time: float, score: Sequence[int], events) -> None: ...

    def finish(self, result: MatchResult) -> None: ...

    def abort(self) -> None:
        """The match failed or was interrupted: drop what was recorded."""


class Match:
    """Two teams on one field. `run()` plays the whole match and returns its result.

    `scenario(world)`, when given, runs once after the kick-off formation is placed, to set up a
    situation (place robots and ball with `World.place_robot` and `World.place_ball`).
    """

    def __init__(
        self,
        home: Team,
        away: Team,
        rules: Rules | None = None,
        seed: int = 0,
        faults: Sequence[Fault] = (),
        recorder: Recorder | None = None,
        scenario: Callable[[World], None] | None = None,
    ):
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise ValueError(f"seed must be a whole number, 0 or more; got {seed!r}")
        self.rules = rules or Rules()
        self.seed = seed
        self.teams = (home, away)
        self.recorder = recorder
        self.scenario = scenario
        streams = np.random.SeedSequence(seed).spawn(5)
        self._physics_rng = np.random.default_rng(streams[0])
        self._sense_rng = np.random.default_rng(streams[1])
        self._comms_rng = np.random.default_rng(streams[2])
        n = self.rules.team_size
        self.world = World(self.rules)
        self.controllers: list[Controller] = []
        for s, team in enumerate(self.teams):
            made = list(
                team.controllers(SIDES[s], self.rules, np.random.default_rng(streams[3 + s]))
            )
            if len(made) != n:
                raise ControllerError(
                    f"team {team.name!r} made {len(made)} controllers; the rules field {n} robots"
                )
            self.controllers.extend(made)
        self._stop_at = [math.inf] * (2 * n)
        self._mute_at = [math.inf] * (2 * n)
        for fault in faults:
            i = (0 if fault.team == "home" else n) + fault.player
            step = math.ceil(fault.at / self.rules.step - 1e-9)
            target = self._stop_at if fault.kind == "stop" else self._mute_at
            target[i] = min(target[i], step)

    # ------------------------------------------------------------------ the loop

    def run(self, progress: Callable[[int, int], None] | None = None) -> MatchResult:
        """Play the match; `progress(done, total)` is called about a hundred times."""
        try:
            return self._play(progress)
        except BaseException:
            abort = getattr(self.recorder, "abort", None)
            if abort is not None:
                abort()
            raise

    def _play(self, progress: Callable[[int, int], None] | None) -> MatchResult:
        rules, world = self.rules, self.world
        n = rules.team_size
        count = 2 * n
        dt = rules.step
        steps = rules.steps
        sigma = rules.noise
        loss = rules.message_loss
        kick_noise = rules.kick_noise
        touch2 = (rules.robot_radius + rules.ball_radius + 0.005) ** 2
        hl, hg = rules.half_length, rules.goal_width / 2
        free_steps = max(1, round(rules.free_ball_time / dt))
        free_dist2 = rules.free_ball_distance**2
        clock_steps = round(rules.shot_clock / dt) if rules.shot_clock > 0 else 0
        goals = {side: rules.goal_point(side) for side in SIDES}
        sides = [SIDES[i // n] for i in range(count)]
        players = [i % n for i in range(count)]
        own_goal = [complex(*goals[side]) for side in sides]
        opp_goal = [complex(*goals[SIDES[1 - i // n]]) for i in range(count)]
        mate_players = [tuple(p for p in range(n) if p != i % n) for i in range(count)]
        controllers = self.controllers
        # what the loop over robots needs of robot i that never changes, in one tuple:
        # (i, team, first teammate's index, first opponent's index, side, player number,
        # teammates' numbers, own goal, their goal, controller's step)
        robots = [
            (
                i,
                i // n,
                (i // n) * n,
                n - (i // n) * n,
                sides[i],
                players[i],
                mate_players[i],
                own_goal[i],
                opp_goal[i],
                controllers[i].step,
            )
            for i in range(count)
        ]
        stop_at, mute_at = self._stop_at, self._mute_at
        events: list[Event] = []
        score = [0, 0]
        just_scored = [0, 0]
        messages: list[dict] = [{}, {}]
        silence = [_NO_MESSAGES] * count  # every inbox, on a step when no robot broadcast
        headings = [0.0] * count
        speeds = [0.0] * count
        kicks = [False] * count
        noise_block = None
        noise_at = _NOISE_BLOCK
        can_kick = [False] * count
        last_kicker = -1
        last_toucher = -1
        touching = [False] * count
        faulted = [False] * count
        muted = [False] * count

        world.place_formation(rules.first_kickoff)
        events.append(Event(0, 0.0, "kickoff", side=rules.first_kickoff))
        if self.scenario is not None:
            self.scenario(world)  # a test or tutorial sets up a situation instead of a kick-off
        anchor_x, anchor_y, anchor_step = world.ball_x, world.ball_y, 0
        clock_start = 0
        if self.recorder is not None:
            self.recorder.start(self._header())
        report_every = max(1, steps // 100)

        zero_noise = np.zeros((count, count + 1), dtype=complex)
        spot_distance = rules.kick_spot_distance
        spot_radius2 = rules.kick_spot_radius**2
        cos, sin = math.cos, math.sin
        for k in range(steps):
            t = k * dt
            xs, ys, hs = world.x, world.y, world.heading
            bx, by = world.ball_x, world.ball_y
            if sigma > 0.0:
                if noise_at == _NOISE_BLOCK:
                    drawn = self._sense_rng.normal(0.0, sigma, (_NOISE_BLOCK, count, count + 1, 2))
                    noise_block = drawn[..., 0] + 1j * drawn[..., 1]
                    noise_at = 0
                noise = noise_block[noise_at]
                noise_at += 1
            else:
                noise = zero_noise
            # rel[i][j]: robot i's noisy vector to robot j (j < count) or to the ball (j == count),
            # as complex numbers x + yj
            points = np.array(xs + [bx]) + 1j * np.array(ys + [by])
            rel = (points - points[:count, None] + noise).tolist()
            step_events: list[Event] = []
            inboxes = self._deliver(messages, loss) if messages[0] or messages[1] else silence
            new_messages: list[dict] = [{}, {}]
            for i, s, start, other, side, player, mates, og, tg, step in robots:
                if k >= stop_at[i]:
                    if not faulted[i]:
                        faulted[i] = True
                        step_events.append(Event(k, t, "fault", side, player, {"fault": "stop"}))
                    headings[i], speeds[i], kicks[i] = hs[i], 0.0, False
                    continue
                x, y = xs[i], ys[i]
                row = rel[i]
                here = complex(x, y)
                # the ball's centre within kick_spot_radius of the spot just ahead of me
                # (the same arithmetic as World.can_kick, so both always agree)
                h = hs[i]
                kx = bx - (x + spot_distance * cos(h))
                ky = by - (y + spot_distance * sin(h))
                kickable = kx * kx + ky * ky <= spot_radius2
                can_kick[i] = kickable
                percept = Percept(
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
                    kickable,
                    just_scored[s],
                    score[s],
                    score[1 - s],
                    rules,
                )
                try:
                    heading, speed, kick, message = step(percept, inboxes[i])
                    heading, speed = float(heading), float(speed)
                except Exception as exc:
                    raise ControllerError(
                        f"{self.teams[s].name}, player {player}, step {k}: "
                        f"{type(exc).__name__}: {exc}"
                        + ("" if isinstance(exc, ControllerError) else _COMMAND_HINT)
                    ) from exc
                if not speed > 0.0:  # also catches NaN
                    speed = 0.0
                elif speed > 1.0:
                    speed = 1.0
                if heading - heading != 0.0:  # nan or ±inf
                    heading = h
                headings[i], speeds[i], kicks[i] = heading, speed, bool(kick)
                if k < mute_at[i]:
                    if message is not None:
                        new_messages[s][player] = message
                elif not muted[i]:
                    muted[i] = True
                    step_events.append(Event(k, t, "fault", side, player, {"fault": "mute"}))
            just_scored = [0, 0]

            for i in range(count):
                if kicks[i] and can_kick[i]:
                    direction = hs[i]
                    if kick_noise > 0.0:
                        direction += self._physics_rng.uniform(-kick_noise, kick_noise)
                    world.kick_ball(direction)
                    last_kicker = i
                    step_events.append(Event(k, t, "kick", sides[i], players[i]))

            world.move_robots(headings, speeds)
            world.advance()
            bx, by = world.ball_x, world.ball_y

            for i in range(count):
                close = (xs[i] - bx) ** 2 + (ys[i] - by) ** 2 <= touch2
                if close and not touching[i]:
                    if last_kicker >= 0 and last_kicker != i:
                        if sides[last_kicker] == sides[i]:
                            step_events.append(
                                Event(
                                    k, t, "pass", sides[i], players[last_kicker], {"to": players[i]}
                                )
                            )
                        last_kicker = -1
                    last_toucher = i
                touching[i] = close

            if abs(by) < hg and abs(bx) > hl:
                scorer = 0 if bx > 0 else 1
                score[scorer] += 1
                data: dict[str, Any] = {"score": list(score)}
                if last_toucher >= 0:
                    data["by"] = players[last_toucher]
                    data["own_goal"] = (last_toucher // n) != scorer
                step_events.append(Event(k, t, "goal", SIDES[scorer], None, data))
                just_scored = [1, -1] if scorer == 0 else [-1, 1]
                kicking = SIDES[1 - scorer]
                world.place_formation(kicking)
                step_events.append(Event(k, t, "kickoff", side=kicking))
                anchor_x, anchor_y, anchor_step, clock_start = 0.0, 0.0, k, k
                last_kicker = last_toucher = -1
            elif (bx - anchor_x) ** 2 + (by - anchor_y) ** 2 > free_dist2:
                anchor_x, anchor_y, anchor_step = bx, by, k
            elif k - anchor_step >= free_steps:
                qx, qy = rules.quarter_centre(bx, by)
                world.place_ball(qx, qy)
                step_events.append(
                    Event(k, t, "free_ball", data={"from": [bx, by], "to": [qx, qy]})
                )
                anchor_x, anchor_y, anchor_step, clock_start = qx, qy, k, k
                last_kicker = -1
            if clock_steps and k - clock_start >= clock_steps:
                world.place_ball(0.0, 0.0)
                step_events.append(Event(k, t, "shot_clock", data={"to": [0.0, 0.0]}))
                anchor_x, anchor_y, anchor_step, clock_start = 0.0, 0.0, k, k
                last_kicker = -1

            messages = new_messages
            if step_events:
                events.extend(step_events)
            if self.recorder is not None:
                self.recorder.frame(world, k, t, score, step_events)
            if progress is not None and (k % report_every == 0 or k == steps - 1):
                progress(k + 1, steps)

        result = MatchResult(
            home=self.teams[0].name,
            away=self.teams[1].name,
            home_goals=score[0],
            away_goals=score[1],
            seed=self.seed,
            steps=steps,
            sim_seconds=(steps - 1) * dt,
            events=tuple(events),
        )
        if self.recorder is not None:
            self.recorder.finish(result)
        return result

    def _deliver(self, messages: list[dict], loss: float) -> list[dict]:
        """Last step's broadcasts, as each robot receives them (minus its own, minus lost ones)."""
        n = self.rules.team_size
        inboxes = []
        for i in range(2 * n):
            sent = messages[i // n]
            if not sent:
                inboxes.append(_NO_MESSAGES)
                continue
            inbox = sent.copy()
            inbox.pop(i % n, None)
            if loss > 0.0:
                draws = self._comms_rng.random(len(inbox))
                for (player, _), draw in zip(list(inbox.items()), draws):
                    if draw < loss:
                        del inbox[player]
            inboxes.append(inbox)
        return inboxes

    def _header(self) -> dict[str, Any]:
        n = self.rules.team_size
        return {
            "format": "teamplay-replay",
            "version": 1,
            "seed": self.seed,
            "home": self.teams[0].name,
            "away": self.teams[1].name,
            "rules": self.rules.as_dict(),
            "robots": [
                {"team": self.teams[i // n].name, "side": SIDES[i // n], "player": i % n}
                for i in range(2 * n)
            ],
        }
