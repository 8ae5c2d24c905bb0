"""Draw replays: an animated GIF, PNG frames, or an MP4 video, one frame at a time.

Optional: needs Pillow (`teamplay[render]`), and for MP4 imageio-ffmpeg (`teamplay[video]`). The
engine never imports this module; the command line does, when asked to render. Frames are
drawn and written one by one (the GIF is written as it goes, with one fixed palette), so a
whole match renders in bounded memory. With a traced replay each robot carries its role.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

from teamplay.util.errors import TeamplayError
from teamplay.util.files import atomic_output

from .replay import Replay
from .replay_schema import Frame, Goal, JsonLike

if TYPE_CHECKING:
    from PIL.Image import Image as PilImage

Record = dict[str, Any]  # a robot's decision record in a frame

# the palette every frame is drawn in, by name
COLOURS = {
    "grass": (34, 120, 52),
    "line": (235, 235, 235),
    "goal": (200, 200, 200),
    "banner": (20, 20, 20),
    "west": (40, 90, 220),
    "east": (220, 60, 40),
    "ball": (255, 150, 0),
    "white": (255, 255, 255),
    "black": (0, 0, 0),
    "goal_banner": (250, 210, 40),
    "label": (255, 255, 180),
}
INK = {name: index for index, name in enumerate(COLOURS)}
BANNER_SECONDS = 1.5  # a goal's banner stays this long
# the largest frame drawn, in pixels a side and in all: a 4K frame (`--scale` is refused past
# it, before anything is drawn: one frame of 20,000 px/m would take gigabytes)
MAX_SIDE = 4096
MAX_PIXELS = 4096 * 2304


def frame_size(rules: JsonLike, scale: float, margin: float = 0.12) -> tuple[int, int]:
    """(width, height) in pixels of a frame at `scale` pixels per metre, without the score
    strip; a TeamplayError past MAX_SIDE or MAX_PIXELS."""
    length, width = rules["field_length"], rules["field_width"]
    size = (round((length + 2 * margin) * scale), round((width + 2 * margin) * scale))
    if max(size) > MAX_SIDE or size[0] * size[1] > MAX_PIXELS:
        long, short = max(length, width) + 2 * margin, min(length, width) + 2 * margin
        most = math.floor(min(MAX_SIDE / long, math.sqrt(MAX_PIXELS / (long * short))))
        raise TeamplayError(
            f"--scale {scale:g} makes frames of {size[0]:,} x {size[1]:,} pixels; at most "
            f"{MAX_SIDE:,} a side and {MAX_PIXELS:,} in all (for this field, a scale of at "
            f"most {most} pixels per metre)"
        )
    return size


def _pillow() -> tuple[ModuleType, ModuleType, ModuleType, ModuleType]:
    try:
        from PIL import GifImagePlugin, Image, ImageDraw, ImageFont
    except ImportError:
        raise TeamplayError("rendering needs Pillow: pip install 'teamplay[render]'") from None
    return Image, ImageDraw, ImageFont, GifImagePlugin


def _palette() -> list[int]:
    flat = [c for rgb in COLOURS.values() for c in rgb]
    return flat + [0] * (768 - len(flat))


class FieldPainter:
    """Turns one replay frame into a palette image, `scale` pixels per metre."""

    def __init__(self, replay: Replay, scale: float = 200.0):
        frame_size(replay.rules, scale)  # (before a font is made that size)
        self.Image, self.ImageDraw, ImageFont, _ = _pillow()
        self.font = _font(ImageFont, max(10, round(0.06 * scale)))
        self.big = _font(ImageFont, max(14, round(0.12 * scale)))
        self.replay = replay
        rules = replay.rules
        self.length, self.width = rules["field_length"], rules["field_width"]
        self.goal, self.depth = rules["goal_width"], rules["goal_depth"]
        self.robot, self.ball = rules["robot_radius"], rules["ball_radius"]
        self.scale = scale
        self.margin = 0.12
        self.banner = round(self.font.size * 1.5) if hasattr(self.font, "size") else 18
        width, height = frame_size(rules, scale, self.margin)
        self.size = (width, height + self.banner)
        self.names = {"west": replay.header["home"], "east": replay.header["away"]}
        teams = replay.header.get("teams") or [None, None]
        self.roles = {
            side: (team or {}).get("roles", []) for side, team in zip(("west", "east"), teams)
        }
        self._field = self._background()

    def to_pixels(self, x: float, y: float) -> tuple[float, float]:
        s = self.scale
        return (
            (x + self.length / 2 + self.margin) * s,
            (self.width / 2 + self.margin - y) * s + self.banner,
        )

    def _background(self) -> PilImage:
        image: PilImage = self.Image.new("P", self.size, INK["grass"])
        image.putpalette(_palette())
        draw = self.ImageDraw.Draw(image)
        hl, hw, hg = self.length / 2, self.width / 2, self.goal / 2
        draw.rectangle(
            [self.to_pixels(-hl, hw), self.to_pixels(hl, -hw)], outline=INK["line"], width=2
        )
        draw.line([self.to_pixels(0, hw), self.to_pixels(0, -hw)], fill=INK["line"], width=1)
        r = 0.25 * self.scale
        cx, cy = self.to_pixels(0, 0)
        draw.ellipse([cx - r, cy - r, cx + r, cy + r], outline=INK["line"], width=1)
        for sign in (-1, 1):
            (x0, y0) = self.to_pixels(sign * hl, hg)
            (x1, y1) = self.to_pixels(sign * (hl + self.depth), -hg)
            box = [min(x0, x1), y0, max(x0, x1), y1]
            draw.rectangle(box, outline=INK["line"], width=2, fill=INK["goal"])
        draw.rectangle([0, 0, self.size[0], self.banner], fill=INK["banner"])
        return image

    def paint(
        self,
        frame: JsonLike,
        decisions: list[Record | None] | None = None,
        goal: JsonLike | None = None,
    ) -> PilImage:
        """The frame; `decisions` (each robot's record) labels roles, `goal` shows a banner."""
        image = self._field.copy()
        draw = self.ImageDraw.Draw(image)
        r = self.robot * self.scale
        for i, (info, (x, y, heading)) in enumerate(zip(self.replay.robots, frame["robots"])):
            px, py = self.to_pixels(x, y)
            draw.ellipse([px - r, py - r, px + r, py + r], fill=INK[info["side"]], outline=0)
            tip = (px + r * math.cos(heading), py - r * math.sin(heading))
            draw.line([px, py, *tip], fill=INK["white"], width=2)
            draw.text((px, py), str(info["player"]), fill=INK["white"], font=self.font, anchor="mm")
            role = self._role(info["side"], decisions[i] if decisions else None)
            if role:
                draw.text((px, py + r + 1), role, fill=INK["label"], font=self.font, anchor="mt")
        bx, by = self.to_pixels(*(goal["ball"] if goal and "ball" in goal else frame["ball"]))
        rb = max(2.0, self.ball * self.scale)
        draw.ellipse([bx - rb, by - rb, bx + rb, by + rb], fill=INK["ball"], outline=0)
        self._banner(draw, frame, goal)
        return image

    def _role(self, side: str, record: Record | None) -> str:
        roles = self.roles.get(side) or []
        if not record or "role" not in record or not 0 <= record["role"] < len(roles):
            return ""
        return str(roles[record["role"]])

    def _banner(self, draw: Any, frame: JsonLike, goal: JsonLike | None) -> None:
        west, east = frame.get("score", [0, 0])
        t = frame.get("t", 0.0)
        text = (
            f"{self.names['west']} (blue) {west} : {east} {self.names['east']} (red)"
            f"    {int(t // 60):02d}:{t % 60:04.1f}"
        )
        draw.text((6, self.banner / 2), text, fill=INK["white"], font=self.font, anchor="lm")
        if goal is not None:
            label = goal_label(goal, self.names)
            # a band across the top of the field, the label large in it
            width = draw.textlength(label, font=self.big)
            cx, top = self.size[0] / 2, self.banner + 0.2 * self.scale
            height = getattr(self.big, "size", 14) * 1.6
            draw.rectangle(
                [cx - width / 2 - 12, top, cx + width / 2 + 12, top + height], fill=INK["banner"]
            )
            draw.text(
                (cx, top + height / 2), label, fill=INK["goal_banner"], font=self.big, anchor="mm"
            )


def goal_label(goal: JsonLike, names: Mapping[str, str]) -> str:
    """ "GOAL Team (#3)", or for an own goal "OWN GOAL (Other #2) for Team"."""
    scorer, by = names[goal["side"]], goal.get("by")
    if goal.get("own_goal"):
        who = "" if by is None else f" ({names[goal.get('by_side', goal['side'])]} #{by})"
        return f"OWN GOAL{who} for {scorer}"
    return f"GOAL {scorer}" + ("" if by is None else f" (#{by})")


def _font(ImageFont: ModuleType, size: int) -> Any:
    """Pillow's own font at `size` pixels (its bitmap font where FreeType is missing)."""
    try:
        return ImageFont.load_default(size=size)
    except (TypeError, ImportError, OSError):
        return ImageFont.load_default()


def chosen_frames(
    replay: Replay, every: int = 10, start: float = 0.0, end: float | None = None
) -> Iterator[tuple[int, Frame, list[Record | None] | None, Goal | None]]:
    """(index, frame, decisions, goal on show) for every `every`-th frame between start and
    end."""
    goal = None
    goal_until = -1.0
    decisions = replay.decisions() if replay.traced else None
    for index, frame in enumerate(replay.frames):
        records = next(decisions) if decisions is not None else None
        t = frame.t
        for event in frame.events:
            if isinstance(event, Goal):
                goal, goal_until = event, t + BANNER_SECONDS
        if index % max(1, every) or t < start or (end is not None and t > end):
            continue
        yield index, frame, records, goal if t <= goal_until else None


def _count(replay: Replay, every: int, start: float, end: float | None) -> int:
    return sum(
        1
        for index, frame in enumerate(replay.frames)
        if index % max(1, every) == 0 and frame.t >= start and (end is None or frame.t <= end)
    )


def render(
    replay: Replay,
    out: str | Path,
    kind: str,
    every: int = 10,
    fps: float = 20.0,
    scale: float = 200.0,
    start: float = 0.0,
    end: float | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> int:
    """Write `kind` ("gif", "png" folder or "mp4") of the chosen frames; return how many."""
    total = _count(replay, every, start, end)
    if total == 0:
        last = replay.frames[-1].t if replay.frames else 0.0
        raise TeamplayError(
            f"no frames between {start:g} s and {'the end' if end is None else f'{end:g} s'} "
            f"(the replay runs from 0 to {last:g} s)"
        )
    painter = FieldPainter(replay, scale)
    images = (
        (index, painter.paint(frame, records, goal))
        for index, frame, records, goal in chosen_frames(replay, every, start, end)
    )
    writer = {"gif": _write_gif, "png": _write_pngs, "mp4": _write_mp4}[kind]
    done = 0

    def counted() -> Iterator[tuple[int, Any]]:
        nonlocal done
        for item in images:
            yield item
            done += 1
            if progress is not None:
                progress(done, total)

    writer(counted(), Path(out), fps)
    return done


def _write_gif(images: Iterator[tuple[int, Any]], out: Path, fps: float) -> None:
    """A GIF written as the frames come (one palette for all), atomically."""
    _, _, _, gif = _pillow()
    duration = round(1000 / fps)
    with atomic_output(out, suffix=".gif") as temp, open(temp, "wb") as handle:
        first = True
        for _, image in images:
            if first:
                header, _ = gif.getheader(image, None, {"loop": 0})
                handle.writelines(header)
                first = False
            handle.writelines(gif.getdata(image, offset=(0, 0), duration=duration))
        handle.write(b";")


def _write_pngs(images: Iterator[tuple[int, Any]], folder: Path, fps: float) -> None:
    """`frame-000100.png` is the replay's frame 100 (at 5 s with 50 ms steps)."""
    folder.mkdir(parents=True, exist_ok=True)
    for index, image in images:
        with atomic_output(folder / f"frame-{index:06d}.png", suffix=".png") as temp:
            image.save(temp, format="PNG")


def _write_mp4(images: Iterator[tuple[int, Any]], out: Path, fps: float) -> None:
    try:
        import imageio_ffmpeg
    except ImportError:
        raise TeamplayError("MP4 needs imageio-ffmpeg: pip install 'teamplay[video]'") from None
    Image = _pillow()[0]
    with atomic_output(out, suffix=".mp4") as temp:
        writer = None
        size = (0, 0)
        for _, image in images:
            rgb = image.convert("RGB")
            if writer is None:
                size = (rgb.width + rgb.width % 2, rgb.height + rgb.height % 2)  # even sizes
                writer = imageio_ffmpeg.write_frames(
                    temp, size, fps=fps, macro_block_size=1, quality=7
                )
                writer.send(None)
            if rgb.size != size:
                canvas = Image.new("RGB", size)
                canvas.paste(rgb)
                rgb = canvas
            writer.send(rgb.tobytes())
        if writer is not None:
            writer.close()
