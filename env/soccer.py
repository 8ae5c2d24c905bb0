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

import os
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from teamplay.dsl.compiled import CompiledController, CompiledTeam
from teamplay.dsl.teams import resolve_team
from teamplay.engine.match import Match
from teamplay.engine.rules import (
    MAX_STEPS,
    OPTION_RANGES,
    SIDES,
    Fault,
    Rules,
    fault_problem,
    rules_from,
    validate_rules,
)
from teamplay.util.errors import MatchFileError, OptionError, TeamplayError
from teamplay.util.files import check_output
from teamplay.util.numbers import Range

from . import motors

if TYPE_CHECKING:
    from teamplay.engine.render import FieldPainter

# observations, rewards, terminations, truncations and infos, by agent
StepResult = tuple[
    dict[str, np.ndarray],
    dict[str, float],
    dict[str, bool],
    dict[str, bool],
    dict[str, dict[str, Any]],
]

CONTROLS = ("roles", "motors")
SHAPING = ("ball_progress", "ball_distance", "kick")  # motors: shaping terms by name
__all__ = ["OptionError", "SoccerEnv"]


class Steered:
    """Stands in for a robot's Q(λ) agent: its decisions are the environment's actions. The
    agent it replaces is kept, with its own random stream, for `greedy` (the model's choice)."""

    def __init__(self, agent: Any):
        self.model = agent
        self.learner = agent.learner  # (the trace reads its action values)
        self.action = 0
        self.active = False
        self.reward = 0.0  # goal rewards since the last decision

    def start(self, state: Sequence[float]) -> int:
        self.active = True
        return self.action

    def step(self, reward: float, state: Sequence[float] | None) -> int | None:
        if state is None:  # a goal ends the learner's episode: its reward, no decision
            self.active = False
            self.reward += reward
            return None
        return self.action


