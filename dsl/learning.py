"""Learners for role assignment: Q(λ) over tabular or CMAC (tile-coded) action values.

`QLambda` is Watkins's Q(λ) (traces cut after an exploratory action) or Peng's Q(λ) (traces never
cut; the current pair gets the one-step error, the traced pairs the difference of values), with
replacing traces and ε-greedy actions. The action values come from a `Tabular` table (one value
per distinct state and action) or a `TileCoder` (CMAC: several offset grids over the state, each
feature with its own resolution, tiles hashed into a fixed-size table through an index table
that is saved with the weights, so a loaded model sees the same tiles). The step size is divided
by the number of tilings, so α means the same for both.

Everything is seeded: same seed and same experience, same weights to the bit.
"""

from __future__ import annotations

import json
import math
import zipfile
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from teamplay.engine.errors import Place, TeamplayError
from teamplay.engine.files import atomic_output

FORMAT = "teamplay-model"
VERSION = 1
TRACE_FLOOR = 1e-4  # traces below this are dropped: Q(λ)'s cost stays bounded


class ModelError(TeamplayError):
    """Raised when a model file cannot be read or does not fit the learner that loads it."""


@dataclass(frozen=True)
class Feature:
    """One state feature of a tile coder: its range and how many tiles span it."""

    low: float
    high: float
    tiles: int = 8

    def __post_init__(self):
        if not self.high > self.low or self.tiles < 1:
            raise ValueError(f"feature needs high > low and tiles >= 1, got {self}")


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

    def __post_init__(self):
        for name, low, high in (("alpha", 0, 1), ("gamma", 0, 1), ("lam", 0, 1), ("epsilon", 0, 1)):
            value = getattr(self, name)
            if not low <= value <= high:
                raise ValueError(f"{name} must be in [{low}, {high}], got {value}")
        if self.traces not in ("watkins", "peng"):
            raise ValueError(f"traces must be watkins or peng, got {self.traces!r}")
        if self.approximator not in ("cmac", "tabular"):
            raise ValueError(f"approximator must be cmac or tabular, got {self.approximator!r}")
        if self.tilings < 1 or self.table_size < 1:
            raise ValueError("tilings and table_size must be 1 or more")


class IndexTable:
    """Tile coordinates to weight indices: first come, first numbered, then a stable hash.

    Like the index hash table of Sutton's tile coding software, in our own terms: a tile seen for
    the first time gets the next free index; once the table is full, tiles share indices by a
    hash that does not depend on Python's per-process hash seed. The mapping is saved with the
    weights.
    """

    def __init__(self, size: int):
        self.size = size
        self.indices: dict[tuple[int, ...], int] = {}
        self.overflowed = False

    def index(self, key: tuple[int, ...]) -> int:
        found = self.indices.get(key)
        if found is not None:
            return found
        if len(self.indices) < self.size:
            found = len(self.indices)
            self.indices[key] = found
            return found
        self.overflowed = True
        return _stable_hash(key) % self.size


