"""Watching a `learn` step decide: the diagnostics of a training run, and its untrained baseline.

`WatchedTeam` wraps a compiled team with a `learn` step. Each robot's decision maker is wrapped
in a `Watched` decider that passes every call through unchanged (the same actions, the same
random draws, the same tiles numbered in the same order, so a watched run learns the same bytes)
and counts, per match:

- decisions, and how many chose another role than the market's (the state value that names the
  role the market would give the robot, `own_role` in the grid team's state);
- explorations actually taken (an action that is not among the greedy ones), and ties (a
  decision whose best value is shared, as in a state never seen: all values 0);
- the value estimates: the best and the chosen action's value at each decision, before learning;
- the reward, split into the goals' and the shaping's;
- each state value's tile (of the first tiling) at each decision, for its coverage.

With `baseline`, the team plays untrained: each robot's learn step chooses the role the market
would give it (`MarketChoice`) and nothing is learned.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from teamplay.dsl.compiled import CompiledTeam
from teamplay.engine.rules import Rules
from teamplay.learn.qlambda import QLambda
from teamplay.util.errors import TrainingError

MARKET_VALUE = "own_role"  # the state value naming the role the market would give the robot

# one row per match of a watched run
DIAGNOSTICS = [
    "decisions",
    "differs",
    "explored",
    "ties",
    "best_value",
    "chosen_value",
    "goal_reward",
    "shaping_reward",
]


def diagnostics_header(team: CompiledTeam) -> list[str]:
    """The columns of a watched match's row: DIAGNOSTICS, `chose_ROLE` per action, then
    `switched` (the share of decisions that changed the robot's role)."""
    step = team.learn_step
    chose = [f"chose_{a.name}" for a in step.actions] if step is not None else []
    return [*DIAGNOSTICS, *chose, "switched"]


def value_names(team: CompiledTeam, rules: Rules) -> list[str]:
    """The names of the team's state vector's values, `each` entries numbered (`name0`...)."""
    step = team.learn_step
    if step is None:
        return []
    sizes = {"teammates": rules.team_size - 1, "opponents": rules.team_size}
    names = []
    for feature in step.state:
        if feature.each is None:
            names.append(feature.name)
        else:
            copies = sizes.get(feature.each.name, 2 * rules.team_size - 1)
            names += [f"{feature.name}{i}" for i in range(copies)]
    return names


def market_position(team: CompiledTeam, rules: Rules, name: str = MARKET_VALUE) -> int | None:
    """Where the state value `name` sits in the team's state vector (None: it has none)."""
    names = value_names(team, rules)
    return names.index(name) if name in names else None


class MatchWatch:
    """What one match's decisions added up to (see the module doc)."""

    def __init__(self, tiles: Sequence[int], actions: int):
        self.counts = [0, 0, 0, 0]  # decisions, differs, explored, ties
        self.chosen = [0] * actions  # how often each action was taken
        self.switched = 0  # decisions that changed the robot's role from its last decision
        self.sums = [0.0, 0.0, 0.0, 0.0]  # best value, chosen value, goal and shaping reward
        self.tiles = [np.zeros(n, dtype=np.int64) for n in tiles]

    def row(self) -> list[float]:
        """The match's diagnostics, in DIAGNOSTICS order then each action's share of the
        decisions: shares and means per decision, the rewards summed over the team's robots."""
        decisions = self.counts[0]
        per = 1 / decisions if decisions else 0.0
        return [
            decisions,
            self.counts[1] * per,
            self.counts[2] * per,
            self.counts[3] * per,
            self.sums[0] * per,
            self.sums[1] * per,
            self.sums[2],
            self.sums[3],
            *(c * per for c in self.chosen),
            self.switched * per,
        ]


class MarketChoice:
    """A decider that plays the action a state value names (the market's role: 1 defender, 2
    support in the grid team's actions) and learns nothing: the untrained team."""

    __slots__ = ("learner", "position", "_active")

    def __init__(self, learner: QLambda, position: int):
        self.learner = learner
        self.position = position
        self._active = False

    @property
    def active(self) -> bool:
        return self._active

    def _action(self, state: Sequence[float]) -> int:
        return min(max(int(state[self.position]), 0), self.learner.actions - 1)

    def start(self, state: Sequence[float]) -> int:
        self._active = True
        return self._action(state)

    def step(self, reward: float, state: Sequence[float] | None) -> int | None:
        if state is None:
            self._active = False
            return None
        return self._action(state)


class Watched:
    """A decider passed through unchanged, counting into a `MatchWatch`."""

    __slots__ = ("inner", "watch", "market_action", "features", "previous")

    def __init__(self, inner: Any, watch: MatchWatch, market: int | None, features: Sequence[Any]):
        self.previous = -1  # the action of this robot's last decision
        self.inner = inner
        self.watch = watch
        self.market_action = market
        self.features = features

    @property
    def active(self) -> bool:
        return bool(self.inner.active)

    @property
    def learner(self) -> Any:
        return self.inner.learner

    def start(self, state: Sequence[float]) -> int:
        values = self.learner.values(state)  # (numbers a new state's tiles, as start would)
        action = int(self.inner.start(state))
        self._note(state, values, action)
        return action

    def step(self, reward: float, state: Sequence[float] | None) -> int | None:
        if state is None:
            self.watch.sums[2] += reward
            self.inner.step(reward, None)
            return None
        self.watch.sums[3] += reward
        values = self.learner.values(state)  # before learning, as the decision sees them
        action = self.inner.step(reward, state)
        assert action is not None
        self._note(state, values, action)
        return int(action)

    def _note(self, state: Sequence[float], values: Sequence[float], action: int) -> None:
        w = self.watch
        best = max(values)
        greedy = [a for a, v in enumerate(values) if v == best]
        w.counts[0] += 1
        w.chosen[action] += 1
        if self.previous not in (-1, action):
            w.switched += 1
        self.previous = action
        if self.market_action is not None and action != int(state[self.market_action]):
            w.counts[1] += 1
        if action not in greedy:
            w.counts[2] += 1
        if len(greedy) > 1:
            w.counts[3] += 1
        w.sums[0] += best
        w.sums[1] += values[action]
        for k, feature in enumerate(self.features):
            span = feature.high - feature.low
            tile = math.floor((state[k] - feature.low) / span * feature.tiles)
            w.tiles[k][min(max(tile, 0), feature.tiles - 1)] += 1


class WatchedTeam:
    """A team with a `learn` step whose robots are watched (and, with `baseline`, play the
    market's role untrained); `watch` holds the match being played."""

    def __init__(self, team: CompiledTeam, rules: Rules, baseline: bool = False):
        self.team = team
        self.name = team.name
        self.baseline = baseline
        self.market_action = market_position(team, rules)
        if baseline and self.market_action is None:
            raise TrainingError(
                f"{team.path}: its `learn` step's state has no `{MARKET_VALUE}` value naming "
                "the market's role, so the untrained baseline cannot be played"
            )
        self.features = team.features(rules)
        self.actions = len(team.learn_step.actions) if team.learn_step is not None else 0
        self.watch = self.new_match()

    def new_match(self) -> MatchWatch:
        self.watch = MatchWatch([f.tiles for f in self.features], self.actions)
        return self.watch

    def controllers(self, side: str, rules: Rules, rng: np.random.Generator) -> list[Any]:
        made = list(self.team.controllers(side, rules, rng))
        for controller in made:
            robot = getattr(controller, "learner", None)
            if robot is None:
                continue
            inner = robot.agent
            if self.baseline:
                assert self.market_action is not None
                inner = MarketChoice(inner.learner, self.market_action)
            robot.agent = Watched(inner, self.watch, self.market_action, self.features)
        return made
