"""Same behaviour, same bytes: full matches and short training runs keep their fingerprints.

`tests/digests.py` says what is fingerprinted. A change that alters how the shipped teams play
changes these on purpose: rewrite them with `pytest tests/test_digests.py --update-digests`,
then retrain the shipped models and re-run `teamplay reproduce` (docs/learning.md).
"""

from __future__ import annotations

import json

import pytest

from tests import digests

EXPECTED = json.loads(digests.DIGESTS.read_text())


@pytest.fixture(scope="module")
def keep(request):
    """Compare a digest with the recorded one (or, with --update-digests, record it)."""
    update = request.config.getoption("--update-digests")

    def check(key: str, got: str) -> None:
        if update:
            EXPECTED[key] = got
            digests.DIGESTS.write_text(json.dumps(EXPECTED, indent=1) + "\n")
        assert got == EXPECTED[key]

    return check


@pytest.mark.parametrize("match", digests.MATCHES, ids=lambda m: digests.match_key(*m))
def test_full_match_plays_the_same_bits(match, keep):
    keep(digests.match_key(*match), digests.match_digest(*match))


@pytest.mark.parametrize("run", digests.TRAININGS, ids=lambda t: digests.training_key(*t))
def test_short_training_writes_the_same_model_bytes(run, keep):
    keep(digests.training_key(*run), digests.training_digest(*run))
