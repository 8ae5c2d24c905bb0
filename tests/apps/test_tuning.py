"""`teamplay tune` with tiny budgets: bad input is one line and exit 2; the same seed gives the
same study, continued or not; two processes share one study file; a killed run loses at most
its trial in flight and leaves the study file whole; the tuned file lints and plays by path."""

from __future__ import annotations

import csv
import os
import signal
import sqlite3
import subprocess
import sys
import time
from contextlib import closing
from pathlib import Path

import pytest

from teamplay.cli.main import main
from tests.processes import TEAMPLAY, in_session

pytest.importorskip("optuna")

# two params of the market's cost functions, one opponent, one seed from both ends: a trial is
# two short matches
TUNE = ["tune", "market", "--against", "go-to-ball", "--params", "mu1", "mu3", "--matches", "1"]
SHORT = [*TUNE, "--duration", "3", "--held-out", "0", "--workers", "1", "--quiet"]


def _one_line(capsys: pytest.CaptureFixture[str]) -> str:
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def _trials(study: Path) -> list[tuple[int, str, dict[str, float]]]:
    """(number, state, params) of every trial in a study file, read with plain SQLite."""
    with closing(sqlite3.connect(study)) as db:
        rows = db.execute("SELECT trial_id, number, state FROM trials ORDER BY number").fetchall()
        params = db.execute("SELECT trial_id, param_name, param_value FROM trial_params")
        by_trial: dict[int, dict[str, float]] = {}
        for trial_id, name, value in params.fetchall():
            by_trial.setdefault(trial_id, {})[name] = value
    return [(number, state, by_trial.get(trial_id, {})) for trial_id, number, state in rows]


def _tuned_values(path: Path) -> dict[str, float]:
    import yaml

    return {name: p["value"] for name, p in yaml.safe_load(path.read_text())["params"].items()}


def _run(tmp_path: Path, *extra: str) -> int:
    return main([*SHORT, "--out", str(tmp_path / "t.yaml"), *extra])