def _stable_hash(key: tuple[int, ...]) -> int:
    h = 1469598103934665603  # FNV-1a, 64 bit, over the integers' decimal text
    for byte in ",".join(map(str, key)).encode():
        h = ((h ^ byte) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


class TileCoder:
    """CMAC: `tilings` grids over the features, each offset by a fraction of a tile.

    Tiling t is displaced by t·(1, 3, 5, ...)/tilings tiles along the features (the asymmetric
    offsets recommended for tile coding), so tilings do not line up along diagonals.
    """

    def __init__(self, features: Sequence[Feature], tilings: int, table: IndexTable):
        self.features = tuple(features)
        self.tilings = tilings
        self.table = table
        self._scale = [f.tiles / (f.high - f.low) for f in self.features]
        self._low = [f.low for f in self.features]
        self._top = [f.tiles for f in self.features]

    def tiles(self, state: Sequence[float], action: int) -> list[int]:
        """The weight indices active for (state, action): one per tiling."""
        scaled = []
        for value, low, scale, top in zip(state, self._low, self._scale, self._top):
            x = (value - low) * scale
            scaled.append(0.0 if x != x else min(max(x, 0.0), top))  # nan and out of range
        out = []
        tilings = self.tilings
        for t in range(tilings):
            coords = [t, action]
            for k, x in enumerate(scaled):
                coords.append(math.floor(x + t * (2 * k + 1) / tilings))
            out.append(self.table.index(tuple(coords)))
        return out


class Tabular:
    """One value per distinct (rounded) state and action."""

    def __init__(self, table: IndexTable, digits: int = 6):
        self.table = table
        self.tilings = 1
        self.digits = digits

    def tiles(self, state: Sequence[float], action: int) -> list[int]:
        key = (action, *(round(float(v) * 10**self.digits) for v in state))
        return [self.table.index(key)]


@dataclass
class Transition:
    """What the last step of learning did, for tests and diagnostics."""

    action: int
    greedy: bool
    error: float
    traces: int


class QLambda:
    """Q(λ) with replacing traces and ε-greedy actions over a tabular or tile-coded Q."""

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
            self.coder: TileCoder | Tabular = TileCoder(self.features, settings.tilings, self.table)
        else:
            self.coder = Tabular(self.table)
        self.weights = np.zeros(settings.table_size)
        self.traces: dict[int, float] = {}
        self.rng = np.random.default_rng(seed)
        self._state: tuple[float, ...] | None = None
        self._action = 0
        self.last: Transition | None = None

    # ----------------------------------------------------------------- values

    def value(self, state: Sequence[float], action: int) -> float:
        weights = self.weights
        return float(sum(weights[i] for i in self.coder.tiles(state, action)))

    def values(self, state: Sequence[float]) -> list[float]:
        return [self.value(state, a) for a in range(self.actions)]

    def greedy(self, state: Sequence[float]) -> int:
        values = self.values(state)
        best = max(values)
        ties = [a for a, v in enumerate(values) if v == best]
        return ties[0] if len(ties) == 1 else int(ties[self.rng.integers(len(ties))])

    def _choose(self, state) -> tuple[int, bool]:
        greedy = self.greedy(state)
        if self.settings.epsilon and self.rng.random() < self.settings.epsilon:
            action = int(self.rng.integers(self.actions))
            return action, action == greedy
        return greedy, True

    # ----------------------------------------------------------------- learning

    def start(self, state: Sequence[float]) -> int:
        """Begin an episode in `state`; returns the action to take."""
        self.traces.clear()
        self._state = tuple(state)
        self._action, _ = self._choose(self._state)
        return self._action

    def step(self, reward: float, state: Sequence[float] | None) -> int | None:
        """Learn from the reward of the last action and the state it led to (None: terminal).

        Returns the next action (None at a terminal state; call `start` for the next episode).
        """
        if self._state is None:
            raise RuntimeError("call start() before step()")
        s = self.settings
        step_size = s.alpha / self.coder.tilings
        previous, action = self._state, self._action
        current = self.value(previous, action)
        if state is None:
            target_value = 0.0
            next_action, greedy = None, True
        else:
            state = tuple(state)
            values = self.values(state)
            target_value = max(values)
            next_action, greedy = self._choose(state)
        one_step = reward + s.gamma * target_value - current
        tiles = self.coder.tiles(previous, action)
        if s.traces == "watkins":
            for i in tiles:  # replacing traces
                self.traces[i] = 1.0
            self._apply(step_size * one_step)
            decay = s.gamma * s.lam if greedy else 0.0  # cut after an exploratory action
            self._decay(decay)
        else:  # Peng: traced pairs learn the difference of values, the current pair one step
            best_previous = max(self.values(previous))
            difference = reward + s.gamma * target_value - best_previous
            self._decay(s.gamma * s.lam)
            self._apply(step_size * difference)
            for i in tiles:
                self.weights[i] += step_size * one_step
            for i in tiles:
                self.traces[i] = 1.0
        self.last = Transition(action, greedy, one_step, len(self.traces))
        if state is None:
            self.traces.clear()
            self._state = None
            return None
        self._state, self._action = state, next_action
        return next_action

    def _apply(self, amount: float) -> None:
        weights = self.weights
        for i, e in self.traces.items():
            weights[i] += amount * e

    def _decay(self, factor: float) -> None:
        if factor == 0.0:
            self.traces.clear()
            return
        self.traces = {i: e * factor for i, e in self.traces.items() if e * factor >= TRACE_FLOOR}

    # ----------------------------------------------------------------- files

    def state_dict(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "version": VERSION,
            "settings": asdict(self.settings),
            "actions": self.actions,
            "features": [asdict(f) for f in self.features],
            "index": [[list(k), v] for k, v in self.table.indices.items()],
        }

    def save(self, path: str | Path) -> None:
        """Write weights and index table atomically (a crash never leaves half a model)."""
        used = max(self.table.indices.values(), default=-1) + 1
        keep = self.weights.size if self.table.overflowed else used
        meta = np.array(json.dumps(self.state_dict(), sort_keys=True))
        with atomic_output(path, suffix=".npz") as temp:
            np.savez_compressed(temp, weights=self.weights[:keep], meta=meta)

    @classmethod
    def load(cls, path: str | Path, seed: int = 0) -> QLambda:
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as data:
                meta = json.loads(str(data["meta"]))
                weights = data["weights"]
        except FileNotFoundError:
            raise ModelError("no such model file", Place(str(path))) from None
        except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as exc:
            raise ModelError(f"not a teamplay model: {exc}", Place(str(path))) from None
        if meta.get("format") != FORMAT or meta.get("version") != VERSION:
            raise ModelError(f"not a {FORMAT} version {VERSION} file", Place(str(path)))
        learner = cls(
            Settings(**meta["settings"]),
            meta["actions"],
            [Feature(**f) for f in meta["features"]],
            seed,
        )
        learner.table.indices = {tuple(k): v for k, v in meta["index"]}
        learner.table.overflowed = (
            weights.size == learner.weights.size
            and len(learner.table.indices) >= learner.table.size
        )
        learner.weights[: weights.size] = weights
        return learner


@dataclass
class ChainWorld:
    """A test problem with a known answer: states 0..n-1, `left`/`right`, reward 1 at the end.

    Used by the tests; small enough to learn in a few hundred episodes.
    """

    length: int = 6
    slip: float = 0.0
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))

    def step(self, state: int, action: int) -> tuple[int | None, float]:
        move = 1 if action == 1 else -1
        if self.slip and self.rng.random() < self.slip:
            move = -move
        nxt = min(max(state + move, 0), self.length - 1)
        if nxt == self.length - 1:
            return None, 1.0
        return nxt, 0.0
