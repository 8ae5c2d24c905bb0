"""Draw replays: PNG frames or an animated GIF. Optional: needs Pillow (`teamplay[render]`).

The engine never imports this module; the command line does, when asked to render.
"""

from __future__ import annotations

import math
from pathlib import Path

from teamplay.util.errors import TeamplayError
from teamplay.util.files import atomic_output

from .replay import Replay

TEAM_COLOURS = {"west": (40, 90, 220), "east": (220, 60, 40)}
GRASS = (34, 120, 52)
LINE = (235, 235, 235)
BALL = (255, 150, 0)


def _pillow():
    try:
        from PIL import Image, ImageDraw, ImageFont
    except ImportError:
        raise TeamplayError("rendering needs Pillow: pip install 'teamplay[render]'") from None
    return Image, ImageDraw, ImageFont


class FieldPainter:
    """Turns one replay frame into an image, `scale` pixels per metre."""

    def __init__(self, replay: Replay, scale: float = 200.0):
        self.Image, self.ImageDraw, ImageFont = _pillow()
        self.font = ImageFont.load_default()
        self.replay = replay
        rules = replay.rules
        self.length = rules["field_length"]
        self.width = rules["field_width"]
        self.goal = rules["goal_width"]
        self.depth = rules["goal_depth"]
        self.robot = rules["robot_radius"]
        self.ball = rules["ball_radius"]
        self.scale = scale
        self.margin = 0.12
        self.banner = 18
        self.size = (
            round((self.length + 2 * self.margin) * scale),
            round((self.width + 2 * self.margin) * scale) + self.banner,
        )
        self.names = {"west": replay.header["home"], "east": replay.header["away"]}

    def to_pixels(self, x: float, y: float) -> tuple[float, float]:
        s = self.scale
        return (
            (x + self.length / 2 + self.margin) * s,
            (self.width / 2 + self.margin - y) * s + self.banner,
        )

    def _background(self):
        image = self.Image.new("RGB", self.size, GRASS)
        draw = self.ImageDraw.Draw(image)
        hl, hw, hg = self.length / 2, self.width / 2, self.goal / 2
        draw.rectangle([self.to_pixels(-hl, hw), self.to_pixels(hl, -hw)], outline=LINE, width=2)
        draw.line([self.to_pixels(0, hw), self.to_pixels(0, -hw)], fill=LINE, width=1)
        r = 0.25 * self.scale
        cx, cy = self.to_pixels(0, 0)
        draw.ellipse([cx - r, cy - r, cx + r, cy + r], outline=LINE, width=1)
        for sign in (-1, 1):
            (x0, y0), (x1, y1) = (
                self.to_pixels(sign * hl, hg),
                self.to_pixels(sign * (hl + self.depth), -hg),
            )
            draw.rectangle(
                [min(x0, x1), y0, max(x0, x1), y1], outline=LINE, width=2, fill=(200, 200, 200)
            )
        draw.rectangle([0, 0, self.size[0], self.banner], fill=(20, 20, 20))
        return image

    def paint(self, frame: dict):
        image = self._background()
        draw = self.ImageDraw.Draw(image)
        s = self.scale
        for info, (x, y, heading) in zip(self.replay.robots, frame["robots"]):
            colour = TEAM_COLOURS.get(info["side"], (200, 200, 200))
            px, py = self.to_pixels(x, y)
            r = self.robot * s
            draw.ellipse([px - r, py - r, px + r, py + r], fill=colour, outline=(0, 0, 0))
            tip = (px + r * math.cos(heading), py - r * math.sin(heading))
            draw.line([px, py, *tip], fill=(255, 255, 255), width=2)
            draw.text(
                (px, py),
                str(info["player"]),
                fill=(255, 255, 255),
                font=self.font,
                anchor="mm",
                stroke_width=2,
                stroke_fill=(0, 0, 0),
            )
        bx, by = self.to_pixels(*frame["ball"])
        r = max(2.0, self.ball * s)
        draw.ellipse([bx - r, by - r, bx + r, by + r], fill=BALL, outline=(0, 0, 0))
        west, east = frame.get("score", [0, 0])
        t = frame.get("t", 0.0)
        text = (
            f"{self.names['west']} {west} : {east} {self.names['east']}"
            f"    {int(t // 60):02d}:{t % 60:04.1f}"
        )
        draw.text((6, 3), text, fill=(255, 255, 255), font=self.font)
        return image


def frames_of(replay: Replay, every: int = 10, start: float = 0.0, end: float | None = None):
    for frame in replay.frames[:: max(1, every)]:
        t = frame.get("t", 0.0)
        if t >= start and (end is None or t <= end):
            yield frame


def save_gif(
    replay: Replay,
    out: str | Path,
    every: int = 10,
    fps: float = 20.0,
    scale: float = 200.0,
    start: float = 0.0,
    end: float | None = None,
) -> int:
    """Write an animated GIF (atomically) and return the number of frames in it."""
    painter = FieldPainter(replay, scale)
    images = [painter.paint(f) for f in frames_of(replay, every, start, end)]
    if not images:
        raise TeamplayError("no frames in that time range")
    with atomic_output(out, suffix=".gif") as temp:
        images[0].save(
            temp,
            format="GIF",
            save_all=True,
            append_images=images[1:],
            duration=round(1000 / fps),
            loop=0,
            optimize=False,
        )
    return len(images)


def save_pngs(
    replay: Replay,
    folder: str | Path,
    every: int = 10,
    scale: float = 200.0,
    start: float = 0.0,
    end: float | None = None,
) -> int:
    """Write one PNG per chosen frame, `frame-000000.png` by step; return how many."""
    painter = FieldPainter(replay, scale)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    count = 0
    for frame in frames_of(replay, every, start, end):
        painter.paint(frame).save(folder / f"frame-{frame['step']:06d}.png")
        count += 1
    return count
