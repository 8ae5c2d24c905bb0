"""The learning study (`teamplay train --runs N`): watched runs learn what unwatched ones do, the
baseline plays the market's roles untrained, and the study's figures come with their intervals."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from teamplay.apps.study import StudyPlan, mean_interval, run_study
from teamplay.apps.training import Trainer
from teamplay.apps.watch import diagnostics_header, market_position
from teamplay.cli.main import main
from teamplay.dsl.teams import resolve_team
from teamplay.engine.rules import Rules
from teamplay.learn.qlambda import QLambda

RULES = Rules(duration=12.0)


def _trainer(path: Path, **options) -> Trainer:
    team = resolve_team("market-ql-grid")
    return Trainer(team, [resolve_team("market"), resolve_team("riy")], path, 3, RULES, **options)


def test_a_watched_run_learns_the_same_values_and_counts_its_decisions(tmp_path):
    _trainer(tmp_path / "plain.npz").run(3)
    watched = _trainer(tmp_path / "watched.npz", watch=True)
    watched.run(3)
    plain = QLambda.load(tmp_path / "plain.npz")
    seen = QLambda.load(tmp_path / "watched.npz")
    assert np.array_equal(plain.weights, seen.weights)
    assert plain.table.indices == seen.table.indices
    header = diagnostics_header(watched.team)
    rows = seen.extra["training"]["diagnostics"]
    assert len(rows) == 3 and all(len(r) == len(header) for r in rows)
    row = dict(zip(header, rows[0]))
    # three learning robots deciding every 0.5 s for 12 s: about 72 decisions
    assert 60 <= row["decisions"] <= 80
    shares = [row["chose_attacker"], row["chose_defender"], row["chose_support"]]
    assert sum(shares) == pytest.approx(1.0)
    assert 0 < row["explored"] < 0.3  # epsilon 0.05 of the decisions, about 2/3 of them new
    coverage = seen.extra["training"]["coverage"]
    assert len(coverage) == 18 and sum(coverage[0]) == sum(r[0] for r in rows)


def test_the_baseline_plays_the_market_role_and_learns_nothing(tmp_path):
    team = resolve_team("market-ql-grid")
    where = market_position(team, RULES)
    assert where == 2  # own_role, the role the market would give the robot
    baseline = _trainer(tmp_path / "base.npz", baseline=True)
    baseline.run(2)
    saved = QLambda.load(tmp_path / "base.npz")
    assert not saved.weights.any()  # untrained: nothing learned
    assert saved.extra["training"]["baseline"] is True
    row = dict(zip(diagnostics_header(team), saved.extra["training"]["diagnostics"][0]))
    assert row["differs"] == 0 and row["chose_attacker"] == 0  # the market's role, always
    assert row["chose_defender"] > 0 and row["chose_support"] > 0
    # a training run is not resumed as a baseline, nor the other way round
    with pytest.raises(Exception, match="baseline"):
        _trainer(tmp_path / "base.npz", resume=True, watch=True)


def test_mean_interval_is_students_t():
    mean, low, high = mean_interval([1.0, 2.0, 3.0])
    assert mean == 2.0
    assert high - mean == pytest.approx(4.303 * 1.0 / math.sqrt(3), rel=1e-3)
    assert math.isnan(mean_interval([5.0])[1])


def _plan(out: Path, runs: int = 2) -> StudyPlan:
    return StudyPlan(
        team="market-ql-grid",
        opponents=("market", "riy"),
        runs=runs,
        matches=4,
        seed=7,
        out=out,
        rules=Rules(duration=8.0),
        epoch=1,
    )


def test_a_stopped_study_resumes_to_the_same_bytes(tmp_path):
    (tmp_path / "whole").mkdir()
    (tmp_path / "cut").mkdir()
    run_study(_plan(tmp_path / "whole"), False, lambda done: None)

    def stop(done: int) -> None:
        if done >= 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(_plan(tmp_path / "cut"), False, stop)
    with pytest.raises(Exception, match="--resume"):
        run_study(_plan(tmp_path / "cut"), False, lambda done: None)
    run_study(_plan(tmp_path / "cut"), True, lambda done: None)
    for name in ("run-7.npz", "run-8.npz", "baseline-7.npz", "baseline-8.npz"):
        assert (tmp_path / "whole" / name).read_bytes() == (tmp_path / "cut" / name).read_bytes()


def test_train_runs_writes_the_curves_with_bands_and_says_the_rise(tmp_path, capsys):
    out = tmp_path / "study"
    out.mkdir()
    args = ["train", "market-ql-grid", "--against", "market", "riy", "--runs", "2"]
    args += ["--matches", "6", "--epoch", "1", "--duration", "3", "--seed", "7"]
    code = main([*args, "--out", str(out), "--quiet"])
    printed = capsys.readouterr().out
    assert code == 0
    assert "last 3 epochs minus first 3" in printed and "95% CI" in printed
    assert "trained minus baseline" in printed
    with open(out / "study.csv") as f:
        rows = list(csv.DictReader(f))
    pooled = [r for r in rows if r["kind"] == "trained" and r["opponent"] == "all"]
    assert [int(r["epoch"]) for r in pooled] == list(range(1, 7))
    assert all(float(r["low"]) <= float(r["mean"]) <= float(r["high"]) for r in pooled)
    assert {r["opponent"] for r in rows} == {"all", "MarketTeam", "RIYTeam"}
    assert {r["kind"] for r in rows} == {"trained", "baseline"}
    for name in ("study.png", "diagnostics.png", "study.md", "run-7.coverage.csv"):
        assert (out / name).exists()
    with open(out / "run-8.diagnostics.csv") as f:
        assert len(list(csv.DictReader(f))) == 6
