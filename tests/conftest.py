from __future__ import annotations


def pytest_addoption(parser):
    parser.addoption(
        "--update-golden",
        action="store_true",
        help="rewrite the golden files of diagnostics tests from current output",
    )
    parser.addoption(
        "--update-digests",
        action="store_true",
        help="rewrite tests/digests.json from how the shipped teams play now",
    )
