"""Seeds and counts at the edges: each bounded where it is read (`OPTION_RANGES` in
engine/rules.py, beside the rules' ranges), one line and exit 2 past the bound; every seed in
range round-trips through a replay exactly."""

from __future__ import annotations

import gzip
import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from teamplay.cli.main import main
from teamplay.engine.rules import MAX_SEED, OPTION_RANGES
from teamplay.util.locks import lock_path

SMALL = ["--duration", "1", "--quiet"]


def _one_error(err: str) -> str:
    assert "Traceback" not in err
    (line,) = [line for line in err.splitlines() if "error" in line]
    return line


@pytest.mark.parametrize("seed", ["99999999999999999999999", str(2**53), "-1", "1" * 5000])
def test_a_match_seed_past_the_seed_range_is_one_line_before_the_replay(tmp_path, capsys, seed):
    replay = tmp_path / "x.jsonl.gz"
    argv = ["match", "go-to-ball", "basic-team", *SMALL, "--seed", seed, "--replay", str(replay)]
    assert main(argv) == 2
    line = _one_error(capsys.readouterr().err)
    assert "argument --seed: must be" in line and (
        "9,007,199,254,740,991" in line or "30 dig" in line
    )
    assert not replay.exists() and list(tmp_path.iterdir()) == []


def test_the_largest_seed_round_trips_through_a_replay(tmp_path):
    replay = tmp_path / "x.jsonl.gz"
    argv = ["match", "go-to-ball", "basic-team", *SMALL, "--seed", str(MAX_SEED)]
    assert main([*argv, "--replay", str(replay)]) == 0
    header = json.loads(gzip.decompress(replay.read_bytes()).splitlines()[0])
    assert header["seed"] == MAX_SEED and isinstance(header["seed"], int)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["tournament", "go-to-ball", "basic-team", "--seeds", "100000000"], "--seeds: must be"),
        (["tournament", "go-to-ball", "basic-team", "--workers", "100000"], "--workers: must be"),
        (["test", "x.scenario.yaml", "--workers", "1000"], "--workers: must be 1 to 256"),
        (["reproduce", "--matches", "10000000000"], "--matches: must be 1 to 1,000,000"),
        (["reproduce", "--seed", str(2**64)], "--seed: must be"),
        (["train", "market-ql", "--against", "riy", "--matches", "1", "--seed", "1e3"], "--seed"),
    ],
)
def test_counts_and_seeds_past_their_bounds_are_one_line_before_any_work(argv, message, capsys):
    started = time.perf_counter()
    assert main(argv) == 2
    assert message in _one_error(capsys.readouterr().err)
    assert time.perf_counter() - started < 60  # (it did not grow a fixture list: it stopped)


def test_the_bounds_are_in_the_ranges_table_and_the_docs():
    docs = (Path(__file__).parents[2] / "docs" / "engine.md").read_text()
    for name, allowed in OPTION_RANGES.items():
        assert f"`{name}`" in docs, name
        assert allowed.whole and allowed.low >= 0


TOURNAMENT = ["tournament", "go-to-ball", "basic-team", "--seeds", "4", "--duration", "600"]


def test_two_tournaments_into_one_folder_at_once_the_second_is_refused(tmp_path):
    """Two runs, as two users would start them: the first holds the folder; the second is one
    line and exit 2 and leaves the first's files alone."""
    out = tmp_path / "t"
    first = subprocess.Popen(
        [sys.executable, "-m", "teamplay", *TOURNAMENT, "--workers", "1", "--quiet"]
        + ["--out", str(out)],
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 60
        while not lock_path(out).exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        second = subprocess.run(
            [sys.executable, "-m", "teamplay", *TOURNAMENT, "--quiet", "--out", str(out)],
            capture_output=True,
            text=True,
        )
        assert second.returncode == 2, second.stderr
        assert "another teamplay run is writing there now" in _one_error(second.stderr)
        assert first.poll() is None  # the first goes on
    finally:
        first.terminate()
        first.wait(timeout=60)
    assert first.returncode == 143
    assert not lock_path(out).exists()
