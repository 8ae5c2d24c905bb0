"""The checker: names, types, units, cycles, roles and broadcasts. Its diagnostics are the linter's.

`expressions` types every formula (with units); `team` checks the whole file's rules (lets,
behaviours, broadcasts, assignment, unused names); `learn` the `learn` step. The result records
the type of every expression node and the order in which lets are computed; the compiler uses
both, so a file that checks clean compiles.
"""

from __future__ import annotations

from ..strategy import Strategy
from .kinds import ANY, Checked
from .team import TeamChecker

DEFAULT_TEAM_SIZE = 5

__all__ = ["ANY", "Checked", "DEFAULT_TEAM_SIZE", "check"]


def check(strategy: Strategy, team_size: int = DEFAULT_TEAM_SIZE) -> Checked:
    """Check a loaded strategy; the result's diagnostics are sorted by position."""
    return TeamChecker(strategy, team_size).run()
