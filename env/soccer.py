"""The soccer environment: a teamplay match driven step by step (`Match.start`, `sense`, `act`,
`finish`), some of one side's decisions given from outside.

`control="roles"` is the paper's problem: the agents are the robots the team's `learn` step
covers; an agent decides, choosing one of the step's actions, when the step would (every
`every` seconds, on coming back to the step, after a goal), from the step's declared state, and
earns the step's reward; everything else is the strategy file. Between decisions the match is
stepped in bulk. `control="motors"`: the agents are the side's robots, stepped every 50 ms, each
acting with a heading, a speed, a kick and optionally a message (`motors.py` has the layout).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from teamplay.dsl.compiled import CompiledController, CompiledTeam
from teamplay.dsl.teams import resolve_team
from teamplay.engine.match import Match
from teamplay.engine.rules import SIDES, Fault, Rules
from teamplay.util.errors import TeamplayError

from . import motors

CONTROLS = ("roles", "motors")
SHAPING = ("ball_progress", "ball_distance", "kick")  # motors: shaping terms by name


class OptionError(TeamplayError, ValueError):
    """A bad option of the environment: says which option and why."""


class Steered:
    """Stands in for a robot's Q(λ) agent: its decisions are the environment's actions. The
    agent it replaces is kept, with its own random stream, for `greedy` (the model's choice)."""

    def __init__(self, agent: Any):
        self.model = agent
        self.learner = agent.learner  # (the trace reads its action values)
        self.action = 0
        self.active = False
        self.reward = 0.0  # goal rewards since the last decision

    def start(self, state) -> int:
        self.active = True
        return self.action

    def step(self, reward: float, state) -> int | None:
        if state is None:  # a goal ends the learner's episode: its reward, no decision
            self.active = False
            self.reward += reward
            return None
        return self.action


class SoccerEnv(ParallelEnv):
    """A teamplay match as a PettingZoo parallel environment (see `teamplay.env.soccer_v0`)."""

    metadata: dict[str, Any] = {
        "name": "teamplay_soccer_v0",
        "render_modes": ["rgb_array", "human"],
        "render_fps": 20,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        team: str,
        opponent: str,
        control: str = "roles",
        side: str = "west",
        rules: Rules | Mapping[str, Any] | None = None,
        faults: Sequence[Fault] = (),
        max_cycles: int | None = None,
        message_size: int = 0,
        shaping: Mapping[str, float] | None = None,
        model: str | None = None,
        replay: str | None = None,
        seed: int | None = None,
        render_mode: str | None = None,
    ):
        self._options(control, side, rules, faults, max_cycles, message_size, shaping, render_mode)
        self.replay = replay  # a replay file of each episode (the last one's stays)
        self.seed = seed  # where the episodes' seeds start when reset() is given none
        self.team = _team("team", team, model)
        self.opponent = _team("opponent", opponent, None)
        self._spaces(team)
        self.agents: list[str] = []
        self.match: Match | None = None

    def _options(
        self, control, side, rules, faults, max_cycles, message_size, shaping, render_mode
    ) -> None:
        """Check and keep the options that are not teams (OptionError names a bad one)."""
        self.control = _choice("control", control, CONTROLS)
        self.side = _choice("side", side, SIDES)
        self.render_mode = (
            None
            if render_mode is None
            else _choice("render_mode", render_mode, tuple(self.metadata["render_modes"]))
        )
        self.rules = _rules(rules)
        self.faults = tuple(faults)
        if max_cycles is not None and (not isinstance(max_cycles, int) or max_cycles < 1):
            raise OptionError(f"max_cycles: a whole number of steps, 1 or more, not {max_cycles!r}")
        self.max_cycles = max_cycles
        if not isinstance(message_size, int) or not 0 <= message_size <= 16:
            raise OptionError(f"message_size: 0 to 16 numbers, not {message_size!r}")
        self.message_size = message_size if self.control == "motors" else 0
        self.shaping = dict(shaping or {})
        unknown = set(self.shaping) - set(SHAPING)
        if unknown or self.control != "motors" and self.shaping:
            raise OptionError(
                f"shaping: {', '.join(sorted(unknown)) or 'shaping'} — motors mode takes "
                f"{', '.join(SHAPING)} (roles mode: the learn step's own reward)"
            )

    def _spaces(self, team: str) -> None:
        """The agents and their spaces: roles, the learn step's robots, states and actions;
        motors, the side's robots, percept vectors and (heading, speed, kick[, message])."""
        n = self.rules.team_size
        if self.control == "roles":
            step = self.team.learn_step
            if step is None:
                raise OptionError(
                    f"team: {team} has no `learn` step, which control='roles' needs "
                    "(or use control='motors')"
                )
            covered = _covered(self.team, n)
            self.possible_agents = [f"{self.side}_{p}" for p in covered]
            features = self.team.features(self.rules)
            low = np.array([f.low for f in features], dtype=np.float64)
            high = np.array([f.high for f in features], dtype=np.float64)
            self._observation = spaces.Box(low, high, dtype=np.float64)
            self._action: spaces.Space = spaces.Discrete(len(step.actions))
        else:
            self.possible_agents = [f"{self.side}_{p}" for p in range(n)]
            low, high = motors.bounds(self.rules, n, self.message_size)
            self._observation = spaces.Box(low, high, dtype=np.float64)
            k = self.message_size
            self._action = spaces.Box(
                np.array([-np.pi, 0.0, 0.0] + [-1.0] * k),
                np.array([np.pi, 1.0, 1.0] + [1.0] * k),
                dtype=np.float64,
            )
        if isinstance(self._action, spaces.Box):
            self._low, self._high = self._action.low.tolist(), self._action.high.tolist()
        # each agent its own spaces (seeded one by one by reset)
        self._observation_spaces = {
            a: spaces.Box(self._observation.low, self._observation.high, dtype=np.float64)
            for a in self.possible_agents
        }
        self._action_spaces: dict[str, spaces.Space] = {
            a: (
                spaces.Discrete(self._action.n)
                if isinstance(self._action, spaces.Discrete)
                else spaces.Box(self._action.low, self._action.high, dtype=np.float64)
            )
            for a in self.possible_agents
        }

    # -------------------------------------------------------------- spaces

    def observation_space(self, agent: str) -> spaces.Space:
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space:
        return self._action_spaces[agent]

    # -------------------------------------------------------------- the episode

    def reset(self, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            for i, agent in enumerate(self.possible_agents):
                self.action_space(agent).seed(seed + i)
                self.observation_space(agent).seed(seed + i)
        if seed is not None:  # (later resets without a seed go on from it, as in gymnasium)
            self._seeds = np.random.default_rng(seed)
            self._seed = int(seed)
        else:
            if getattr(self, "_seeds", None) is None:  # the first reset: from the option
                self._seeds = np.random.default_rng(self.seed)
            self._seed = int(self._seeds.integers(2**31))
        home, away = (
            (self.team, self.opponent) if self.side == "west" else (self.opponent, self.team)
        )
        recorder = None
        if self.replay is not None:
            from teamplay.engine.replay import ReplayWriter

            recorder = ReplayWriter(self.replay)
        self.match = Match(
            home, away, rules=self.rules, seed=self._seed, faults=self.faults, recorder=recorder
        )
        self.match.start()
        self.agents = list(self.possible_agents)
        self.cycles = 0
        self._index = {a: self._robot(a) for a in self.agents}
        blank = np.clip(
            np.zeros(self._observation.shape), self._observation.low, self._observation.high
        )
        self._obs = {a: blank.copy() for a in self.agents}  # (until an agent first decides)
        self._pending = dict.fromkeys(self.agents, 0.0)
        self._deciding: dict[str, bool] = dict.fromkeys(self.agents, False)
        self._starts: dict[str, bool] = dict.fromkeys(self.agents, False)
        if self.control == "roles":
            self._steered = {a: self._steer(self._index[a]) for a in self.agents}
            self._advance()
        else:
            self._sense_motors()
        infos = {a: self._info(a) for a in self.agents}
        if self.render_mode == "human":
            self.render()
        return {a: self._obs[a].copy() for a in self.agents}, infos

    def step(self, actions: Mapping[str, Any]):
        if self.match is None or not self.agents:
            raise OptionError("step() before reset(), or after the episode ended: call reset()")
        self._check(actions)
        rewards = dict.fromkeys(self.agents, 0.0)
        if self.control == "roles":
            for agent, steered in self._steered.items():
                if self._deciding[agent]:
                    steered.action = int(actions.get(agent, 0))
            self.match.act()
            self._advance()
        else:
            rewards = self._act_motors(actions)
        for agent in self.agents:
            rewards[agent] += self._pending[agent]
            self._pending[agent] = 0.0
        self.cycles += 1
        over = self.match.k >= self.rules.steps
        truncated = over or (self.max_cycles is not None and self.cycles >= self.max_cycles)
        if self.control == "roles":  # (kept between decisions: the caller gets copies)
            observations = {a: self._obs[a].copy() for a in self.agents}
        else:
            observations = {a: self._obs[a] for a in self.agents}
        terminations = dict.fromkeys(self.agents, False)
        truncations = dict.fromkeys(self.agents, truncated)
        infos = {a: self._info(a) for a in self.agents}
        if truncated:
            self.agents = []
            if over or self.replay is not None:
                self.match.finish()
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    def render(self):
        if self.render_mode is None or self.match is None:
            return None
        from .render import frame, show

        image = frame(self.match, self._painter())
        if self.render_mode == "human":
            show(image)
            return None
        return image

    def close(self) -> None:
        from .render import close

        close()

    def _check(self, actions: Mapping[str, Any]) -> None:
        """Every action names an agent and lies in its space (OptionError otherwise)."""
        unknown = [agent for agent in actions if agent not in self._index]
        if unknown:
            agents = ", ".join(self.agents)
            raise OptionError(f"actions: no agent called {unknown[0]!r} (agents: {agents})")
        if isinstance(self._action, spaces.Box) and actions:
            try:
                stacked = np.asarray(list(actions.values()), dtype=np.float64)
                fits = stacked.shape == (len(actions), *self._action.shape) and bool(
                    ((stacked >= self._action.low) & (stacked <= self._action.high)).all()
                )
            except (TypeError, ValueError):
                fits = False
            if fits:
                return
        for agent, action in actions.items():
            if not self._fits(action):
                raise OptionError(
                    f"actions[{agent!r}]: {action!r} is not in its space {self.action_space(agent)}"
                )

    def _fits(self, action: Any) -> bool:
        """An action of the agents' space (as `Space.contains`, faster)."""
        space = self._action
        if isinstance(space, spaces.Discrete):
            return space.contains(action)
        try:
            values = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            return False
        if values.shape != space.shape:
            return False
        return all(lo <= v <= hi for lo, v, hi in zip(self._low, values.tolist(), self._high))

    # -------------------------------------------------------------- roles mode

    def _controller(self, index: int) -> CompiledController:
        """The compiled controller of robot `index` (roles mode drives compiled teams only)."""
        assert self.match is not None
        controller = self.match.controllers[index]
        assert isinstance(controller, CompiledController)
        return controller

    def _robot(self, agent: str) -> int:
        return SIDES.index(self.side) * self.rules.team_size + int(agent.rsplit("_", 1)[1])

    def _steer(self, index: int) -> Steered:
        assert self.match is not None
        learner = self._controller(index).learner
        assert learner is not None  # (the team's learn step covers this robot)
        steered = Steered(learner.agent)
        learner.agent = steered
        return steered

    def _advance(self) -> None:
        """Step the match until a robot of the team is about to decide (or the match ends):
        each robot's coming decision is worked out on a copy of its memory."""
        match = self.match
        assert match is not None
        while match.k < self.rules.steps:
            percepts, inboxes = match.sense(), match.inboxes
            deciding = False
            for agent, i in self._index.items():
                steered = self._steered[agent]
                self._pending[agent] += steered.reward
                steered.reward = 0.0
                percept, upcoming = percepts[i], None
                if percept is not None:
                    upcoming = self._controller(i).upcoming(percept, inboxes[i])
                self._deciding[agent] = upcoming is not None
                self._starts[agent] = upcoming is not None and upcoming[2]
                if upcoming is not None:
                    state, shaping, _ = upcoming
                    self._obs[agent] = np.clip(
                        np.asarray(state, np.float64), self._observation.low, self._observation.high
                    )
                    self._pending[agent] += shaping
                    deciding = True
            if deciding:
                return
            match.act()
        for agent, steered in self._steered.items():
            self._pending[agent] += steered.reward
            steered.reward = 0.0
            self._deciding[agent] = False

    def greedy(self, agent: str, observation) -> int:
        """The action the team's trained model would choose (its own tie-breaking): what a
        `teamplay match` of the team plays."""
        steered = self._steered[agent]
        return int(steered.model.greedy(tuple(float(x) for x in observation)))

    # -------------------------------------------------------------- motors mode

    def _sense_motors(self) -> None:
        match = self.match
        assert match is not None
        percepts, inboxes = match.sense(), match.inboxes
        for agent, i in self._index.items():
            self._deciding[agent] = percepts[i] is not None
            percept = percepts[i]
            if percept is not None:  # (within the space by construction)
                self._obs[agent] = motors.observe(
                    percept, inboxes[i], self.rules, self.message_size, self.rules.duration
                )

    def _act_motors(self, actions: Mapping[str, Any]) -> dict[str, float]:
        match = self.match
        assert match is not None
        world = match.world
        mine = SIDES.index(self.side)
        turn = 1.0 if self.side == "west" else -1.0
        ball_x = world.ball_x * turn
        commands = {}
        for agent, i in self._index.items():
            if agent in actions and match.sense()[i] is not None:
                commands[i] = motors.command(actions[agent], self.side, self.message_size)
        before = list(match.referee.score)
        events = match.act(commands)
        after = match.referee.score
        goal = (after[mine] - before[mine]) - (after[1 - mine] - before[1 - mine])
        rewards = dict.fromkeys(self.agents, float(goal))
        terms = self.shaping
        if terms:
            progress = world.ball_x * turn - ball_x if goal == 0 else 0.0
            kicks = {e.player for e in events if e.kind == "kick" and e.side == self.side}
            for agent, i in self._index.items():
                player = i % self.rules.team_size
                distance = float(np.hypot(world.x[i] - world.ball_x, world.y[i] - world.ball_y))
                rewards[agent] += terms.get("ball_progress", 0.0) * progress
                rewards[agent] -= terms.get("ball_distance", 0.0) * distance * self.rules.step
                rewards[agent] += terms.get("kick", 0.0) * (player in kicks)
        if match.k < self.rules.steps:
            self._sense_motors()
        return rewards

    # -------------------------------------------------------------- helpers

    def _info(self, agent: str) -> dict[str, Any]:
        """`deciding` (roles: whether the agent's action counts at this step), `time`, and in
        roles mode the robot's `role` and `starts` (its decision begins a learner's episode:
        the first, or the first after a goal, which ended the last one)."""
        assert self.match is not None
        info: dict[str, Any] = {"deciding": self._deciding[agent]}
        info["time"] = self.match.k * self.rules.step
        if self.control == "roles":
            info["role"] = self._controller(self._index[agent]).role
            info["starts"] = self._starts[agent]
        return info

    def _painter(self):
        if getattr(self, "_field_painter", None) is None:
            from .render import painter

            self._field_painter = painter(self.match)
        return self._field_painter


def _choice(option: str, value: Any, allowed: Sequence[str]) -> str:
    if value not in allowed:
        raise OptionError(f"{option}: one of {', '.join(allowed)}, not {value!r}")
    return value


def _rules(rules: Rules | Mapping[str, Any] | None) -> Rules:
    if rules is None:
        return Rules()
    if isinstance(rules, Rules):
        return rules
    try:
        return Rules().replace(**dict(rules))
    except TypeError as exc:
        raise OptionError(f"rules: {exc}") from None


def _team(option: str, spec: Any, model: str | None) -> CompiledTeam:
    if not isinstance(spec, str) or not spec:
        raise OptionError(f"{option}: a strategy file or a shipped team's name, not {spec!r}")
    try:
        if model is not None:
            spec = f"{spec}={model}"
        return resolve_team(spec)
    except TeamplayError as exc:
        raise OptionError(f"{option}: {exc}") from None


def _covered(team: CompiledTeam, team_size: int) -> list[int]:
    """The players a team's `learn` step can cover: those no `player` step gives a role."""
    from teamplay.dsl.strategy import PlayerStep

    fixed = {
        p for s in team.checked.strategy.assign if isinstance(s, PlayerStep) for p in s.players
    }
    return [p for p in range(team_size) if p not in fixed]
