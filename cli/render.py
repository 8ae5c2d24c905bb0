"""`teamplay render REPLAY`: draw a replay as an animated GIF or PNG frames."""

from __future__ import annotations

import argparse
from pathlib import Path

from teamplay.util.errors import TeamplayError

from .common import EXIT_OK, count, positive_int


def register(commands) -> None:
    render = commands.add_parser("render", help="draw a replay as an animated GIF or PNG frames")
    render.add_argument("replay", help="replay file written by `teamplay match --replay`")
    out = render.add_mutually_exclusive_group(required=True)
    out.add_argument("--gif", metavar="OUT", help="write an animated GIF")
    out.add_argument("--png", metavar="FOLDER", help="write one PNG per frame into FOLDER")
    render.add_argument("--every", type=positive_int, default=10, help="keep every Nth step")
    render.add_argument("--fps", type=positive_int, default=20, help="GIF frames per second")
    render.add_argument("--scale", type=positive_int, default=200, help="pixels per metre")
    render.add_argument("--start", type=float, default=0.0, help="first second to draw")
    render.add_argument("--end", type=float, default=None, help="last second to draw")


def run(args: argparse.Namespace) -> int:
    from teamplay.engine.render import save_gif, save_pngs
    from teamplay.engine.replay import read_replay

    replay = read_replay(args.replay)
    if args.gif:
        out = Path(args.gif)
        if not out.parent.exists():
            raise TeamplayError(f"folder {str(out.parent)!r} does not exist")
        frames = save_gif(
            replay,
            out,
            every=args.every,
            fps=args.fps,
            scale=args.scale,
            start=args.start,
            end=args.end,
        )
        print(f"wrote {count(frames, 'frame')} to {out}")
    else:
        frames = save_pngs(
            replay, args.png, every=args.every, scale=args.scale, start=args.start, end=args.end
        )
        print(f"wrote {count(frames, 'PNG frame')} to {args.png}")
    return EXIT_OK
