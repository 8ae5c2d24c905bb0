"""The assign-step kinds, one registry entry each (`base.Kind`): `player`, `rest`, `closest`,
`lowest`, `optimal`, `match` and `learn`, in the order the docs list them.

Importing this package registers them all; the stages read the registry (`KINDS`, `kind_of`)
from `base`.
"""

from __future__ import annotations

from . import learn, match, optimal, player, ranked, rest
from .base import KINDS, Field, Kind, Lowering, in_order, kind_of, register

__all__ = ["KINDS", "Field", "Kind", "Lowering", "kind_of", "register", "modules"]

modules = (player, ranked, match, rest, optimal, learn)
# the order the loader names their modes in and the docs list them
in_order(("player", "closest", "lowest", "rest", "match", "optimal", "learn"))
