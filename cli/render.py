"""`teamplay render REPLAY`: draw a replay as an animated GIF, PNG frames or an MP4 video."""

from __future__ import annotations

import argparse
from pathlib import Path

from teamplay.util.errors import TeamplayError

from .common import EXIT_OK, count, positive_int, progress_bar


def register(commands) -> None:
    render = commands.add_parser(
        "render",
        help="draw a replay as an animated GIF, PNG frames or an MP4 video",
        description="Draw a replay: the field, the robots in their team's colours with their "
        "numbers and (traced replays) roles, the ball, the score and clock, and a banner at "
        "each goal. Frames are written one at a time, so a whole match fits in little memory.",
    )
    render.add_argument("replay", help="replay file written by `teamplay match --replay`")
    out = render.add_mutually_exclusive_group(required=True)
    out.add_argument("--gif", metavar="OUT", help="write an animated GIF")
    out.add_argument("--png", metavar="FOLDER", help="write one PNG per frame into FOLDER")
    out.add_argument("--mp4", metavar="OUT", help="write an MP4 video (needs teamplay[video])")
    render.add_argument("--every", type=positive_int, default=10, help="keep every Nth step")
    render.add_argument("--fps", type=positive_int, default=20, help="frames per second")
    render.add_argument("--scale", type=positive_int, default=200, help="pixels per metre")
    render.add_argument("--start", type=float, default=0.0, help="first second to draw")
    render.add_argument("--end", type=float, default=None, help="last second to draw")
    render.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    from teamplay.engine.render import render
    from teamplay.engine.replay import read_replay

    kind, out = next((k, getattr(args, k)) for k in ("gif", "png", "mp4") if getattr(args, k))
    target = Path(out)
    parent = target if kind == "png" else target.parent
    if kind != "png" and not parent.exists():
        raise TeamplayError(f"folder {str(parent)!r} does not exist")
    replay = read_replay(args.replay)
    options = dict(every=args.every, fps=args.fps, scale=args.scale, start=args.start, end=args.end)
    bars: list = []

    def progress(done: int, total: int) -> None:
        if not bars:  # (made at the first frame: a range with none is an error, not a bar)
            bars.append(progress_bar(total=total, unit="frame", desc="render", leave=False))
        bars[0].update(done - bars[0].n)

    try:
        frames = render(replay, target, kind, progress=None if args.quiet else progress, **options)
    finally:
        for bar in bars:
            bar.close()
    word = "PNG frame" if kind == "png" else "frame"
    print(f"wrote {count(frames, word)} to {out}")
    return EXIT_OK