@pytest.mark.parametrize(
    ("extra", "says"),
    [
        (["--params", "lane"], "param `lane` has no `range`"),
        (["--params", "mu10"], "has no param `mu10`; did you mean `mu1`?"),
        (["--study", "junk.db"], "junk.db: not a study file"),
        (["--study", "cut.db"], "cut.db: the study file is unreadable"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, monkeypatch, extra, says):
    monkeypatch.chdir(tmp_path)
    Path("junk.db").write_text("not a database\n")
    whole = tmp_path / "whole.db"
    with closing(sqlite3.connect(whole)) as db:
        db.execute("CREATE TABLE studies (x)")
        db.executemany("INSERT INTO studies VALUES (?)", [("x" * 500,)] * 200)
        db.commit()
    Path("cut.db").write_bytes(whole.read_bytes()[:6000])
    assert main([*TUNE, "--trials", "1", *extra]) == 2
    line = _one_line(capsys)
    assert line.startswith("teamplay: error: ") and says in line, line
    assert not list(tmp_path.glob("*-tuned.yaml"))


def test_without_optuna_one_line_says_how_to_install_it(capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "optuna", None)  # (import optuna raises ImportError)
    assert main([*TUNE, "--trials", "1"]) == 2
    line = _one_line(capsys)
    assert "needs Optuna" in line and "pip install 'teamplay[tune]'" in line


def test_a_team_with_no_ranged_param_has_nothing_to_tune(tmp_path, capsys):
    team = tmp_path / "fixed.yaml"
    team.write_text("team: Fixed\nextends: go-to-ball\nparams:\n  speed: 1.0\n")
    assert main(["tune", str(team), "--against", "go-to-ball"]) == 2
    assert "has no param with a `range`: nothing to tune" in _one_line(capsys)


@pytest.fixture(scope="module")
def tuned(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder with a study of two trials (seed 7), its tuned file t.yaml and its report,
    with the tuned team played on one held-out seed."""
    folder = tmp_path_factory.mktemp("tuned")
    argv = [*SHORT, "--out", str(folder / "t.yaml"), "--study", str(folder / "s.db")]
    assert main([*argv, "--trials", "2", "--seed", "7", "--held-out", "1"]) == 0
    return folder


def test_a_study_file_of_other_options_is_not_continued(tuned, tmp_path, capsys):
    study = tmp_path / "s.db"
    study.write_bytes((tuned / "s.db").read_bytes())
    assert (
        _run(tmp_path, "--trials", "3", "--seed", "7", "--study", str(study), "--matches", "2") == 2
    )
    assert "holds a study with other matches than asked (it was matches 1)" in _one_line(capsys)
    assert _trials(study) == _trials(tuned / "s.db")


def test_the_same_seed_gives_the_same_study_continued_or_not(tuned, tmp_path):
    """Trial by trial the same params, whether the study ran at once or in two goes; another
    seed proposes others."""
    once, twice, other = tuned / "s.db", tmp_path / "b.db", tmp_path / "c.db"
    assert _run(tmp_path, "--trials", "1", "--study", str(twice), "--seed", "7") == 0
    assert _run(tmp_path, "--trials", "2", "--study", str(twice), "--seed", "7") == 0
    assert _run(tmp_path, "--trials", "1", "--study", str(other), "--seed", "8") == 0
    assert [t[:2] for t in _trials(once)] == [(0, "COMPLETE"), (1, "COMPLETE")]
    assert [t[2] for t in _trials(once)] == [t[2] for t in _trials(twice)]
    assert _trials(once)[0][2] != _trials(other)[0][2]


def test_the_tuned_file_extends_the_original_lints_clean_and_plays_by_path(tuned, capsys):
    out = tuned / "t.yaml"
    text = out.read_text()
    assert 'extends: "market"' in text and 'team: "MarketTeam tuned"' in text
    with (tuned / "t-report" / "trials.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    best = max(rows, key=lambda row: (float(row["value"]), -int(row["trial"])))
    assert _tuned_values(out) == {"mu1": float(best["mu1"]), "mu3": float(best["mu3"])}
    assert main(["lint", str(out)]) == 0
    assert main(["match", str(out), "go-to-ball", "--duration", "2"]) == 0
    assert "MarketTeam tuned" in capsys.readouterr().out
    report = (tuned / "t-report" / "report.md").read_text()
    assert f"## The best trial: #{best['trial']}" in report
    assert "Seed 10001 (never a tuning seed)" in report
    assert "| tuned v MarketTeam | 2 |" in report and "| original v GoToBall | 2 |" in report
    assert (tuned / "t-report" / "history.png").read_bytes()[:4] == b"\x89PNG"
    if len({row["value"] for row in rows}) > 1:  # (importances need trials that differ)
        assert (tuned / "t-report" / "importances.png").read_bytes()[:4] == b"\x89PNG"
    else:
        assert "too few finished trials that differ" in report


def _spawn(tmp_path: Path, *argv: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [*TEAMPLAY, *argv],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def test_two_processes_share_one_study(tmp_path):
    """Both run trials of one study file; no trial number or proposal twice; then the study
    holds the trials asked for, and the tuned file is the best of all of them."""
    study = tmp_path / "s.db"
    argv = [*TUNE, "--duration", "5", "--held-out", "0", "--workers", "1", "--quiet"]
    argv += ["--trials", "3", "--study", str(study)]
    both = [_spawn(tmp_path, *argv, "--out", str(tmp_path / f"{n}.yaml")) for n in "ab"]
    try:
        results = [p.communicate(timeout=240) for p in both]
    finally:
        for p in both:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
    assert [p.returncode for p in both] == [0, 0], results
    trials = _trials(study)
    numbers = [t[0] for t in trials]
    assert len(set(numbers)) == len(numbers)
    done = [t for t in trials if t[1] == "COMPLETE"]
    assert 3 <= len(done) <= 4  # (both may ask for the last one at once)
    params = [tuple(sorted(t[2].items())) for t in trials]
    assert len(set(params)) == len(params)
    with closing(sqlite3.connect(study)) as db:
        owners = db.execute(
            "SELECT DISTINCT value_json FROM trial_system_attributes WHERE key = 'teamplay:owner'"
        ).fetchall()
    assert len(owners) == 2  # each process played some of them
    # the last to finish saw every trial: a run asking for no more writes the best of all
    final = tmp_path / "final.yaml"
    assert main([*argv, "--out", str(final)]) == 0
    best_id = _best(study)
    assert _tuned_values(final) == dict(next(t[2] for t in trials if t[0] == best_id))


def _best(study: Path) -> int:
    with closing(sqlite3.connect(study)) as db:
        rows = db.execute(
            "SELECT t.number, v.value FROM trials t JOIN trial_values v USING (trial_id) "
            "WHERE t.state = 'COMPLETE'"
        ).fetchall()
    return max(rows, key=lambda row: (row[1], -row[0]))[0]


def test_a_killed_run_continued_loses_only_its_trial_in_flight(tmp_path):
    study = tmp_path / "s.db"
    argv = [*TUNE, "--duration", "5", "--held-out", "0", "--workers", "1", "--quiet"]
    argv += ["--trials", "3", "--study", str(study), "--out", str(tmp_path / "t.yaml")]
    process = _spawn(tmp_path, *argv)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and process.poll() is None:
            try:
                states = [t[1] for t in _trials(study)]
            except sqlite3.OperationalError:  # (not made yet)
                states = []
            if "COMPLETE" in states and "RUNNING" in states:
                break
            time.sleep(0.05)
        assert process.poll() is None, process.communicate()
        os.killpg(process.pid, signal.SIGKILL)
        process.communicate(timeout=30)
    finally:
        if process.poll() is None or in_session(process.pid):
            os.killpg(process.pid, signal.SIGKILL)
    with closing(sqlite3.connect(study)) as db:
        assert db.execute("PRAGMA integrity_check").fetchone() == ("ok",)
    before = {t[0]: t[2] for t in _trials(study) if t[1] == "COMPLETE"}
    assert 1 <= len(before) < 3
    assert main(argv) == 0
    after = _trials(study)
    assert {t[0]: t[2] for t in after if t[0] in before} == before  # kept as they were
    assert sum(1 for t in after if t[1] == "COMPLETE") == 3
    assert [t[1] for t in after].count("FAIL") <= 1  # the one in flight when it was killed
