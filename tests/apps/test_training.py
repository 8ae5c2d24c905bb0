"""Training: reproducible, resumable, safe to interrupt; `teamplay train` says what it did."""

from __future__ import annotations

from pathlib import Path

import pytest

from teamplay.apps.training import Trainer, curve_path
from teamplay.cli.main import main
from teamplay.dsl.teams import resolve_team
from teamplay.engine.match import Match
from teamplay.engine.rules import Rules
from teamplay.learn.qlambda import QLambda


def _trainer(tmp_path, name, resume=False, seed=5):
    team = resolve_team("market-ql-grid")
    opponents = [resolve_team("go-to-ball"), resolve_team("basic-team")]
    rules = Rules(duration=15.0)
    return Trainer(
        team, opponents, tmp_path / name, seed=seed, rules=rules, resume=resume, checkpoint_every=2
    )


def _cli(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_training_is_reproducible_and_resumes_bit_for_bit(tmp_path):
    _trainer(tmp_path, "a.npz").run(4)
    _trainer(tmp_path, "b.npz").run(4)
    _trainer(tmp_path, "c.npz").run(2)
    _trainer(tmp_path, "c.npz", resume=True).run(4)
    a, b, c = ((tmp_path / f"{n}.npz").read_bytes() for n in "abc")
    assert a == b == c
    assert curve_path(tmp_path / "a.npz").read_text() == curve_path(tmp_path / "c.npz").read_text()
    history = QLambda.load(tmp_path / "a.npz").extra["training"]["history"]
    assert [side for _, side, _, _ in history] == ["west", "west", "east", "east"]
    assert [o for o, _, _, _ in history] == ["GoToBall", "BasicTeam"] * 2
    _trainer(tmp_path, "d.npz", seed=6).run(4)
    assert (tmp_path / "d.npz").read_bytes() != a


def test_ctrl_c_keeps_every_finished_match_and_undoes_the_one_cut_short(tmp_path, monkeypatch):
    _trainer(tmp_path, "whole.npz").run(3)
    trainer = _trainer(tmp_path, "cut.npz")
    calls = {"n": 0}
    run = Match.run

    def interrupted(self, progress=None):
        calls["n"] += 1
        if calls["n"] == 4:  # the fourth match: let it learn half a match, then Ctrl-C

            def stop(done, total):
                if done > total // 2:
                    raise KeyboardInterrupt

            return run(self, stop)
        return run(self, progress)

    monkeypatch.setattr(Match, "run", interrupted)
    with pytest.raises(KeyboardInterrupt):
        trainer.run(10)
    assert len(QLambda.load(tmp_path / "cut.npz").extra["training"]["history"]) == 3
    assert (tmp_path / "cut.npz").read_bytes() == (tmp_path / "whole.npz").read_bytes()


def test_train_command_reports_what_it_did_and_refuses_to_overwrite(tmp_path, capsys):
    model = str(tmp_path / "grid.npz")
    args = [
        "train",
        "market-ql-grid",
        "--against",
        "go-to-ball",
        "--matches",
        "2",
        "--duration",
        "10",
        "--out",
        model,
        "--quiet",
    ]
    code, out, _ = _cli(capsys, *args)
    assert code == 0
    assert "2 matches" in out and "grid.curve.csv" in out and "grid.curve.png" in out
    assert Path(model).exists() and (tmp_path / "grid.curve.png").exists()
    code, _, err = _cli(capsys, *args)
    assert code == 2 and "--resume" in err and "grid.npz" in err
    code, _, err = _cli(capsys, *args[:-1], "--resume", "--seed", "9")
    assert code == 2 and "seed" in err and "Traceback" not in err
    code, out, _ = _cli(capsys, *args, "--resume")
    assert code == 0 and "already" in out


def test_training_a_team_without_a_learn_step_is_a_clear_error(tmp_path, capsys):
    code, _, err = _cli(
        capsys,
        "train",
        "riy",
        "--against",
        "market",
        "--matches",
        "1",
        "--out",
        str(tmp_path / "x.npz"),
    )
    assert code == 2 and "no `learn` step" in err


def test_ctrl_c_in_teamplay_train_keeps_the_finished_matches(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    model = tmp_path / "grid.npz"
    command = [
        sys.executable,
        "-m",
        "teamplay.cli.main",
        "train",
        "market-ql-grid",
        "--against",
        "go-to-ball",
        "--matches",
        "500",
        "--duration",
        "20",
        "--checkpoint-every",
        "1",
        "--out",
        str(model),
        "--quiet",
    ]
    process = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True
    )
    try:
        deadline = time.monotonic() + 60
        while not model.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        os.killpg(process.pid, signal.SIGINT)
        _, err = process.communicate(timeout=30)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == 130
    text = err.decode()
    assert "kept in" in text and "--resume" in text and "Traceback" not in text
    kept = len(QLambda.load(model).extra["training"]["history"])
    assert 1 <= kept < 500
    assert f"{kept} finished match" in text


@pytest.mark.parametrize("name", ["market-ql", "market-ql-grid"])
def test_shipped_models_fit_their_teams_and_record_the_documented_command(name):
    from teamplay.apps.experiments import find_experiment, load_experiment

    TRAINING_OPPONENTS = load_experiment(find_experiment("paper")).train_against
    from teamplay.dsl.teams import strategies_folder

    team = resolve_team(name)
    learner = QLambda.load(strategies_folder() / "models" / f"{name}.npz")
    assert learner.features == team.new_learner().features
    record = learner.extra["training"]
    opponents = [resolve_team(o).name for o in TRAINING_OPPONENTS]
    assert (record["team"], record["opponents"], record["seed"]) == (team.name, opponents, 1)
    assert record["duration"] == Rules().duration and len(record["history"]) == 500
    docs = (Path(__file__).parents[2] / "docs" / "learning.md").read_text()
    assert "--against " + " ".join(TRAINING_OPPONENTS) + " --matches 500 --seed 1" in docs


def test_a_tournament_plays_a_learning_team_with_the_model_it_is_given(tmp_path, capsys):
    model = tmp_path / "grid.npz"
    train = ["train", "market-ql-grid", "--against", "go-to-ball", "--matches", "1"]
    assert main([*train, "--duration", "5", "--out", str(model), "--quiet"]) == 0
    capsys.readouterr()
    code, out, err = _cli(
        capsys,
        "tournament",
        f"market-ql-grid={model}",
        "go-to-ball",
        "--seeds",
        "1",
        "--duration",
        "5",
        "--workers",
        "1",
        "--quiet",
    )
    assert code == 0, err
    assert "MarketQLGrid" in out and "GoToBall" in out
    code, _, err = _cli(
        capsys, "tournament", f"market-ql-grid={tmp_path / 'none.npz'}", "go-to-ball", "--quiet"
    )
    assert code == 2 and "no such model file" in err


def test_sigterm_while_the_curve_png_is_written_waits_for_it_and_leaves_no_temporary_file(
    tmp_path, monkeypatch
):
    """SIGTERM (as `kill` sends it) in the middle of a checkpoint: the model and both curve
    files are written whole, nothing is left under a temporary name, and then it stops."""
    import os
    import signal

    from matplotlib.figure import Figure

    from teamplay.util.stopping import Terminated, sigterm_raises

    _trainer(tmp_path, "whole.npz").run(2)
    savefig = Figure.savefig

    def killed_while_saving(self, name, **options):
        os.kill(os.getpid(), signal.SIGTERM)  # arrives while the PNG is being written
        savefig(self, name, **options)

    monkeypatch.setattr(Figure, "savefig", killed_while_saving)
    trainer = _trainer(tmp_path, "cut.npz")
    with pytest.raises(Terminated), sigterm_raises():
        trainer.run(2)
    assert len(QLambda.load(tmp_path / "cut.npz").extra["training"]["history"]) == 2
    assert (tmp_path / "cut.npz").read_bytes() == (tmp_path / "whole.npz").read_bytes()
    png = curve_path(tmp_path / "cut.npz").with_suffix(".png")
    assert png.read_bytes() == curve_path(tmp_path / "whole.npz").with_suffix(".png").read_bytes()
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []
