"""Tile coding for function approximation: CMAC over a state's features, and a table.

Like the tile coding of Sutton's software, in our own terms: `TileCoder` lays `tilings` offset
grids over the features (jointly, or each feature on its own), `Tabular` gives one value per
distinct state; both turn a (state, action) into weight indices through an `IndexTable`, first
come first numbered, then a stable hash once the table is full. The table is saved with the
weights, so a loaded model sees the same tiles.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import repeat
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Feature:
    """One state feature of a tile coder: its range and how many tiles span it."""

    low: float
    high: float
    tiles: int = 8

    def __post_init__(self) -> None:
        finite = math.isfinite(self.low) and math.isfinite(self.high)
        if not (finite and self.high > self.low) or not 1 <= self.tiles <= 1000:
            raise ValueError(
                f"feature needs finite high > low and tiles from 1 to 1000, got {self}"
            )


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
    """CRC-32 of the integers as text: the same in every process and on every machine."""
    return zlib.crc32(",".join(map(str, key)).encode())


class TileCoder:
    """CMAC: `tilings` grids over the features, each offset by a fraction of a tile.

    Joint coding tiles the whole state: tiling t is displaced by t·(1, 3, 5, ...)/tilings tiles
    along the features (the asymmetric offsets recommended for tile coding), so tilings do not
    line up along diagonals; a value is one tile per tiling. Separate coding tiles each feature
    on its own (tiling t displaced by t/tilings of a tile), as in Stone and Sutton's keepaway:
    a value is the sum over features, which generalises across everything else in the state.
    `active` is the number of tiles a (state, action) touches.
    """

    def __init__(
        self,
        features: Sequence[Feature],
        tilings: int,
        table: IndexTable,
        separate: bool = False,
    ):
        self.features = tuple(features)
        self.tilings = tilings
        self.separate = separate
        self.active = tilings * len(self.features) if separate else tilings
        self.table = table
        self._scale = [f.tiles / (f.high - f.low) for f in self.features]
        self._low = [f.low for f in self.features]
        self._top = [f.tiles for f in self.features]
        count = len(self.features)
        self._offsets = [[t * (2 * k + 1) / tilings for k in range(count)] for t in range(tilings)]
        self._memo: dict[tuple[float, ...], np.ndarray] = {}  # (action, *state) -> indices
        self._coords: dict[tuple[float, ...], Any] = {}  # state -> its tiles (see _coordinates)
        # separate coding: the feature and the tiling of each of a state's tiles, in order
        self._tile_feature = [k for k in range(count) for _ in range(tilings)]
        self._tile_tiling = list(range(tilings)) * count
        # and, per action, each (feature, tiling, tile)'s index once it has one (-1 before): a
        # few numpy operations find a whole state's tiles
        self._found: dict[int, np.ndarray] = {}
        self._shape: tuple[int, ...] | None = (count, tilings, max(self._top, default=0) + 1)
        if math.prod(self._shape) > 1 << 20:  # (huge tile counts: the index table alone)
            self._shape = None
        self._low_array, self._scale_array = np.array(self._low), np.array(self._scale)
        self._top_array = np.array(self._top, dtype=float)
        self._fractions = np.array([t / tilings for t in range(tilings)])
        self._rows = np.arange(count)[:, None]
        self._columns = np.arange(tilings)[None, :]

    def tiles(self, state: Sequence[float], action: int) -> np.ndarray:
        """The weight indices active for (state, action), one per tiling (and feature), as an
        integer array (what numpy indexes with, converted once).

        A learning step asks for the same few (state, action) pairs several times, so the
        last ones are remembered (a tile's index never changes once given). Tiles seen for the
        first time are numbered in the order of the state's tiles.
        """
        key = (action, *state)
        found = self._memo.get(key)
        if found is not None:
            return found
        coords = self._coords.get(key[1:])
        if coords is None:
            coords = self._coordinates(state)
            if len(self._coords) >= 16:
                self._coords.clear()
            self._coords[key[1:]] = coords
        if self.separate:
            # coords: (features, tilings) tiles; each tile's key (feature, tiling, action, tile)
            known = self._found.get(action)
            if known is None and self._shape is not None:
                known = self._found[action] = np.full(self._shape, -1, dtype=np.intp)
            found = None if known is None else known[self._rows, self._columns, coords]
            if found is None or found.min() < 0:  # tiles seen for the first time: in order
                keys = zip(self._tile_feature, self._tile_tiling, repeat(action), coords.flat)
                found = np.array(list(map(self.table.index, keys)), dtype=np.intp)
                found = found.reshape(coords.shape)
                if known is not None:
                    known[self._rows, self._columns, coords] = found
            found = found.ravel()
        else:
            # each tile's key, (tiling, action, *tiles), built and looked up by map (C loops)
            joint = [(t, action, *c) for t, c in enumerate(coords)]
            indices = list(map(self.table.indices.get, joint))
            if None in indices:  # tiles seen for the first time
                found = np.array(list(map(self.table.index, joint)), dtype=np.intp)
            else:
                found = np.array(indices, dtype=np.intp)
        if len(self._memo) >= 64:
            self._memo.clear()
        self._memo[key] = found
        return found

    def forget(self) -> None:
        """Drop the remembered indices (the index table was rolled back)."""
        self._memo.clear()
        self._found.clear()

    def _coordinates(self, state: Sequence[float]) -> Any:
        """A state's tiles: separate, an integer array of each feature's tile in each tiling
        (what `(value - low)·scale + t/tilings` rounds down to, the value clamped to its range,
        nan as the low end); joint, each tiling's tuple of tiles."""
        if self.separate:
            x = (np.array(state, dtype=float) - self._low_array) * self._scale_array
            x = np.where(x != x, 0.0, np.minimum(np.maximum(x, 0.0), self._top_array))
            return np.floor(x[:, None] + self._fractions).astype(np.intp)
        scaled = []
        for value, low, scale, top in zip(state, self._low, self._scale, self._top):
            x = (value - low) * scale
            scaled.append(0.0 if x != x else min(max(x, 0.0), top))  # nan, out of range
        floor = math.floor
        return [tuple([floor(x + o) for x, o in zip(scaled, offsets)]) for offsets in self._offsets]


class Tabular:
    """One value per distinct (rounded) state and action."""

    def __init__(self, table: IndexTable, digits: int = 6):
        self.table = table
        self.tilings = 1
        self.active = 1
        self.digits = digits

    def tiles(self, state: Sequence[float], action: int) -> np.ndarray:
        scale = 10**self.digits
        key = (action, *(_integer(float(v) * scale) for v in state))
        return np.array([self.table.index(key)], dtype=np.intp)


_NAN, _TOP = -(2**62), 2**62


def _integer(x: float) -> int:
    """A state value as a table key: rounded; inf, -inf and nan get keys of their own."""
    if x != x:
        return _NAN
    if x >= _TOP or x <= -_TOP:
        return _TOP if x > 0 else -_TOP
    return round(x)