class SoccerEnv(ParallelEnv):  # type: ignore[misc]  # (PettingZoo ships no types)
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
        self.match: Match | None = None
        self._playing = False  # a match started and neither finished nor aborted
        self._options(control, side, rules, faults, max_cycles, message_size, shaping, render_mode)
        self.replay = _replay(replay)  # a replay file of each episode (the last one's stays)
        self.seed = _seed("seed", seed)  # where the episodes' seeds start when reset() has none
        self.team = _team("team", team, model)
        self.opponent = _team("opponent", opponent, None)
        self._spaces(team)
        self.agents: list[str] = []

    def _options(
        self,
        control: str,
        side: str,
        rules: Rules | Mapping[str, Any] | None,
        faults: Sequence[Fault],
        max_cycles: int | None,
        message_size: int,
        shaping: Mapping[str, float] | None,
        render_mode: str | None,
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
        self.faults = _faults(faults, self.rules.team_size)
        if max_cycles is not None and not _whole(max_cycles, 1, MAX_STEPS):
            raise OptionError(
                f"max_cycles: a whole number of steps, 1 to {MAX_STEPS:,}, not {max_cycles!r}"
            )
        self.max_cycles = max_cycles
        if not _whole(message_size, 0, 16):
            raise OptionError(f"message_size: 0 to 16 numbers, not {message_size!r}")
        self.message_size = message_size if self.control == "motors" else 0
        if shaping is not None and not isinstance(shaping, Mapping):
            raise OptionError(f"shaping: a mapping of term names to weights, not {shaping!r}")
        self.shaping = dict(shaping or {})
        unknown = [str(k) for k in self.shaping if k not in SHAPING]
        if unknown or self.control != "motors" and self.shaping:
            raise OptionError(
                f"shaping: {', '.join(sorted(unknown)) or 'shaping'} — motors mode takes "
                f"{', '.join(SHAPING)} (roles mode: the learn step's own reward)"
            )
        for term, weight in self.shaping.items():
            if not WEIGHT.contains(weight):
                raise OptionError(f"shaping: {term} {WEIGHT.problem(weight)}")
            self.shaping[term] = float(weight)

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
            self._action: spaces.Space[Any] = spaces.Discrete(len(step.actions))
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
        self._action_spaces: dict[str, spaces.Space[Any]] = {
            a: (
                spaces.Discrete(self._action.n)
                if isinstance(self._action, spaces.Discrete)
                else spaces.Box(self._action.low, self._action.high, dtype=np.float64)
            )
            for a in self.possible_agents
        }

    # -------------------------------------------------------------- spaces

    def observation_space(self, agent: str) -> spaces.Space[Any]:
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space[Any]:
        return self._action_spaces[agent]

    # -------------------------------------------------------------- the episode

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        seed = _seed("reset(seed)", seed)
        if options is not None and not isinstance(options, Mapping):
            raise OptionError(f"reset(options): a mapping or None, not {options!r}")
        self._drop()  # (an episode cut short: its replay, its writer's thread and file go)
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
        self._playing = True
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

    def step(self, actions: Mapping[str, Any]) -> StepResult:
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
                self._playing = False
                self.match.finish()
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    def render(self) -> np.ndarray | None:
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

        self._drop()
        close()

    def _drop(self) -> None:
        """An episode not played to its end is dropped: its half-written replay is removed and
        its writer stopped (its thread and its file closed)."""
        if self._playing and self.match is not None:
            self._playing = False
            self.match.abort()

    def _check(self, actions: Mapping[str, Any]) -> None:
        """Every action names an agent and lies in its space (OptionError otherwise)."""
        if not isinstance(actions, Mapping):
            raise OptionError(f"actions: a mapping of agent names to actions, not {actions!r}")
        unknown = [agent for agent in actions if agent not in self._index]
        if unknown:
            agents = ", ".join(self.agents)
            raise OptionError(f"actions: no agent called {unknown[0]!r} (agents: {agents})")
        if isinstance(self._action, spaces.Box) and actions:
            try:
                stacked = _reals(list(actions.values()))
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
            whole = isinstance(action, int | np.integer) and not isinstance(action, bool)
            return whole and space.contains(action)
        try:
            values = _reals(action)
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

    def greedy(self, agent: str, observation: np.ndarray) -> int:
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

    def _painter(self) -> FieldPainter:
        if getattr(self, "_field_painter", None) is None:
            from .render import painter

            assert self.match is not None
            self._field_painter = painter(self.match)
        return self._field_painter


def _choice(option: str, value: Any, allowed: Sequence[str]) -> str:
    if value not in allowed:
        raise OptionError(f"{option}: one of {', '.join(allowed)}, not {value!r}")
    return str(value)


WEIGHT = Range(-1e6, 1e6)  # a shaping term's weight


def _whole(value: Any, low: int, high: int) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and low <= value <= high


def _seed(option: str, value: Any) -> int | None:
    """A seed (None: none given): a whole number in `OPTION_RANGES["seed"]`."""
    if value is None:
        return None
    allowed = OPTION_RANGES["seed"]
    whole = isinstance(value, int | np.integer) and not isinstance(value, bool | np.bool_)
    if not whole or not allowed.contains(int(value)):
        raise OptionError(
            f"{option}: a whole number from 0 to {int(allowed.high)} (2**53 - 1), or None; "
            f"not {value!r}"
        )
    return int(value)


def _reals(values: Any) -> np.ndarray:
    """Numbers as floats; anything else (text, complex numbers, None) is a TypeError."""
    array = np.asarray(values)
    if array.dtype.kind not in "biuf":
        raise TypeError("not real numbers")
    return array.astype(np.float64)


def _replay(path: Any) -> str | None:
    if path is None:
        return None
    if not isinstance(path, str | os.PathLike) or not str(path):
        raise OptionError(f"replay: a file name (.jsonl or .jsonl.gz), or None; not {path!r}")
    try:
        check_output(str(path), "the replay")
    except TeamplayError as exc:
        raise OptionError(f"replay: {exc}") from None
    return str(path)


def _faults(faults: Any, team_size: int) -> tuple[Fault, ...]:
    if isinstance(faults, Fault) or not isinstance(faults, Sequence) or isinstance(faults, str):
        raise OptionError(f"faults: a list of Fault(team, player, at, kind), not {faults!r}")
    for fault in faults:
        problem = fault_problem(fault, team_size)
        if problem is not None:
            raise OptionError(f"faults: {problem}")
    return tuple(faults)


def _rules(rules: Rules | Mapping[str, Any] | None) -> Rules:
    if rules is None:
        return Rules()
    try:
        if isinstance(rules, Rules):
            validate_rules(rules)
            return rules
        if not isinstance(rules, Mapping):
            raise OptionError(f"rules: a Rules or a mapping of rule names to values, not {rules!r}")
        return rules_from(dict(rules), "rules")
    except MatchFileError as exc:
        raise OptionError(f"rules: {exc.problems[0].message}") from None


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
