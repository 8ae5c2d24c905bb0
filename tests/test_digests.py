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
def update(request):
    return request.config.getoption("--update-digests")


@pytest.mark.parametrize("match", digests.MATCHES, ids=lambda m: digests.match_key(*m))
def test_full_match_plays_the_same_bits(match, update):
    key = digests.match_key(*match)
    got = digests.match_digest(*match)
    if update:
        EXPECTED[key] = got
        digests.DIGESTS.write_text(json.dumps(EXPECTED, indent=1) + "\n")
    assert got == EXPECTED[key]


@pytest.mark.parametrize("run", digests.TRAININGS, ids=lambda t: digests.training_key(*t))
def test_short_training_writes_the_same_model_bytes(run, update):
    key = digests.training_key(*run)
    got = digests.training_digest(*run)
    if update:
        EXPECTED[key] = got
        digests.DIGESTS.write_text(json.dumps(EXPECTED, indent=1) + "\n")
    assert got == EXPECTED[key]
