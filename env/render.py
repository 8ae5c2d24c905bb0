"""Frames of the environment's match, drawn as `teamplay render` draws replays."""

from __future__ import annotations

import os
from types import SimpleNamespace
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from teamplay.engine.match import Match
    from teamplay.engine.render import FieldPainter
    from teamplay.engine.rules import Rules

_window: Any = None


def painter(match: Match) -> FieldPainter:
    """A field painter for this match (the replay's drawing, on the live match)."""
    from teamplay.engine.render import FieldPainter

    rules = match.rules
    n = rules.team_size
    robots = [{"side": "west" if i < n else "east", "player": i % n} for i in range(2 * n)]
    header = {"home": match.teams[0].name, "away": match.teams[1].name, "teams": [None, None]}
    replay = SimpleNamespace(rules=vars_of(rules), header=header, robots=robots)
    return FieldPainter(replay, scale=150)  # type: ignore[arg-type]


def vars_of(rules: Rules) -> dict[str, Any]:
    from dataclasses import asdict

    return asdict(rules)


def frame(match: Match, field_painter: FieldPainter) -> np.ndarray:
    """The match now, as an RGB image (height, width, 3) of bytes."""
    world = match.world
    data = {
        "t": match.k * match.rules.step,
        "ball": [world.ball_x, world.ball_y],
        "robots": [[x, y, h] for x, y, h in zip(world.x, world.y, world.heading)],
        "score": list(match.referee.score),
    }
    image = field_painter.paint(data)
    return np.asarray(image.convert("RGB"), dtype=np.uint8)


def show(image: np.ndarray) -> None:
    """In a window, where there is a display; without one nothing is shown."""
    global _window
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return
    import matplotlib.pyplot as plt

    if _window is None:
        plt.ion()
        figure, axes = plt.subplots()
        axes.axis("off")
        _window = (figure, axes.imshow(image))
    else:
        _window[1].set_data(image)
    _window[0].canvas.draw_idle()
    plt.pause(0.001)


def close() -> None:
    global _window
    if _window is not None:
        import matplotlib.pyplot as plt

        plt.close(_window[0])
        _window = None
