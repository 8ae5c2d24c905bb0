"""Reading the TeamBots cross tables (tests/fixtures/fidelity/): the original program's, and
ours as benchmarks/cross_table.py plays it. A table is {"pairings": [{"teams": [a, b],
"matches": [{"seed", "west", "east", "score": [west, east]}, ...]}, ...]}."""

from __future__ import annotations

from pathlib import Path

FOLDER = Path(__file__).parent / "fixtures" / "fidelity"
ORIGINAL = FOLDER / "original_cross_table.json"
OURS = FOLDER / "cross_table.json"
GOAL_MARGIN = 3.0  # goals a match: how near our mean goal difference must be to the original's


def record(pairing: dict) -> dict:
    """Wins, draws, losses and goals of the pairing's first team, and its mean goal difference."""
    a = pairing["teams"][0]
    wins = draws = losses = scored = conceded = 0
    for match in pairing["matches"]:
        west, east = match["score"]
        mine, theirs = (west, east) if match["west"] == a else (east, west)
        scored, conceded = scored + mine, conceded + theirs
        wins, draws, losses = (
            wins + (mine > theirs),
            draws + (mine == theirs),
            losses + (mine < theirs),
        )
    n = len(pairing["matches"])
    return {
        "wins": wins,
        "draws": draws,
        "losses": losses,
        "for": scored,
        "against": conceded,
        "matches": n,
        "diff": (scored - conceded) / n if n else 0.0,
    }


def summary(r: dict) -> str:
    return f"{r['wins']}-{r['draws']}-{r['losses']} {r['for']}:{r['against']}"


def better(r: dict) -> int:
    """+1 when the first team won more matches, -1 when the second did, 0 for as many."""
    return (r["wins"] > r["losses"]) - (r["wins"] < r["losses"])


def compare(original: dict, ours: dict) -> tuple[list[dict], int, int]:
    """Each of the original's pairings beside ours: rows, the count with the same better team,
    and the count whose mean goal difference is within GOAL_MARGIN of the original's."""
    mine = {frozenset(p["teams"]): p for p in ours["pairings"]}
    rows = []
    for pairing in original["pairings"]:
        a, b = pairing["teams"]
        theirs = record(pairing)
        ours_pairing = mine[frozenset((a, b))]
        if ours_pairing["teams"][0] != a:
            ours_pairing = {"teams": [a, b], "matches": ours_pairing["matches"]}
        r = record(ours_pairing)
        rows.append(
            {
                "a": a,
                "b": b,
                "original": theirs,
                "ours": r,
                "same_winner": better(theirs) == better(r),
                "close": abs(theirs["diff"] - r["diff"]) <= GOAL_MARGIN,
            }
        )
    return rows, sum(r["same_winner"] for r in rows), sum(r["close"] for r in rows)
