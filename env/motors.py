"""`control="motors"`: what a robot observes and does, as fixed-layout vectors.

The observation of a robot, slot by slot (metres are egocentric vectors, in the field's axes
turned 180° for the team attacking west, so that +x is always toward the opponents' goal; the
same layout serves both ends):

| slots | what |
|---|---|
| 0-1 | my position (as the team sees the field attacking east) |
| 2-3 | cos and sin of my heading (0: toward the opponents' goal) |
| 4-5 | the ball |
| 6-7 | the goal I defend |
| 8-9 | the goal I attack |
| 10-17 | my teammates, by player number (me left out), 2 slots each |
| 18-27 | the opponents, nearest first, 2 slots each |
| 28 | 1 when the ball is in my kick spot |
| 29 | the time, as a share of the match |
| 30-31 | goals for, goals against |
| 32-... | with `message_size` k: each teammate's last message (by player number), k slots each |

Vectors and distances are as the robot senses them (with the rules' noise). The action is
(heading, speed, kick[, message...]): heading in radians in the same frame (0: toward the
opponents' goal), speed a share of the top speed, kick when above 0.5, and the message, k
numbers in [-1, 1] the teammates receive at the next step (through the match's radio, with its
losses).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from teamplay.engine.protocol import Command, Inbox, Percept
from teamplay.engine.rules import Rules


def size(team_size: int, message_size: int) -> int:
    """Slots of an observation: 32 for five robots a side without messages."""
    return 10 + 2 * (team_size - 1) + 2 * team_size + 4 + message_size * (team_size - 1)


def bounds(rules: Rules, team_size: int, message_size: int) -> tuple[np.ndarray, np.ndarray]:
    n = size(team_size, message_size)
    reach = math.hypot(rules.field_length, rules.field_width)
    low, high = np.full(n, -reach), np.full(n, reach)
    start = 10 + 2 * (team_size - 1) + 2 * team_size
    low[2:4], high[2:4] = -1.0, 1.0
    low[start : start + 2], high[start : start + 2] = 0.0, 1.0
    low[start + 2 : start + 4], high[start + 2 : start + 4] = 0.0, 1000.0
    low[start + 4 :], high[start + 4 :] = -1.0, 1.0
    return low, high


def observe(
    p: Percept, inbox: Inbox, rules: Rules, message_size: int, duration: float
) -> np.ndarray:
    """A robot's observation (the layout above), from its percept and inbox (one array built
    from a list of floats: five robots call it at every step)."""
    n = rules.team_size
    me = p.player
    mates = dict(zip(p.teammate_players, p.teammates_z))
    opponents = p.opponents_z
    points = [p.ball_z, p.own_goal_z, p.opp_goal_z]
    points += [mates.get(q, 0j) for q in range(n) if q != me]
    points += sorted(opponents, key=abs)
    points += [0j] * (n - len(opponents))
    position, heading = p.position_z, p.heading
    if p.side != "west":  # (turned 180 degrees: exact negation)
        points = [-z for z in points]
        position, heading = -position, heading - math.pi
    values = [position.real, position.imag, math.cos(heading), math.sin(heading)]
    for z in points:
        values += (z.real, z.imag)
    values += (
        1.0 if p.can_kick else 0.0,
        min(1.0, p.time / duration) if duration else 0.0,
        float(p.goals_for),
        float(p.goals_against),
    )
    if message_size:
        for q in range(n):
            if q != me:
                given = [float(x) for x in (inbox.get(q) or {}).get("m", ())][:message_size]
                values += given + [0.0] * (message_size - len(given))
    return np.array(values)


def command(action: np.ndarray | Sequence[float], side: str, message_size: int) -> Command:
    a = action.tolist() if isinstance(action, np.ndarray) else [float(x) for x in action]
    heading = a[0] + (0.0 if side == "west" else math.pi)
    heading = math.remainder(heading, 2 * math.pi)
    speed = min(1.0, max(0.0, a[1]))
    message = None
    if message_size:
        message = {"m": tuple(min(1.0, max(-1.0, x)) for x in a[3 : 3 + message_size])}
    return Command(heading, speed, a[2] > 0.5, message)
