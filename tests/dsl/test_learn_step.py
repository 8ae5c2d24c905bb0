"""The `learn` assignment step at run time: the state robots see, when they decide, what they
earn; and how a bad step is reported."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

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


def _cli(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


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


def test_learning_teams_have_the_papers_state_sizes():
    rules = Rules()
    assert len(resolve_team("market-ql").features(rules)) == 33
    assert len(resolve_team("market-ql-grid").features(rules)) == 18


def test_a_missing_model_says_how_to_train_one(tmp_path, capsys):
    text = LEARNER.replace("model: learner.npz", "model: nowhere.npz")
    path = tmp_path / "learner.yaml"
    path.write_text(text)
    code, _, err = _cli(capsys, "match", str(path), "go-to-ball", "--duration", "1", "--quiet")
    assert code == 2 and "no trained model" in err and "teamplay train" in err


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
