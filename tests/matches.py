"""Matches the tests look for: the first seed of a pairing that shows what a test needs."""

from __future__ import annotations

from functools import cache

from teamplay import Match, Rules, compile_file


@cache
def seed_with_a_goal(home: str, away: str, duration: float, seeds: int = 40) -> int:
    """The first seed from 1 whose match of `duration` seconds has a goal (a test of what a
    goal looks like needs one, whatever the engine's latest changes did to the scores)."""
    for seed in range(1, seeds + 1):
        result = Match(
            compile_file(home), compile_file(away), rules=Rules(duration=duration), seed=seed
        ).run()
        if result.home_goals + result.away_goals:
            return seed
    raise AssertionError(f"no goal in {seeds} matches of {home} v {away}, {duration} s each")
