"""The `learn` assignment step: the state robots see, when they decide, what they earn, and
training: reproducible, resumable, and safe to interrupt."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from teamplay.apps.training import Trainer, curve_path
from teamplay.cli.main import main
from teamplay.dsl.pipeline import compile_file
from teamplay.dsl.runtime.learner import RobotLearner
from teamplay.dsl.teams import resolve_team
from teamplay.dsl.vocabulary import FUNCTIONS
from teamplay.engine.match import Match
from teamplay.engine.rules import Rules
from teamplay.learn.qlambda import QLambda, Settings
from tests.pyteams import still

LEARNER = """\
team: Learner
roles:
  keeper: {move: toward(own_goal)}
  chase: {move: toward(ball), kick: can_kick}
  wait: {move: toward(own_goal)}
assign:
  - keeper: {player: 0}
  - learn:
      actions: [chase, wait]
      every: 1.0
      state:
        ball_cell: {value: cell(ball), range: [0, 12], tiles: 12}
        far: {each: opponents, value: dist(it) > 1, range: [0, 2], tiles: 2}
        mate: {each: teammates, value: it.player, range: [0, 5], tiles: 5}
      reward: {goal_for: 2, goal_against: -3, shaping: 0.25}
      learner: {approximator: cmac, tilings: 4, epsilon: 0.0}
      model: learner.npz
