"""`python -m tests.fuzz [--inputs N] [TARGET ...]` (`make fuzz`): each target in a process of
its own, N inputs each; prints per target the inputs, tracebacks, hangs (over 5 s), memory
blow-ups (a process over 300 MB) and, for `replay-view`, the pages loaded in Chromium and those
that ran a script of the replay's, and exits 1 unless all are 0."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

MEMORY_MB = 300


def main() -> int:
    parser = argparse.ArgumentParser(prog="python -m tests.fuzz")
    parser.add_argument("targets", nargs="*", help="targets (default: all)")
    parser.add_argument("--inputs", type=int, default=10_000, help="inputs per target")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    from .targets import TARGETS

    names = args.targets or list(TARGETS)
    if args.child:
        from .runner import fuzz

        print(json.dumps(fuzz(names[0], args.inputs)))
        return 0
    print(
        f"{'target':<13} {'inputs':>7} {'tracebacks':>10} {'hangs':>6} {'memory':>7}  "
        f"{'peak MB':>7} {'slowest s':>9} {'pages':>5} {'scripts':>7} {'minutes':>7}",
        flush=True,
    )
    bad = 0
    for name in names:
        started = time.monotonic()
        done = subprocess.run(
            [sys.executable, "-m", "tests.fuzz", "--child", "--inputs", str(args.inputs), name],
            capture_output=True,
            text=True,
            check=False,
        )
        try:
            found = json.loads(done.stdout.strip().splitlines()[-1])
        except (IndexError, ValueError):
            print(f"{name}: the fuzzing process failed:\n{done.stderr}", file=sys.stderr)
            bad += 1
            continue
        blowups = int(found["peak_mb"] > MEMORY_MB)
        minutes = (time.monotonic() - started) / 60
        print(
            f"{name:<13} {found['inputs']:>7} {found['tracebacks']:>10} {found['hangs']:>6} "
            f"{blowups:>7}  {found['peak_mb']:>7} {found['slowest_s']:>9} {found['pages']:>5} "
            f"{found['scripts']:>7} {minutes:>7.1f}",
            flush=True,
        )
        for failure in found["failures"]:
            print(f"  {name}: {failure['what']}\n    input: {failure['input']!r}", file=sys.stderr)
        bad += found["tracebacks"] + found["hangs"] + blowups + found["scripts"]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
