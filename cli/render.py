"""`teamplay render REPLAY`: draw a replay as an animated GIF, PNG frames or an MP4 video."""

from __future__ import annotations

import argparse
import errno
import os
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

from teamplay.engine.rules import OPTION_RANGES
from teamplay.util.errors import TeamplayError
from teamplay.util.files import (
    atomic_output,
    cannot_write,
    check_not_inputs,
    check_output,
    check_output_folder,
    no_temporaries_left,
)

from .common import EXIT_OK, bounded, count, positive_int, progress_bar

# pixels per metre at most: a 2.74 m field at 1000 is a frame 3,000 pixels wide; any field is
# also held to engine/render.py's MAX_SIDE and MAX_PIXELS, once the replay is read
MAX_SCALE = int(OPTION_RANGES["scale"].high)  # (one bound, in the ranges table)

if TYPE_CHECKING:
    from tqdm import tqdm


def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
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
    render.add_argument("--every", type=bounded("every"), default=10, help="keep every Nth step")
    render.add_argument("--fps", type=bounded("fps"), default=20, help="frames per second")
    render.add_argument(
        "--scale", type=positive_int, default=200, help=f"pixels per metre (at most {MAX_SCALE})"
    )
    render.add_argument("--start", type=float, default=0.0, help="first second to draw")
    render.add_argument("--end", type=float, default=None, help="last second to draw")
    render.add_argument("--quiet", action="store_true", help="no progress bar")


def complete_mp4(path: Path) -> bool:
    """Whether an MP4 file was finished: its top-level boxes fill it exactly and include the
    index (`moov`) that ffmpeg writes last (a full disk leaves it out)."""
    kinds = set()
    with open(path, "rb") as handle:
        end = handle.seek(0, 2)
        at = 0
        while at + 8 <= end:
            handle.seek(at)
            head = handle.read(16)
            size, kind = int.from_bytes(head[:4], "big"), head[4:8]
            if size == 1 and len(head) == 16:  # a 64-bit size follows the type
                size = int.from_bytes(head[8:16], "big")
            if size < 8:
                return False
            kinds.add(kind)
            at += size
    return at == end and b"moov" in kinds


def run(args: argparse.Namespace) -> int:
    from teamplay.engine.render import MAX_SIDE, render
    from teamplay.engine.replay import read_replay

    kind, out = next((k, getattr(args, k)) for k in ("gif", "png", "mp4") if getattr(args, k))
    target = Path(out)
    what = {"gif": "the GIF", "png": "the PNG frames", "mp4": "the MP4 video"}[kind]
    check_not_inputs([(target, what)], [(args.replay, "the replay")])
    if args.scale > MAX_SCALE:
        raise TeamplayError(
            f"--scale {args.scale}: at most {MAX_SCALE} pixels per metre (a frame is at most "
            f"{MAX_SIDE:,} pixels a side)"
        )
    if kind == "png":
        check_output_folder(target, what)
    else:
        check_output(target, what)
    replay = read_replay(args.replay)
    options = dict(every=args.every, fps=args.fps, scale=args.scale, start=args.start, end=args.end)
    bars: list[tqdm[NoReturn]] = []

    def progress(done: int, total: int) -> None:
        if not bars:  # (made at the first frame: a range with none is an error, not a bar)
            bars.append(progress_bar(total=total, unit="frame", desc="render", leave=False))
        bars[0].update(done - bars[0].n)

    draw = progress if not args.quiet else None
    try:
        if kind == "mp4":  # ffmpeg's failures are checked here, before the video takes its name
            with no_temporaries_left(target), atomic_output(target, suffix=".mp4") as temp:
                frames = render(replay, temp, kind, progress=draw, **options)
                if not complete_mp4(Path(temp)):
                    full = os.statvfs(target.parent or ".").f_bavail == 0
                    number = errno.ENOSPC if full else errno.EIO
                    reason = os.strerror(number) if full else "ffmpeg could not finish the video"
                    raise OSError(number, reason, str(target))
        else:
            frames = render(replay, target, kind, progress=draw, **options)
    except OSError as exc:  # (a GIF or MP4 is written whole or not at all; PNGs one by one)
        kept = "the frames written so far are kept" if kind == "png" else "nothing was kept"
        raise cannot_write(target, what, exc, f"{kept}; {args.replay} is untouched") from None
    finally:
        for bar in bars:
            bar.close()
    word = "PNG frame" if kind == "png" else "frame"
    print(f"wrote {count(frames, word)} to {out}")
    return EXIT_OK
