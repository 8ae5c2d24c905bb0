"""The environment's examples run as their docstrings say (the PPO one needs the `rl` extra and
is measured in docs/env.md instead)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _run(*args: str) -> str:
    done = subprocess.run(
        [sys.executable, *args], capture_output=True, text=True, timeout=300, check=False
    )
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    return done.stdout


def test_random_policy_plays_both_modes():
    out = _run(str(EXAMPLES / "env_random.py"))
    assert re.search(r"^roles: random role choices for market-ql-grid v riy, \d+:\d+", out, re.M)
    assert re.search(r"^motors: random motor commands v riy, \d+:\d+, reward -?\d", out, re.M)


def test_qlambda_through_the_environment_learns_and_reports_points():
    out = _run(str(EXAMPLES / "env_qlambda.py"), "--matches", "2", "--duration", "60")
    scores = re.findall(r"^match +\d+: (\d+):(\d+)$", out, re.M)
    assert len(scores) == 2
    first, second = map(int, re.search(r"first half (\d+), second half (\d+)", out).groups())
    assert {first, second} <= {0, 1, 3}  # one match each half: a loss, a draw or a win
