"""Outputs that cannot be written: one clear line and exit 2, checked before the work where it
can be, never a traceback, never a temporary file left behind, and the finished work kept.

The full and read-only disks are real file systems (tests/cli/disks.py): the kernel fails the
writes, whichever code makes them."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import pytest

from teamplay.cli.main import main
from teamplay.learn.qlambda import QLambda
from tests.cli.commands import experiment, failing_scenario, report_without_timing, tree
from tests.cli.disks import on_small_disk, teamplay


@pytest.fixture(scope="module")
def replay(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("replay") / "m.jsonl.gz"
    argv = ["match", "go-to-ball", "basic-team", "--duration", "2", "--quiet"]
    assert main([*argv, "--replay", str(path)]) == 0
    return path


def _writers(tmp_path: Path, replay: Path) -> dict[str, tuple[list[str], str]]:
    """Each command that writes, writing on the disk (`disk/`): its arguments, and its stdout's
    file when that is what it writes."""
    r = str(replay)
    small = ["--duration", "2", "--quiet"]
    return {
        "match --replay": (
            ["match", "go-to-ball", "basic-team", *small, "--replay", "disk/m.jsonl.gz"],
            "",
        ),
        "match --view": (
            ["match", "go-to-ball", "basic-team", *small, "--view", "disk/m.html"],
            "",
        ),
        "render --gif": (["render", r, "--gif", "disk/m.gif", "--quiet"], ""),
        "render --png": (["render", r, "--png", "disk/frames", "--quiet"], ""),
        "render --mp4": (["render", r, "--mp4", "disk/m.mp4", "--quiet"], ""),
        "view -o": (["view", r, "-o", "disk/m.html"], ""),
        "trace": (["trace", r, "--every-step"], "disk/trace.txt"),
        "train --out": (
            ["train", "market-ql", "--against", "go-to-ball", "--matches", "2", *small]
            + ["--out", "disk/m.npz"],
            "",
        ),
        "tournament --out": (
            ["tournament", "go-to-ball", "basic-team", "--seeds", "2", "--workers", "2", *small]
            + ["--out", "disk/t"],
            "",
        ),
        "reproduce --out": (
            ["reproduce", str(experiment(tmp_path)), "--workers", "2", *small, "--out", "disk/r"],
            "",
        ),
        "test --failures": (
            ["test", str(failing_scenario(tmp_path)), "--workers", "1", "--failures", "disk/f"],
            "",
        ),
    }


WRITERS = [
    "match --replay",
    "match --view",
    "render --gif",
    "render --png",
    "render --mp4",
    "view -o",
    "trace",
    "train --out",
    "tournament --out",
    "reproduce --out",
    "test --failures",
]


def _one_clear_line(run, reason: str) -> str:
    assert run.returncode == 2, run.err
    assert "Traceback" not in run.err and "Exception ignored" not in run.err, run.err
    # (ffmpeg prints its own "[out#0/mp4 @ ...]" lines on a failure: engine/render.py runs it)
    lines = [line for line in run.error_lines() if not line.startswith("[")]
    errors = [line for line in lines if line.startswith("teamplay: error:")]
    assert len(errors) == 1 and errors == lines[-1:], run.err
    assert "cannot write" in errors[0] and reason in errors[0], errors[0]
    assert run.temporaries() == [], run.temporaries()
    return errors[0]


@pytest.mark.parametrize("command", WRITERS)
def test_a_full_disk_is_one_clear_line_and_leaves_no_temporary_file(tmp_path, replay, command):
    writers = _writers(tmp_path, replay)
    assert list(writers) == WRITERS
    argv, stdout = writers[command]
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    run = on_small_disk(
        tmp_path, teamplay(*argv), size="4k", stdout=stdout, env={"TMPDIR": str(elsewhere)}
    )
    _one_clear_line(run, "No space left on device")


@pytest.mark.parametrize("command", [c for c in WRITERS if c != "trace"])  # (the shell opens
def test_a_read_only_folder_is_refused_before_the_work_starts(tmp_path, replay, command):
    argv, stdout = _writers(tmp_path, replay)[command]
    run = on_small_disk(tmp_path, teamplay(*argv), read_only=True, stdout=stdout)
    line = _one_clear_line(run, "Read-only file system")
    if not stdout:  # (what a command prints to a file is its work: it fails on the first line)
        assert "disk" in line
        assert run.out.strip() == "", "work was done before the output was checked"


def test_a_full_disk_after_the_training_writes_the_model_elsewhere_and_says_where(tmp_path):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    argv = ["train", "market-ql", "--against", "go-to-ball", "--matches", "1", "--duration", "2"]
    run = on_small_disk(
        tmp_path,
        teamplay(*argv, "--quiet", "--out", "disk/m.npz"),
        size="4k",
        env={"TMPDIR": str(elsewhere)},
    )
    line = _one_clear_line(run, "No space left on device")
    (folder,) = [p for p in elsewhere.iterdir() if not p.name.startswith("teamplay-locks-")]
    assert str(folder) in line and "1 finished match" in line
    kept = QLambda.load(folder / "m.npz")
    assert len(kept.extra["training"]["history"]) == 1
    assert main([*argv, "--quiet", "--out", str(tmp_path / "whole.npz")]) == 0
    assert (folder / "m.npz").read_bytes() == (tmp_path / "whole.npz").read_bytes()


def test_a_viewer_page_that_does_not_fit_keeps_the_replay_beside_it(tmp_path):
    argv = ["match", "go-to-ball", "basic-team", "--duration", "2", "--quiet"]
    run = on_small_disk(tmp_path, teamplay(*argv, "--view", "disk/m.html"), size="16k")
    line = _one_clear_line(run, "No space left on device")
    assert "the viewer page" in line and "disk/m.jsonl.gz is kept" in line
    assert [p.name for p in run.disk.iterdir()] == ["m.jsonl.gz"]
    assert main([*argv, "--replay", str(tmp_path / "m.jsonl.gz")]) == 0
    assert (run.disk / "m.jsonl.gz").read_bytes() == (tmp_path / "m.jsonl.gz").read_bytes()


def test_a_full_disk_during_a_tournament_keeps_the_finished_matches_and_resume_ends_the_same(
    tmp_path,
):
    argv = ["tournament", "go-to-ball", "basic-team", "--seeds", "2", "--duration", "1"]
    argv += ["--workers", "2", "--quiet"]
    assert main([*argv, "--out", str(tmp_path / "whole")]) == 0
    whole = tree(tmp_path / "whole")
    failures: set[str] = set()
    for size in ("4k", "8k", "12k", "16k", "20k"):
        run = on_small_disk(tmp_path, teamplay(*argv, "--out", "disk/t"), size=size)
        if run.returncode == 0:
            continue
        line = _one_clear_line(run, "No space left on device")
        assert "kept in" in line and "--resume" in line
        failures.add("tables" if "the tables" in line else "match")
        resumed = tmp_path / f"resumed-{size}"
        shutil.copytree(run.disk / "t", resumed)
        assert main([*argv, "--out", str(resumed), "--resume"]) == 0
        assert tree(resumed) == whole
    assert failures == {"tables", "match"}  # the disk filled both while playing and after


def test_a_full_disk_after_an_experiment_writes_the_report_elsewhere(tmp_path, monkeypatch):
    """The report is written last: when it fails, the trained models and played matches stand,
    and the report goes to a folder the error names."""
    from teamplay.apps import report

    real = report.write_text_atomically

    def full(path, text):
        if Path(path).name == "report.md" and "teamplay-kept" not in str(path):
            raise OSError(28, "No space left on device", str(path))
        real(path, text)

    monkeypatch.setattr(report, "write_text_atomically", full)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    out = tmp_path / "r"
    argv = ["reproduce", str(experiment(tmp_path)), "--duration", "2", "--workers", "1"]
    assert main([*argv, "--quiet", "--out", str(out)]) == 2
    (folder,) = tmp_path.glob("teamplay-kept-report-*")
    assert (folder / "report.md").exists() and not (out / "report.md").exists()
    monkeypatch.setattr(report, "write_text_atomically", real)
    assert main([*argv, "--quiet", "--out", str(out)]) == 0
    assert report_without_timing(folder / "report.md") == report_without_timing(out / "report.md")


@pytest.mark.parametrize(
    "argv",
    [
        ["match", "go-to-ball", "basic-team", "--replay", "{dir}"],
        ["match", "go-to-ball", "basic-team", "--view", "{dir}"],
        ["render", "{replay}", "--gif", "{dir}"],
        ["view", "{replay}", "-o", "{dir}"],
        ["train", "market-ql", "--against", "go-to-ball", "--matches", "1", "--out", "{dir}"],
    ],
    ids=lambda argv: " ".join(a for a in argv if a.startswith("-"))[:30] or argv[0],
)
def test_a_folder_where_a_file_is_meant_is_refused_before_the_work(tmp_path, replay, argv, capsys):
    folder = tmp_path / "a-folder.html"
    folder.mkdir()
    args = [a.format(dir=folder, replay=replay) for a in argv]
    assert main(args) == 2
    captured = capsys.readouterr()
    assert "is a folder, not a file" in captured.err and captured.out == ""
    assert list(folder.iterdir()) == []


@pytest.mark.parametrize(
    "argv",
    [
        ["match", "go-to-ball", "basic-team", "--replay", "{missing}/m.jsonl.gz"],
        ["render", "{replay}", "--mp4", "{missing}/m.mp4"],
        ["view", "{replay}", "-o", "{missing}/m.html"],
        [
            "train",
            "market-ql",
            "--against",
            "go-to-ball",
            "--matches",
            "1",
            "--out",
            "{missing}/m.npz",
        ],
    ],
    ids=lambda argv: argv[0],
)
def test_a_missing_folder_is_refused_before_the_work(tmp_path, replay, argv, capsys):
    args = [a.format(missing=tmp_path / "missing", replay=replay) for a in argv]
    assert main(args) == 2
    captured = capsys.readouterr()
    assert "does not exist" in captured.err and captured.out == ""
    assert not (tmp_path / "missing").exists()


@pytest.mark.parametrize("length", [300, 240])
def test_a_file_name_too_long_is_refused_before_the_work(tmp_path, capsys, length):
    """Too long for the file system, or for the temporary name it is first written under
    (240 bytes fit a file system, not with `.NAME.PID.xxxxxxxx` around them)."""
    name = tmp_path / ("m" * length + ".jsonl.gz")
    assert main(["match", "go-to-ball", "basic-team", "--replay", str(name)]) == 2
    captured = capsys.readouterr()
    assert f"the file name is too long ({length + 9} bytes; at most 229)" in captured.err
    assert captured.out == ""


def test_a_file_where_a_results_folder_is_meant_is_refused(tmp_path, capsys):
    taken = tmp_path / "results"
    taken.write_text("mine")
    argv = ["tournament", "go-to-ball", "basic-team", "--seeds", "1", "--out", str(taken)]
    assert main(argv) == 2
    assert "is a file, not a folder" in capsys.readouterr().err
    assert taken.read_text() == "mine"


def test_a_300_character_team_name_makes_file_names_that_fit(tmp_path, capsys):
    team = tmp_path / "long.yaml"
    source = (Path(__file__).parents[2] / "strategies" / "go-to-ball.yaml").read_text()
    team.write_text(source.replace("team: GoToBall", "team: " + "Long" * 75))
    out = tmp_path / "t"
    argv = ["tournament", str(team), "basic-team", "--seeds", "1", "--duration", "1"]
    assert main([*argv, "--workers", "1", "--quiet", "--out", str(out)]) == 0
    names = [p.name for p in out.rglob("*")]
    assert len(names) > 3 and max(len(os.fsencode(n)) for n in names) <= 255
    assert ("Long" * 75) in (out / "standings.csv").read_text()
