"""The decision trace: what a replay says a robot decided is what its compiled team decided."""

from __future__ import annotations

from pathlib import Path

import pytest

from teamplay.dsl.pipeline import compile_file
from teamplay.dsl.runtime.records import OptimalRecord, RankedRecord, encode
from teamplay.dsl.teams import shipped_teams
from teamplay.dsl.trace import read_trace
from teamplay.engine.match import Match
from teamplay.engine.replay import ReplayWriter, read_replay
from teamplay.engine.rules import Rules

RULES = Rules(duration=25)
ROOT = Path(__file__).resolve().parents[2]
TOLERANCE = 1  # thousandths: a key and a margin rounded apart may differ in the last digit


class Untraced:
    """Every robot's role and place after every step, from controllers that do not trace."""

    wants_notes = False

    def __init__(self):
        self.match = None
        self.roles: list[list[str]] = []
        self.places: list[list[float]] = []

    def start(self, header, world):
        pass

    def frame(self, world, step, time, score, events, notes):
        assert notes == []  # nobody asked: no trace is made
        self.roles.append([c.role for c in self.match.controllers])
        self.places.append([*world.x, *world.y, world.ball_x, world.ball_y])

    def finish(self, result):
        pass


class Traced(ReplayWriter):
    """A replay writer that also keeps the places, to compare with an untraced match."""

    def __init__(self, path):
        super().__init__(path)
        self.places: list[list[float]] = []

    def frame(self, world, step, time, score, events, notes):
        super().frame(world, step, time, score, events, notes)
        self.places.append([*world.x, *world.y, world.ball_x, world.ball_y])


def _teams(home, away):
    return compile_file(shipped_teams()[home]), compile_file(shipped_teams()[away])


@pytest.fixture(scope="module")
def market_v_riy(tmp_path_factory):
    """market v riy, seed 1, played untraced and traced (replay)."""
    path = tmp_path_factory.mktemp("trace") / "m.jsonl.gz"
    log = Untraced()
    match = Match(*_teams("market", "riy"), rules=RULES, seed=1, recorder=log)
    log.match = match
    match.run()
    writer = Traced(path)
    Match(*_teams("market", "riy"), rules=RULES, seed=1, recorder=writer).run()
    return log, writer, read_trace(path)


def _roles(trace):
    """Each frame's role names, robot by robot, as the replay's trace gives them."""
    out = []
    for records in trace.frames:
        out.append(
            [None if r is None else trace.team_of(i).roles[r.role] for i, r in enumerate(records)]
        )
    return out


def test_the_typed_records_are_the_records_the_replay_holds(market_v_riy):
    """The reader's records, written back as the replay writes them, are the file's `why`."""
    import msgspec
    import orjson

    _, _, trace = market_v_riy
    current: list = [None] * 10
    for frame, records in zip(trace.replay.frames, trace.frames):
        for key, raw in frame.get("trace", {}).items():
            change = msgspec.json.decode(raw)  # (the reader keeps each record raw)
            if "why" in change:
                current[int(key)] = change["why"]
        for i, record in enumerate(records):
            if record is not None and current[i] is not None:
                assert [orjson.loads(orjson.dumps(encode(r))) for r in record.why] == current[i]


def test_tracing_changes_nothing_the_match_does(market_v_riy):
    log, writer, _ = market_v_riy
    assert writer.places == log.places  # bit for bit, every step


def test_the_roles_in_the_replay_are_the_roles_the_controllers_gave_themselves(market_v_riy):
    log, _, replay = market_v_riy
    traced = _roles(replay)
    assert traced[0] == [None] * 10  # the formation: nobody has decided yet
    assert traced[1:] == log.roles
    seen = {role for step in log.roles for role in step[:5]}
    assert {"goalie", "attacker", "defender", "support"} <= seen  # a market that moves roles


def _winners_give_the_role(record, team, player):
    """The role the trace's auction steps give `player`, in plan order, or None."""
    for entry in record.why:
        step = team.steps[entry.step]
        if isinstance(entry, OptimalRecord):
            for role, q in entry.given:
                if q == player:
                    return team.roles[role]
        elif isinstance(entry, RankedRecord) and player in entry.winners:
            return step.roles[0]
    return None


