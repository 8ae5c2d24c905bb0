"""The TeamBots cross table on this engine beside the original program's (docs/fidelity.md).

tests/fixtures/fidelity/original_cross_table.json was played by TeamBots 2.0e itself;
cross_table.json is ours, written by `python benchmarks/cross_table.py --out ...` (the slow,
real check: it plays all 336 matches again), with the original's rules
(examples/teambots.rules.yaml). Here: that our table is of the same matches, played with those
rules, that it is still what the engine plays, and what it says against the acceptance of
docs/fidelity.md.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from teamplay import Match, compile_file
from teamplay.engine.rules import Rules, load_match_file
from tests.fidelity import ORIGINAL, OURS, compare

ORIGINAL_TABLE = json.loads(ORIGINAL.read_text())
OUR_TABLE = json.loads(OURS.read_text())
ROOT = Path(__file__).parents[1]


def _fixtures(table):
    return {
        frozenset(p["teams"]): sorted((m["seed"], m["west"], m["east"]) for m in p["matches"])
        for p in table["pairings"]
    }


def test_our_table_plays_the_original_tables_matches():
    """Every pairing of the seven teams, seeds 1-8, from both ends, on both engines."""
    theirs, ours = _fixtures(ORIGINAL_TABLE), _fixtures(OUR_TABLE)
    assert len(theirs) == 21
    assert ours == theirs
    assert all(len(matches) == 16 for matches in theirs.values())


def test_our_table_is_played_with_the_originals_rules():
    """The original senses exactly, turns every push and puts a stuck ball on the centre
    spot; the table was played so, with the rules file docs/fidelity.md gives for it."""
    rules = load_match_file(ROOT / "examples" / "teambots.rules.yaml").rules
    assert Rules().replace(**OUR_TABLE["rules"]) == rules
    assert (rules.noise, rules.kick_noise, rules.push_turn) == (0.0, 0.0, 0.1)
    assert (rules.free_ball_spot, rules.free_ball_clearance) == ("centre", 0.0)


@pytest.mark.parametrize(
    "pairing, match", [(0, 0), (5, 3), (15, 10), (20, 15)], ids=lambda v: str(v)
)
def test_our_table_is_what_the_engine_plays_now(pairing, match):
    """A few of its matches played again give its scores: the table is not stale."""
    played = OUR_TABLE["pairings"][pairing]["matches"][match]
    result = Match(
        compile_file(played["west"]),
        compile_file(played["east"]),
        rules=Rules().replace(**OUR_TABLE["rules"]),
        seed=played["seed"],
    ).run()
    assert [result.home_goals, result.away_goals] == played["score"]


def test_aik_homog_beats_both_schema_teams_as_in_the_original():
    """The issue this table was made for: AIKHomoG drew SchemaNewHetero here and lost to
    SchemaDemo, where the original beats both."""
    rows, _, _ = compare(ORIGINAL_TABLE, OUR_TABLE)
    for row in rows:
        if row["a"] == "aik-homog" and row["b"] in ("schema-new-hetero", "schema-demo"):
            assert row["same_winner"], row["b"]
            assert row["ours"]["wins"] > row["ours"]["losses"]


def test_the_tables_agree_as_the_acceptance_asks():
    """Of the 21 pairings, the same better team in at least 19 and the mean goal difference a
    match within 3 goals of the original's in at least 17."""
    _, same_winner, close = compare(ORIGINAL_TABLE, OUR_TABLE)
    assert same_winner >= 19
    assert close >= 17


def test_docs_report_the_tables_agreement():
    """docs/fidelity.md states how many pairings agree with the original, as the table gives
    them (the acceptance asks for 19 and 17 of 21)."""
    _, same_winner, close = compare(ORIGINAL_TABLE, OUR_TABLE)
    text = (ROOT / "docs" / "fidelity.md").read_text()
    assert f"the same better team in **{same_winner} of 21** pairings" in text
    assert f"within 3 goals of the original's in **{close} of 21**" in text
