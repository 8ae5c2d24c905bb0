"""Ctrl-C (SIGINT to the terminal's process group) and SIGTERM (to the command alone, as a
scheduler sends it) stop every command that runs workers: no process left after 5 s, no
traceback, exit 130 or 143, one line saying what was kept and how to continue; continuing
ends with the same files as a run that was never stopped."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from teamplay.apps.training import Trainer
from teamplay.cli.main import main
from teamplay.learn.qlambda import QLambda
from tests.cli.commands import experiment, report_without_timing, tree
from tests.processes import TEAMPLAY, in_session, settle

# (matches long enough that each run is still playing when the signal comes: a 600 s match
# of go-to-ball takes about a second, a learning team is slower)
TOURNAMENT = ["tournament", "go-to-ball", "basic-team", "--seeds", "4", "--duration", "600"]
TRAIN = ["train", "market-ql", "--against", "go-to-ball", "basic-team", "--matches", "4"]
TRAIN += ["--duration", "100"]
REPRODUCE = ["--train-matches", "4", "--matches", "4", "--duration", "80", "--workers", "2"]
HOW = {"SIGINT": (signal.SIGINT, 130), "SIGTERM": (signal.SIGTERM, 143)}


def _stopped(argv: list[str], ready: Callable[[int], bool], how: str, cwd: Path) -> tuple[str, str]:
    """Run teamplay, wait until `ready(its pid)`, stop it `how`; check that it ended as it
    should and left no process behind. Returns its stdout and stderr."""
    number, code = HOW[how]
    process = subprocess.Popen(
        [*TEAMPLAY, *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=cwd,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 120
        while not ready(process.pid) and process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert process.poll() is None, f"it ended before it was stopped: {process.stderr.read()}"
        if number == signal.SIGINT:
            os.killpg(process.pid, number)  # a terminal's Ctrl-C: the whole group
        else:
            os.kill(process.pid, number)  # a scheduler's SIGTERM: the command alone
        out, err = process.communicate(timeout=60)
        left = settle(process.pid)
    finally:
        if process.poll() is None or in_session(process.pid):
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == code, err
    assert "Traceback" not in err and "BrokenPipe" not in err, err
    assert left == [], f"processes still running: {left}"
    return out, err


def _last_line(err: str) -> str:
    return [line for line in err.replace("\r", "\n").splitlines() if line.strip()][-1]


@pytest.fixture(scope="module")
def whole_tournament(tmp_path_factory) -> dict[str, bytes]:
    out = tmp_path_factory.mktemp("whole") / "t"
    assert main([*TOURNAMENT, "--workers", "1", "--quiet", "--out", str(out)]) == 0
    return tree(out)


@pytest.mark.parametrize("how", HOW)
def test_a_stopped_tournament_keeps_its_matches_and_resumes_to_the_same_files(
    tmp_path, how, whole_tournament, capsys
):
    out = tmp_path / "t"
    progress = out / ".teamplay-progress"
    argv = [*TOURNAMENT, "--workers", "2", "--quiet", "--out", str(out)]
    _, err = _stopped(
        argv, lambda pid: progress.is_dir() and any(progress.glob("*.json")), how, tmp_path
    )  # (a whole note: a temporary one ends in its writer's pid and 8 letters)
    kept = len(list(progress.glob("*.json")))
    line = _last_line(err)
    assert f"{kept} of 4 matches kept in {out}" in line and "--resume" in line
    assert 1 <= kept < 4
    assert main([*TOURNAMENT, "--workers", "2", "--out", str(out), "--resume"]) == 0
    resumed = capsys.readouterr()
    assert f" {kept}/4 [" in resumed.err  # the bar starts where the stopped run had got to
    assert f"{4 - kept} matches in" in resumed.out or f"{4 - kept} match in" in resumed.out
    assert tree(out) == whole_tournament


@pytest.fixture(scope="module")
def whole_training(tmp_path_factory) -> Path:
    model = tmp_path_factory.mktemp("whole") / "m.npz"
    assert main([*TRAIN, "--quiet", "--out", str(model)]) == 0
    return model


def _same_model(a: Path, b: Path) -> None:
    assert a.read_bytes() == b.read_bytes()
    curve = lambda p: p.with_name(p.name.removesuffix(".npz") + ".curve.csv")  # noqa: E731
    assert curve(a).read_bytes() == curve(b).read_bytes()


@pytest.mark.parametrize("how", HOW)
def test_a_stopped_training_keeps_its_matches_and_resumes_to_the_same_model(
    tmp_path, how, whole_training
):
    model = tmp_path / "m.npz"
    _, err = _stopped(
        [*TRAIN, "--quiet", "--out", str(model)], lambda pid: model.exists(), how, tmp_path
    )
    kept = len(QLambda.load(model).extra["training"]["history"])
    line = _last_line(err)
    assert 1 <= kept < 4
    assert f"{kept} finished match" in line and "--resume" in line
    assert main([*TRAIN, "--quiet", "--out", str(model), "--resume"]) == 0
    _same_model(model, whole_training)


def test_a_killed_training_keeps_a_checkpoint_by_default(tmp_path, whole_training):
    """SIGKILL cannot be handled: what is kept is the last checkpoint, which a short run
    writes after every match."""
    model = tmp_path / "m.npz"
    process = subprocess.Popen(
        [sys.executable, "-m", "teamplay.cli.main", *TRAIN, "--quiet", "--out", str(model)],
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 120
        while not model.exists() and process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert process.poll() is None
        os.killpg(process.pid, signal.SIGKILL)
        process.wait(timeout=30)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert 1 <= len(QLambda.load(model).extra["training"]["history"]) < 4
    assert main([*TRAIN, "--quiet", "--out", str(model), "--resume"]) == 0
    _same_model(model, whole_training)


@pytest.mark.parametrize(("matches", "every"), [(3, 1), (25, 2), (50, 5), (500, 10)])
def test_the_default_checkpoint_interval_is_a_tenth_of_the_run_at_most_ten(matches, every):
    trainer = Trainer.__new__(Trainer)
    trainer.checkpoint_every = None
    assert trainer.every(matches) == every


EXPERIMENT = ["reproduce", "small.yaml", *REPRODUCE, "--quiet", "--out", "r"]


@pytest.fixture(scope="module")
def whole_experiment(tmp_path_factory) -> Path:
    """An experiment run to the end (the same relative paths as the stopped runs: the report
    names them)."""
    folder = tmp_path_factory.mktemp("whole")
    experiment(folder, 4)
    here = os.getcwd()
    os.chdir(folder)
    try:
        assert main(EXPERIMENT) == 0
    finally:
        os.chdir(here)
    return folder / "r"


def _same_experiment(out: Path, whole: Path) -> None:
    assert report_without_timing(out / "report.md") == report_without_timing(whole / "report.md")
    assert tree(out, leave_out=("report.md",)) == tree(whole, leave_out=("report.md",))


@pytest.mark.parametrize(
    ("how", "stage"), [("SIGTERM", "models"), ("SIGINT", "evaluation/.teamplay-progress")]
)
def test_a_stopped_reproduce_stops_its_workers_and_continues_to_the_same_report(
    tmp_path, how, stage, whole_experiment, capsys, monkeypatch
):
    """Stopped while it trains (two workers, one a team) or while it evaluates."""
    experiment(tmp_path, 4)
    out = tmp_path / "r"
    folder = out / stage
    ready = lambda pid: folder.is_dir() and any(folder.glob("*.*"))  # noqa: E731
    _, err = _stopped(EXPERIMENT, ready, how, tmp_path)
    line = _last_line(err)
    assert "r/models" in line and "run the same command again" in line
    assert not (out / "report.md").exists()
    if stage == "models":  # each worker wrote its checkpoint as it was stopped
        assert len(list(folder.glob("*.npz"))) == 2
    monkeypatch.chdir(tmp_path)
    assert main([a for a in EXPERIMENT if a != "--quiet"]) == 0
    resumed = capsys.readouterr().err
    if stage == "models":
        kept = sum(len(QLambda.load(m).extra["training"]["history"]) for m in folder.glob("*.npz"))
        assert f" {kept}/8 [" in resumed  # the training bar starts where it had got to
    _same_experiment(out, whole_experiment)


def test_a_stopped_scenario_run_stops_its_workers(tmp_path):
    scenario = tmp_path / "long.scenario.yaml"
    scenario.write_text(
        "defaults: {opponent: basic-team, rules: {duration: 600}}\n"
        "scenarios:\n"
        "  - {name: plays on, team: go-to-ball, seeds: 8, expect: [{at_end: goals_for >= 0}]}\n"
    )
    argv = ["test", str(scenario), "--workers", "2", "--failures", str(tmp_path / "f")]
    running = lambda pid: len(in_session(pid)) >= 3  # noqa: E731 (the command and two workers)
    _, err = _stopped(argv, running, "SIGTERM", tmp_path)
    assert "teamplay: terminated" in _last_line(err)


KILLED_WHILE_SAVING = """
import os, signal, sys
from matplotlib.figure import Figure
saved = Figure.savefig
def killed(self, name, **options):
    saved(self, name, **options)  # the curve's PNG is written under its temporary name,
    os.kill(os.getpid(), signal.SIGKILL)  # and the writer is killed before it is moved
