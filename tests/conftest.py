from __future__ import annotations

# scenario files written to have mistakes (their diagnostics are golden tests): the teamplay
# pytest plugin would collect them as scenarios
collect_ignore_glob = ["dsl/golden/*.scenario.yaml", "apps/scenario_golden/*.scenario.yaml"]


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