def test_every_role_is_the_one_its_auction_steps_gave(market_v_riy):
    _, _, trace = market_v_riy
    replay = trace.replay
    for side, team in zip(("west", "east"), trace.teams):
        names = [s.kind for s in team.steps]
        for records in trace.frames[1:]:
            for record, info in zip(records, replay.robots):
                if info["side"] != side:
                    continue
                role = team.roles[record.role]
                given = _winners_give_the_role(record, team, info["player"])
                if given is not None:
                    assert role == given
                else:  # no ranked step chose it: a `player` or `rest` step did
                    kinds = [names[k] for k, s in enumerate(team.steps) if role in s.roles]
                    assert set(kinds) & {"player", "rest"}, (side, info, role, record)


def _key(value):
    return float("inf") if value is None else value


def test_the_prices_are_the_ones_broadcast_and_the_lowest_wins(market_v_riy):
    """For market's `lowest` steps: the winner's price is no higher than the best rival's, and
    every price, mine too, is what that robot broadcast the step before (every message
    arrives: no loss), less the hysteresis for the robot that claimed the role: every robot
    ranks the same numbers."""
    _, _, trace = market_v_riy
    team = trace.teams[0]
    decisions = trace.frames
    checked = 0
    for k in range(2, len(decisions)):
        before, now = decisions[k - 1], decisions[k]
        for player in range(5):
            for entry in now[player].why:
                step = team.steps[entry.step]
                if step.kind != "lowest":
                    continue
                assert isinstance(entry, RankedRecord)
                winners, keys = entry.winners, entry.keys
                rival, rival_key = entry.rival, entry.rival_key
                mine, held, margin = entry.mine, entry.held, entry.margin
                assert not entry.sensed
                assert _key(keys[0]) <= _key(rival_key)
                cost = step.by
                assert mine == before[player].sent[cost]
                for q, key in [
                    (q, k) for q, k in ((rival, rival_key), (winners[0], keys[0])) if q >= 0
                ]:
                    heard = before[q].sent[cost] - (margin if q in held else 0)
                    assert abs(key - heard) <= TOLERANCE
                checked += 1
    assert checked > 1000


def test_the_header_describes_each_teams_decisions(market_v_riy):
    _, _, trace = market_v_riy
    replay = trace.replay
    market, riy = replay.header["teams"]
    assert market["team"] == "MarketTeam" and market["file"] == "strategies/market.yaml"
    assert [s["kind"] for s in market["steps"]] == ["player", "lowest", "lowest", "rest"]
    assert market["steps"][1] | {"at": "?"} == {
        "kind": "lowest",
        "roles": ["attacker"],
        "count": 1,
        "by": "c_es",
        "at": "?",
    }
    assert market["broadcast"] == ["c_es", "c_defend"]
    # a record's branch lies under its role, and its file and line are the case (or the
    # behaviour) that made the command
    used = set()
    for records in list(replay.decisions())[1:]:
        for record in records[:5]:
            path, file, line = market["branches"][record["branch"]]
            assert path.split(" > ")[0] == market["roles"][record["role"]]
            text = (ROOT / file).read_text().splitlines()[line - 1].strip()
            last = path.split(" > ")[-1]
            assert text.startswith("- ") or text == f"{last}:", (path, text)
            used.add(record["branch"])
    assert len(used) >= 4
    assert riy["team"] != market["team"]


def test_a_learning_team_records_its_action_values(tmp_path):
    path = tmp_path / "m.jsonl.gz"
    teams = _teams("market-ql-grid", "riy")
    Match(*teams, rules=Rules(duration=5), seed=3, recorder=ReplayWriter(path)).run()
    replay = read_replay(path)
    team = replay.header["teams"][0]
    assert team["learn"] and len(team["learn"]) >= 2
    learners = [
        r for records in list(replay.decisions())[1:] for r in records[:5] if r and r.get("values")
    ]
    assert learners, "no robot recorded learned values"
    for record in learners:
        assert len(record["values"]) == len(team["learn"])