Figure.savefig = killed
from teamplay.cli.main import main
sys.exit(main(sys.argv[1:]))
"""


def test_a_writer_killed_mid_write_leaves_a_temporary_file_the_next_write_removes(
    tmp_path, whole_training
):
    model = tmp_path / "m.npz"
    argv = [*TRAIN, "--quiet", "--out", str(model)]
    killed = subprocess.run([sys.executable, "-c", KILLED_WHILE_SAVING, *argv], cwd=tmp_path)
    assert killed.returncode == -signal.SIGKILL
    left = [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]
    assert len(left) == 1 and left[0].startswith(".m.curve.png."), left
    assert main([*argv, "--resume"]) == 0
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []
    _same_model(model, whole_training)


KILLED_WHILE_PLAYING = """
import os, signal, sys
from teamplay.engine.match import Match
act = Match.act
def killed(self, commands=None):
    if self.k == 300:  # the replay is half-written under its temporary name
        os.kill(os.getpid(), signal.SIGKILL)
    return act(self, commands)
Match.act = killed
from teamplay.cli.main import main
sys.exit(main(sys.argv[1:]))
"""


def test_a_match_killed_mid_replay_leaves_a_temporary_file_the_next_replay_removes(tmp_path):
    replay = tmp_path / "m.jsonl.gz"
    argv = ["match", "go-to-ball", "basic-team", "--duration", "30", "--quiet"]
    argv += ["--replay", str(replay)]
    killed = subprocess.run([sys.executable, "-c", KILLED_WHILE_PLAYING, *argv], cwd=tmp_path)
    assert killed.returncode == -signal.SIGKILL
    left = [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]
    assert len(left) == 1 and left[0].startswith(".m.jsonl.gz."), left
    assert not replay.exists()
    assert main(argv) == 0
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []
    assert replay.exists()
