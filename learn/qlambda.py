"""Learners for role assignment: Q(λ) over tabular or CMAC (tile-coded) action values.

`QLambda` is Watkins's Q(λ) (traces cut after an exploratory action) or Peng's Q(λ) (traces never
cut; the current pair gets the one-step error, the traced pairs the difference of values), with
replacing traces and ε-greedy actions. The action values come from a `Tabular` table (one value
per distinct state and action) or a `TileCoder` (CMAC: several offset grids over the state, each
feature with its own resolution, tiles hashed into a fixed-size table through an index table
that is saved with the weights, so a loaded model sees the same tiles). The step size is divided
by the number of tiles a state touches, so α means the same for both.

Everything is seeded: same seed and same experience, same weights to the bit.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from teamplay.util.errors import ModelError, Place
from teamplay.util.files import atomic_output

from .modelfile import check_header, read_model
from .tiles import Feature, IndexTable, Tabular, TileCoder

__all__ = ["Agent", "QLambda", "Settings", "Transition"]

FORMAT = "teamplay-model"
VERSION = 2
TRACE_FLOOR = 1e-4  # traces below this are dropped: Q(λ)'s cost stays bounded
_NO_INDEX = np.zeros(0, dtype=np.intp)
_NO_TRACE = np.zeros(0)


MAX_TILINGS = 256
MAX_TABLE_SIZE = 1 << 24  # weights of 128 MB, the largest table a model file may hold
# what has been learned, to restore: (weights, tile coordinates -> index, overflowed)
Snapshot = tuple[np.ndarray, dict[tuple[int, ...], int], bool]


@dataclass(frozen=True)
class Settings:
    """Learner settings, as a strategy file's `learn` section gives them."""

    alpha: float = 0.1
    gamma: float = 0.95
    lam: float = 0.8
    epsilon: float = 0.1
    traces: str = "watkins"  # or "peng"
    approximator: str = "cmac"  # or "tabular"
    tilings: int = 8
    table_size: int = 1 << 16
    coding: str = "joint"  # CMAC: "joint" tiles the whole state, "separate" each value alone

    def __post_init__(self) -> None:
        for name, low, high in (("alpha", 0, 1), ("gamma", 0, 1), ("lam", 0, 1), ("epsilon", 0, 1)):
            value = getattr(self, name)
            if not low <= value <= high:
                raise ValueError(f"{name} must be in [{low}, {high}], got {value}")
        if self.traces not in ("watkins", "peng"):
            raise ValueError(f"traces must be watkins or peng, got {self.traces!r}")
        if self.approximator not in ("cmac", "tabular"):
            raise ValueError(f"approximator must be cmac or tabular, got {self.approximator!r}")
        if self.coding not in ("joint", "separate"):
            raise ValueError(f"coding must be joint or separate, got {self.coding!r}")
        for name, high in (("tilings", MAX_TILINGS), ("table_size", MAX_TABLE_SIZE)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= high:
                raise ValueError(f"{name} must be a whole number from 1 to {high}, got {value!r}")


@dataclass
class Transition:
    """What the last step of learning did, for tests and diagnostics."""

    action: int
    greedy: bool
    error: float
    traces: int


class QLambda:
    """Q(λ) with replacing traces and ε-greedy actions over a tabular or tile-coded Q.

    The action values (weights, index table) belong to the learner; what one decision maker
    remembers of its episode (its traces, last state and action) belongs to an `Agent`. A team
    shares one learner among its robots, each robot with its own agent: shared weights,
    per-robot traces. `start` and `step` on the learner itself use a default agent.
    """

    def __init__(
        self, settings: Settings, actions: int, features: Sequence[Feature] = (), seed: int = 0
    ):
        self.settings = settings
        self.actions = actions
        self.features = tuple(features)
        self.table = IndexTable(settings.table_size)
        if settings.approximator == "cmac":
            if not self.features:
                raise ValueError("a CMAC learner needs its features")
            self.coder: TileCoder | Tabular = TileCoder(
                self.features, settings.tilings, self.table, settings.coding == "separate"
            )
        else:
            self.coder = Tabular(self.table)
        self.weights = np.zeros(settings.table_size)
        self._stacks: dict[
            tuple[float, ...], np.ndarray
        ] = {}  # state -> its tiles, a row per action
        self._marks = np.zeros(settings.table_size, dtype=bool)  # scratch for Agent._replace
        self.default = Agent(self, np.random.default_rng(seed))
        self.extra: dict[str, Any] = {}  # saved with the model: how it was trained

    # ----------------------------------------------------------------- values

    def value(self, state: Sequence[float], action: int) -> float:
        return float(self.weights.take(self.coder.tiles(state, action)).sum())

    def values(self, state: Sequence[float]) -> list[float]:
        """Every action's value in `state`: one row of tiles per action, each row summed as
        `value` sums it (numpy sums each row of the stack by the same pairwise rule)."""
        key = tuple(state)
        stack = self._stacks.get(key)
        if stack is None:  # a new state: its tiles numbered action by action, as ever
            stack = np.stack([self.coder.tiles(key, a) for a in range(self.actions)])
            if len(self._stacks) >= 16:
                self._stacks.clear()
            self._stacks[key] = stack
        values: list[float] = self.weights.take(stack).sum(axis=1).tolist()
        return values

    def agent(self, rng: np.random.Generator, learning: bool = True) -> Agent:
        """A decision maker with its own traces; `learning=False` plays greedily and learns
        nothing (ties are still broken at random, by `rng`)."""
        return Agent(self, rng, learning)

    # ----------------------------------------------------------------- the default agent

    @property
    def rng(self) -> np.random.Generator:
        return self.default.rng

    @property
    def traces(self) -> dict[int, float]:
        return self.default.traces

    @traces.setter
    def traces(self, value: dict[int, float]) -> None:
        self.default.traces = value

    @property
    def last(self) -> Transition | None:
        return self.default.last

    def greedy(self, state: Sequence[float]) -> int:
        return self.default.greedy(state)

    def start(self, state: Sequence[float]) -> int:
        """Begin an episode in `state`; returns the action to take."""
        return self.default.start(state)

    def step(self, reward: float, state: Sequence[float] | None) -> int | None:
        """Learn from the reward of the last action and the state it led to (None: terminal)."""
        return self.default.step(reward, state)

    # ----------------------------------------------------------------- files

    def state_dict(self) -> dict[str, Any]:
        """The model's header: everything but the weights and the index table's keys."""
        return {
            "format": FORMAT,
            "version": VERSION,
            "settings": asdict(self.settings),
            "actions": self.actions,
            "features": [asdict(f) for f in self.features],
            "tiles_used": len(self.table.indices),
            "overflowed": self.table.overflowed,
            "extra": self.extra,
        }

    def snapshot(self) -> Snapshot:
        """A copy of what has been learned, to `restore` later (a cancelled match is undone)."""
        return (self.weights.copy(), dict(self.table.indices), self.table.overflowed)

    def restore(self, snapshot: Snapshot) -> None:
        weights, indices, overflowed = snapshot
        self.weights[:] = weights
        self.table.indices = dict(indices)
        self.table.overflowed = overflowed
        forget = getattr(self.coder, "forget", None)
        if forget is not None:  # remembered tiles may have been numbered after the snapshot
            forget()
        self._stacks.clear()

    def save(self, path: str | Path) -> None:
        """Write weights, index table and header atomically (a crash never leaves half a model).

        The index table is saved as its keys in index order (tile i is row i); only the weights
        in use are written, unless the table overflowed into hashing.
        """
        keys = list(self.table.indices)
        width = len(keys[0]) if keys else 0
        big = max((abs(v) for k in keys for v in k), default=0)
        dtype = np.int8 if big < 2**7 else np.int16 if big < 2**15 else np.int64
        table = np.array(keys, dtype=dtype).reshape(len(keys), width)
        keep = self.weights.size if self.table.overflowed else len(keys)
        meta = np.array(json.dumps(self.state_dict(), sort_keys=True))
        with atomic_output(path, suffix=".npz") as temp:
            np.savez_compressed(temp, weights=self.weights[:keep], index=table, meta=meta)

    @classmethod
    def load(cls, path: str | Path, seed: int = 0) -> QLambda:
        path = Path(path)
        meta, weights, table = read_model(path)  # structure and sizes, before allocating
        if meta.get("format") != FORMAT:
            raise ModelError(f"not a {FORMAT} file", Place(str(path)))
        if meta.get("version") != VERSION:
            raise ModelError(
                f"a {FORMAT} of version {meta.get('version')}; this teamplay reads version "
                f"{VERSION}",
                Place(str(path)),
            )
        check_header(meta, Place(str(path)))
        try:
            learner = cls(
                Settings(**meta["settings"]),
                meta["actions"],
                [Feature(**f) for f in meta["features"]],
                seed,
            )
            if table.ndim != 2 or len(table) != meta["tiles_used"]:
                raise ValueError("the index table does not match the header")
            if weights.size > learner.weights.size or len(table) > learner.table.size:
                raise ValueError("more weights than the table holds")
        except (KeyError, TypeError, ValueError) as exc:
            raise ModelError(f"damaged model file: {exc}", Place(str(path))) from None
        if meta["tiles_used"] > learner.table.size:
            raise ModelError(
                "damaged model file: more tiles than its table holds", Place(str(path))
            )
        learner.table.indices = {tuple(row): i for i, row in enumerate(table.tolist())}
        learner.table.overflowed = bool(meta["overflowed"])
        learner.weights[: weights.size] = weights
        learner.extra = meta.get("extra") or {}
        return learner


class Agent:
    """One decision maker's episode over a (possibly shared) learner: traces, state, action."""

    __slots__ = ("learner", "rng", "learning", "_index", "_trace", "_state", "_action", "last")

    def __init__(self, learner: QLambda, rng: np.random.Generator, learning: bool = True):
        self.learner = learner
        self.rng = rng
        self.learning = learning
        # the eligibility traces, sparse: weight indices (each once) and their traces
        self._index, self._trace = _NO_INDEX, _NO_TRACE
        self._state: tuple[float, ...] | None = None
        self._action = 0
        self.last: Transition | None = None

    @property
    def traces(self) -> dict[int, float]:
        """The eligibility traces as {weight index: trace} (a copy)."""
        return dict(zip(self._index.tolist(), self._trace.tolist()))

    @traces.setter
    def traces(self, value: dict[int, float]) -> None:
        self._index = np.fromiter(value.keys(), dtype=np.intp, count=len(value))
        self._trace = np.fromiter(value.values(), dtype=float, count=len(value))

    @property
    def active(self) -> bool:
        """True between `start` and the terminal `step`."""
        return self._state is not None

    def greedy(self, state: Sequence[float], values: Sequence[float] | None = None) -> int:
        """The best action in `state` (ties at random); `values`: the state's, if known."""
        if values is None:
            values = self.learner.values(state)
        best = max(values)
        ties = [a for a, v in enumerate(values) if v == best]
        if not ties:  # every value nan: what was learned overflowed
            raise ValueError(
                "every action's learned value is nan (the rewards were too large for floats)"
            )
        return ties[0] if len(ties) == 1 else int(ties[self.rng.integers(len(ties))])

    def _choose(
        self, state: Sequence[float], values: Sequence[float] | None = None
    ) -> tuple[int, bool]:
        greedy = self.greedy(state, values)
        epsilon = self.learner.settings.epsilon if self.learning else 0.0
        if epsilon and self.rng.random() < epsilon:
            action = int(self.rng.integers(self.learner.actions))
            return action, action == greedy
        return greedy, True

    def start(self, state: Sequence[float]) -> int:
        """Begin an episode in `state`; returns the action to take."""
        self._index, self._trace = _NO_INDEX, _NO_TRACE
        self._state = tuple(state)
        self._action, _ = self._choose(self._state)
        return self._action

    def step(self, reward: float, state: Sequence[float] | None) -> int | None:
        """Learn from the reward of the last action and the state it led to (None: terminal).

        Returns the next action (None at a terminal state; call `start` for the next episode).
        An agent that does not learn only chooses.
        """
        if self._state is None:
            raise RuntimeError("call start() before step()")
        if not self.learning:
            if state is None:
                self._state = None
                return None
            self._state = tuple(state)
            self._action, _ = self._choose(self._state)
            return self._action
        learner = self.learner
        s = learner.settings
        step_size = s.alpha / learner.coder.active
        previous, action = self._state, self._action
        peng = s.traces != "watkins"
        if peng:  # (Peng needs all of the previous state's values, this one among them)
            previous_values = learner.values(previous)
            current = previous_values[action]
        else:
            current = learner.value(previous, action)
        if state is None:
            target_value = 0.0
            next_action, greedy = None, True
        else:
            state = tuple(state)
            values = learner.values(state)
            target_value = max(values)
            next_action, greedy = self._choose(state, values)  # the values before learning
        one_step = reward + s.gamma * target_value - current
        tiles = learner.coder.tiles(previous, action)
        weights = learner.weights
        if not peng:
            self._replace(tiles)
            self._apply(step_size * one_step)
            decay = s.gamma * s.lam if greedy else 0.0  # cut after an exploratory action
            self._decay(decay)
        else:  # Peng: traced pairs learn the difference of values, the current pair one step
            best_previous = max(previous_values)
            difference = reward + s.gamma * target_value - best_previous
            self._decay(s.gamma * s.lam)
            self._apply(step_size * difference)
            # one addition per tile in order, as often as a tile repeats (a hashed table can)
            np.add.at(weights, tiles, step_size * one_step)
            self._replace(tiles)
        self.last = Transition(action, greedy, one_step, self._index.size)
        if state is None:
            self._index, self._trace = _NO_INDEX, _NO_TRACE
            self._state = None
            return None
        assert next_action is not None  # (chosen above whenever state is not None)
        self._state, self._action = state, next_action
        return next_action

    def _replace(self, tiles: np.ndarray) -> None:
        """Replacing traces: the traces of these tiles become 1."""
        fresh = np.sort(tiles)  # np.unique, without its overhead: sorted, each index once
        if fresh.size > 1:
            distinct = fresh[1:] != fresh[:-1]
            if not distinct.all():  # (a hashed table can give two tiles one index)
                fresh = fresh[np.concatenate(([True], distinct))]
        index = self._index
        if index.size:
            marks = self.learner._marks  # one flag per weight, all False between calls
            marks[fresh] = True
            old = ~marks[index]  # the traced indices that are not among these tiles
            marks[fresh] = False
            self._index = np.concatenate((index[old], fresh))
            self._trace = np.concatenate((self._trace[old], np.ones(fresh.size)))
        else:
            self._index, self._trace = fresh, np.ones(fresh.size)

    def _apply(self, amount: float) -> None:
        """Every traced weight moves by `amount` times its trace (each index is there once)."""
        if self._index.size:
            self.learner.weights[self._index] += amount * self._trace

    def _decay(self, factor: float) -> None:
        if factor == 0.0:
            self._index, self._trace = _NO_INDEX, _NO_TRACE
            return
        trace = self._trace * factor
        keep = trace >= TRACE_FLOOR
        if keep.all():
            self._trace = trace
        else:
            self._index, self._trace = self._index[keep], trace[keep]
