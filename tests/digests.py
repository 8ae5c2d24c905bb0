"""Fingerprints of how the shipped teams play: full matches and short training runs.

A refactor keeps these bytes; a change that alters play changes them on purpose (and then the
shipped models are retrained and the results re-run). `python -m tests.digests` prints them;
`pytest tests/test_digests.py --update-digests` rewrites `tests/digests.json`.

A match's digest is SHA-256 over every frame's exact floats (robot poses, ball position and
velocity, as IEEE doubles), the score and the events, then the result: independent of the
replay file's format and of any rounding. A training run's digest is that of the model file's
bytes.
"""

from __future__ import annotations

import hashlib
import json
import struct
import tempfile
from pathlib import Path

from teamplay import Match, Rules, compile_file
from teamplay.apps.training import Trainer
from teamplay.dsl.teams import shipped_teams
from teamplay.engine.rules import Fault

DIGESTS = Path(__file__).with_name("digests.json")

# (home, away, seed, rule changes, faults)
MATCHES = [
    ("market", "riy", 1, {}, ()),
    ("market-ql-grid", "schema-new-hetero", 2, {}, ()),
    ("market-ql", "aik-homog", 3, {}, ()),
    ("static", "market-profit", 4, {}, ()),
    ("aik-homog", "schema-demo", 5, {}, ()),
    ("schema-new-hetero", "basic-team", 6, {}, ()),
    ("go-to-ball", "market", 7, {}, ()),
    ("riy", "aik-homog", 8, {}, ()),
    ("market-ql-grid", "market-ql", 9, {}, ()),
    ("schema-demo", "go-to-ball", 10, {}, ()),
    ("basic-team", "static", 11, {}, ()),
    (
        "market",
        "static",
        12,
        {"message_loss": 0.3, "noise": 0.02},
        (Fault("home", 3, 40.0), Fault("away", 2, 10.0, "mute")),
    ),
]
# (team, opponents, matches, seed, duration)
TRAININGS = [
    ("market-ql-grid", ("riy", "market"), 4, 3, 60.0),
    ("market-ql", ("schema-new-hetero", "aik-homog"), 3, 5, 60.0),
]


class _Hasher:
    """A recorder that folds every frame into one SHA-256."""

    def __init__(self) -> None:
        self.sha = hashlib.sha256()

    def start(self, header, world) -> None:
        pass

    def frame(self, world, step, time, score, events, notes) -> None:
        poses = [v for xyh in zip(world.x, world.y, world.heading) for v in xyh]
        ball = (world.ball_x, world.ball_y, world.ball_vx, world.ball_vy)
        self.sha.update(struct.pack(f"<i{len(poses) + 4}d2i", step, *poses, *ball, *score))
        for event in events:
            self.sha.update(json.dumps(event.as_dict(), sort_keys=True).encode())

    def finish(self, result) -> None:
        summary = result.as_dict()
        summary.pop("events")
        self.sha.update(json.dumps(summary, sort_keys=True).encode())

    def abort(self) -> None:
        pass


def _team(name: str):
    return compile_file(shipped_teams()[name])


def match_digest(home, away, seed, changes, faults) -> str:
    hasher = _Hasher()
    rules = Rules().replace(**changes)
    Match(_team(home), _team(away), rules=rules, seed=seed, faults=faults, recorder=hasher).run()
    return hasher.sha.hexdigest()


def training_digest(team, opponents, matches, seed, duration) -> str:
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "model.npz"
        trainer = Trainer(
            _team(team),
            [_team(o) for o in opponents],
            out,
            seed=seed,
            rules=Rules(duration=duration),
        )
        trainer.run(matches)
        return hashlib.sha256(out.read_bytes()).hexdigest()


def match_key(home, away, seed, changes, faults) -> str:
    extra = "".join(f" {k}={v}" for k, v in sorted(changes.items()))
    extra += "".join(f" {f.kind}:{f.team}:{f.player}@{f.at:g}" for f in faults)
    return f"{home} v {away} seed {seed}{extra}"


def training_key(team, opponents, matches, seed, duration) -> str:
    return f"train {team} v {','.join(opponents)} x{matches} seed {seed} {duration:g}s"


def compute() -> dict[str, str]:
    out = {match_key(*m): match_digest(*m) for m in MATCHES}
    out.update({training_key(*t): training_digest(*t) for t in TRAININGS})
    return out


if __name__ == "__main__":  # pragma: no cover
    print(json.dumps(compute(), indent=1))