"""


def _team(tmp_path: Path, text: str = LEARNER):
    path = tmp_path / "learner.yaml"
    path.write_text(text)
    return compile_file(path)


def _decisions(monkeypatch):
    seen: list[tuple[int, tuple, float]] = []
    decide = RobotLearner.decide

    def recording(self, step, state, shaping):
        seen.append((step, state, shaping))
        return decide(self, step, state, shaping)

    monkeypatch.setattr(RobotLearner, "decide", recording)
    return seen


def test_the_state_is_the_declared_formulas_with_each_expanded_in_player_order(
    tmp_path, monkeypatch
):
    team = _team(tmp_path)
    team.learner, team.training = team.new_learner(), True
    seen = _decisions(monkeypatch)
    rules = Rules(duration=0.3, noise=0.0)

    def scenario(world):
        world.place_ball(0.9, 0.5)  # east of centre, on the north (left, seen attacking east) side

    Match(team, still(), rules=rules, seed=1, scenario=scenario).run()
    first = [state for step, state, _ in seen if step == 0]
    assert len(first) == 4  # players 1-4: the keeper step took player 0
    expected_cell = FUNCTIONS["cell"].call(
        complex(0.9, 0.5), 1.0, rules.half_length, rules.half_width
    )
    for player, state in zip(range(1, 5), first):
        assert len(state) == 1 + 5 + 4
        assert state[0] == expected_cell
        assert all(v in (True, False) for v in state[1:6])
        assert state[6:] == tuple(float(q) for q in range(5) if q != player)
    assert all(shaping == 0.25 for _, _, shaping in seen)


def test_robots_decide_every_interval_and_keep_their_role_between(tmp_path, monkeypatch):
    team = _team(tmp_path)
    team.learner, team.training = team.new_learner(), True
    seen = _decisions(monkeypatch)
    Match(team, still(), rules=Rules(duration=3.0), seed=2).run()
    steps = sorted({step for step, _, _ in seen})
    assert steps == [0, 20, 40, 60]  # every 1.0 s of 0.05 s steps


def test_a_goal_ends_every_open_episode_with_its_reward():
    learner = QLambda(Settings(approximator="tabular", epsilon=0.0, alpha=0.5), actions=2)
    robot = RobotLearner(learner.agent(np.random.default_rng(0)), [1, 2], 10, 2.0, -3.0)
    assert robot.due(0)
    assert robot.decide(0, (1.0,), 0.0) in (1, 2)
    assert not any(robot.due(k) for k in range(1, 10))  # asked every step, as a match does
    assert robot.due(10)
    assert learner.values((1.0,)) == [0.0, 0.0]  # nothing learned before the goal
    robot.goal(-1)
    assert not robot.agent.active
    assert min(learner.values((1.0,))) < 0  # the chosen role learned the -3
    assert robot.due(11)  # a new episode starts at the next step
    robot.decide(11, (1.0,), 0.0)
    robot.goal(+1)
    assert max(learner.values((1.0,))) > 0


def test_a_robot_returning_to_the_step_decides_at_once():
    learner = QLambda(Settings(approximator="tabular"), actions=2)
    robot = RobotLearner(learner.agent(np.random.default_rng(0)), [0, 1], 100, 1.0, -1.0)
    robot.due(0)
    robot.decide(0, (0.0,), 0.0)
    assert not robot.due(1)
    assert robot.due(5)  # steps 2-4 it was covered by an earlier step (the attacker, say)


def test_playing_a_model_learns_nothing_and_explores_never(tmp_path):
    team = _team(tmp_path)
    learner = team.new_learner()
    learner.weights[:100] = np.linspace(-1, 1, 100)
    learner.save(tmp_path / "learner.npz")
    team = _team(tmp_path)
    Match(team, still(), rules=Rules(duration=5.0), seed=3).run()
    again = QLambda.load(tmp_path / "learner.npz")
    assert np.array_equal(team.learner.weights, again.weights)


def _trainer(tmp_path, name, resume=False, seed=5):
    team = resolve_team("market-ql-grid")
    opponents = [resolve_team("go-to-ball"), resolve_team("basic-team")]
    rules = Rules(duration=15.0)
    return Trainer(
        team, opponents, tmp_path / name, seed=seed, rules=rules, resume=resume, checkpoint_every=2
    )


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


def _cli(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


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


def test_a_model_for_another_state_is_refused_with_the_reason(tmp_path, capsys):
    other = resolve_team("market-ql").new_learner()
    other.save(tmp_path / "ql.npz")
    code, _, err = _cli(
        capsys,
        "match",
        f"market-ql-grid={tmp_path / 'ql.npz'}",
        "riy",
        "--duration",
        "1",
        "--quiet",
    )
    assert code == 2
    assert "33 state values" in err and "18" in err and "Traceback" not in err


def test_a_missing_model_says_how_to_train_one(tmp_path, capsys):
    text = LEARNER.replace("model: learner.npz", "model: nowhere.npz")
    path = tmp_path / "learner.yaml"
    path.write_text(text)
    code, _, err = _cli(capsys, "match", str(path), "go-to-ball", "--duration", "1", "--quiet")
    assert code == 2 and "no trained model" in err and "teamplay train" in err


@pytest.mark.parametrize(
    "change, message",
    [
        ("      every: 1.0\n", "      every: -1\n"),
        (
            "learner: {approximator: cmac, tilings: 4, epsilon: 0.0}",
            "learner: {approximator: cmac, tilings: 4, epsilon: 1.5}",
        ),
        ("actions: [chase, wait]", "actions: [chase, wiat]"),
        ("actions: [chase, wait]", "actions: [chase]"),
        (
            "mate: {each: teammates, value: it.player, range: [0, 5], tiles: 5}",
            "mate: {each: teammate, value: it.player, range: [0, 5], tiles: 5}",
        ),
        (
            "        ball_cell: {value: cell(ball), range: [0, 12], tiles: 12}\n",
            "        ball_cell: cell(ball)\n",
        ),
    ],
)
def test_bad_learn_steps_are_reported_at_their_place(tmp_path, capsys, change, message):
    old, new = change, message
    path = tmp_path / "bad.yaml"
    path.write_text(LEARNER.replace(old, new))
    code, out, _ = _cli(capsys, "lint", str(path))
    assert code == 1
    first = next(t for t in out.splitlines() if t.startswith(str(path)) and "(warning)" not in t)
    line = next(
        i
        for i, text in enumerate(LEARNER.replace(old, new).splitlines(), 1)
        if new.strip().split(":")[0] in text
    )
    assert first.startswith(f"{path}:{line}:"), out


def test_reproduce_writes_the_report_with_every_table_and_figure(tmp_path, capsys):
    out = tmp_path / "rep"
    code, text, _ = _cli(
        capsys,
        "reproduce",
        "--out",
        str(out),
        "--matches",
        "2",
        "--train-matches",
        "2",
        "--duration",
        "8",
        "--workers",
        "1",
        "--quiet",
    )
    assert code == 0, text
    report = (out / "report.md").read_text()
    for name in ("SchemaNewHetero", "AIKHomoG", "RIYTeam", "MarketTeam", "MarketQL"):
        assert f"| {name} | 2 |" in report
    assert "95% CI" in report and "Fig. 6" in report
    for name in ("learning-curve.png", "opponent-cells.png", "opponent-cells.csv"):
        assert (out / name).exists()
    shares = [
        float(v)
        for row in (out / "opponent-cells.csv").read_text().splitlines()[1:]
        for v in row.split(",")[1:]
    ]
    assert len(shares) == 12 and math.isclose(sum(shares), 100.0, abs_tol=0.01)
    assert (out / "models" / "market-ql.npz").exists()


def test_wilson_interval_matches_known_values():
    from teamplay.apps.report import wilson

    low, high = wilson(60, 90)
    assert math.isclose(low, 0.5642, abs_tol=1e-4) and math.isclose(high, 0.7555, abs_tol=1e-4)
    assert wilson(0, 10)[0] == 0.0 and wilson(10, 10)[1] == 1.0


def test_learning_teams_have_the_papers_state_sizes():
    rules = Rules()
    assert len(resolve_team("market-ql").features(rules)) == 33
    assert len(resolve_team("market-ql-grid").features(rules)) == 18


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


def test_reproduce_with_the_shipped_models_skips_training(tmp_path, capsys):
    out = tmp_path / "shipped"
    code, text, _ = _cli(
        capsys,
        "reproduce",
        "--out",
        str(out),
        "--matches",
        "2",
        "--duration",
        "8",
        "--workers",
        "1",
        "--shipped-models",
        "--quiet",
    )
    assert code == 0, text
    report = (out / "report.md").read_text()
    assert "shipped with teamplay" in report and "--shipped-models" in report
    assert "| 6 | 50 |" in report  # the shipped model's own training record: six epochs
    assert not (out / "models").exists()
