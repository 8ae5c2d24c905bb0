"""The broadcast bus: what a robot sends reaches its teammates at the next step's sensing,
each delivery lost with probability `rules.message_loss`."""

from __future__ import annotations

from typing import Any

import numpy as np

NO_MESSAGES: dict[int, Any] = {}


class Radio:
    def __init__(self, team_size: int, loss: float, rng: np.random.Generator):
        self.team_size = team_size
        self.loss = loss
        self.rng = rng
        self.sent: list[dict[int, Any]] = [{}, {}]  # last step's broadcasts, per team
        self._silence = [NO_MESSAGES] * (2 * team_size)  # every inbox when nobody broadcast

    def inboxes(self) -> list[dict[int, Any]]:
        """Last step's broadcasts as each robot receives them (minus its own, minus lost ones)."""
        sent = self.sent
        if not (sent[0] or sent[1]):
            return self._silence
        n, loss = self.team_size, self.loss
        out = []
        for i in range(2 * n):
            team = sent[i // n]
            if not team:
                out.append(NO_MESSAGES)
                continue
            inbox = team.copy()
            inbox.pop(i % n, None)
            if loss > 0.0:
                draws = self.rng.random(len(inbox))
                for (player, _), draw in zip(list(inbox.items()), draws):
                    if draw < loss:
                        del inbox[player]
            out.append(inbox)
        return out
