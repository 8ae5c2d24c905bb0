"""teamplay's matches as PettingZoo environments, so any RL library can learn on them:
`soccer_v0` (docs/env.md)."""

from . import soccer_v0

__all__ = ["soccer_v0"]
