"""The fuzzer's targets: each takes one generated input, feeds it to teamplay as a user would
(the command line, in this process) and checks what a user would see: an exit code of 0 (or 1
for lint's findings) or 2 with clear lines, never an exception out of the command."""

from __future__ import annotations

import atexit
import contextlib
import functools
import io
import os
import re
import shutil
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hypothesis import strategies as st

from teamplay.cli.main import main
from teamplay.learn.qlambda import QLambda
from teamplay.util.errors import ModelError

from . import generators as g

_DIAGNOSTIC = re.compile(r"^\S.*:\d+:\d+: TP\d{3}|^\S+: TP001 ")


class Misbehaved(AssertionError):
    """An input teamplay did not answer as it should: a wrong exit code or unclear output."""


def run(argv: list[str]) -> tuple[int, str, str]:
    """(exit code, stdout, stderr) of `teamplay argv`; an exception out of it propagates."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def _clear_error(code: int, err: str, what: str) -> None:
    if "Traceback" in err:
        raise Misbehaved(f"{what}: a traceback in the output:\n{err}")
    if code == 2:
        lines = [line for line in err.splitlines() if line.strip()]
        errors = [line for line in lines if line.startswith("teamplay: error: ")]
        if not errors:
            raise Misbehaved(f"{what}: exit 2 without an error line:\n{err}")


def _lint(path: Path) -> int:
    code, out, err = run(["lint", str(path)])
    if code not in (0, 1, 2) or "Traceback" in out + err:
        raise Misbehaved(f"lint exit {code}:\n{out}{err}")
    said = any(_DIAGNOSTIC.match(line) for line in out.splitlines())
    if code in (1, 2) and not said and not err.startswith("teamplay: error: "):
        raise Misbehaved(f"lint exit {code} without a diagnostic line:\n{out}{err}")
    return code


def check_strategy(text: str, work: Path) -> None:
    """Lint the file; when it is clean, play it for a second: 0, or 2 with one error line."""
    path = work / "team.yaml"
    path.write_text(text, encoding="utf-8")
    if _lint(path) != 0:
        return
    code, out, err = run(["match", str(path), "static", "--duration", "1", "--quiet"])
    if code not in (0, 2):
        raise Misbehaved(f"match exit {code}:\n{err}")
    _clear_error(code, err, "match")


def check_scenario(text: str, work: Path) -> None:
    path = work / "fuzz.scenario.yaml"
    path.write_text(text, encoding="utf-8")
    for team in ("market.yaml", "teambots.yaml"):  # what the shipped scenarios name beside them
        source = g.ROOT / "tests" / "scenarios" / team
        if source.exists() and not (work / team).exists():
            shutil.copy(source, work / team)
    _lint(path)


def check_rules(text: str, work: Path) -> None:
    path = work / "match.yaml"
    path.write_text(text, encoding="utf-8")
    argv = ["match", "go-to-ball", "static", "--rules", str(path), "--duration", "1", "--quiet"]
    code, out, err = run(argv)
    if code not in (0, 2):
        raise Misbehaved(f"match --rules exit {code}:\n{err}")
    _clear_error(code, err, "match --rules")
    if code == 2 and not all(line.startswith("teamplay: error: ") for line in err.splitlines()):
        raise Misbehaved(f"match --rules: a line that is not an error line:\n{err}")


def _replay_command(raw: bytes, work: Path, command: str, *extra: str) -> tuple[Path, int]:
    """`teamplay COMMAND REPLAY EXTRA...` on a replay: 0, or 2 with one error line."""
    path = work / ("replay.jsonl.gz" if raw[:2] == b"\x1f\x8b" else "replay.jsonl")
    path.write_bytes(raw)
    code, out, err = run([command, str(path), *extra])
    if code not in (0, 2):
        raise Misbehaved(f"{command} exit {code}:\n{err}")
    _clear_error(code, err, command)
    if code == 2 and len(err.strip().splitlines()) != 1:
        raise Misbehaved(f"{command}: more than one line:\n{err}")
    return path, code


def check_replay(raw: bytes, work: Path) -> None:
    _replay_command(raw, work, "trace")


def check_replay_render(raw: bytes, work: Path) -> None:
    _replay_command(raw, work, "render", "--png", str(work / "frames"), "--every", "5", "--quiet")


# the view target loads pages in headless Chromium: every PAGE_EVERY-th page written, at most
# PAGES a process (FUZZ_PAGES), in one browser; what it found
PAGE_EVERY = 2
PAGES = int(os.environ.get("FUZZ_PAGES", "300"))
PAGE_COUNTS = {"written": 0, "loaded": 0, "scripts": 0}
_BROWSER: list[Any] = []  # (the page every input's page is loaded in, what it said, the stack)


def _chromium() -> tuple[Any, list[str]]:
    """One page of a headless Chromium, reused by every input (a new page takes seconds)."""
    if not _BROWSER:
        from tests.browser import browser

        stack = contextlib.ExitStack()
        tab = stack.enter_context(browser()).new_page()
        problems: list[str] = []
        tab.on("pageerror", lambda e: problems.append(f"page error: {e}"))
        tab.on("console", lambda m: m.type == "error" and problems.append(f"console: {m.text}"))
        _BROWSER[:] = [tab, problems, stack]
        atexit.register(close_browser)
    return _BROWSER[0], _BROWSER[1]


def close_browser() -> None:
    """Close the view target's browser (the fuzz run's end: another may start in-process)."""
    if _BROWSER:
        stack = _BROWSER[2]
        _BROWSER.clear()
        stack.close()


def check_replay_view(raw: bytes, work: Path) -> None:
    """`teamplay view`; each page it writes (some of them) loaded in Chromium: it must start
    and run no script but its own (a payload sets window.__pwned)."""
    out = work / "page.html"
    _, code = _replay_command(raw, work, "view", "-o", str(out))
    if code != 0:
        return
    PAGE_COUNTS["written"] += 1
    if PAGE_COUNTS["written"] % PAGE_EVERY or PAGE_COUNTS["loaded"] >= PAGES:
        return
    PAGE_COUNTS["loaded"] += 1
    page, problems = _chromium()
    problems.clear()
    page.goto(out.resolve().as_uri())
    page.wait_for_function("() => window.teamplayViewer && window.teamplayViewer.ready")
    started = page.evaluate(
        "window.teamplayViewer.ready.then(() => true, (e) => String(e && e.stack || e))"
    )
    for i in range(3):
        page.evaluate(f"window.teamplayViewer.select && window.teamplayViewer.select({i})")
    ran = page.evaluate("window.__pwned")
    page.goto("about:blank")  # (the next input's page starts afresh)
    if ran is not None:
        PAGE_COUNTS["scripts"] += 1
        raise Misbehaved(f"the page ran the replay's script ({ran})")
    if started is not True or problems:
        raise Misbehaved(f"the page did not start: {started} {problems}")


def check_model(raw: bytes, work: Path) -> None:
    path = work / "model.npz"
    path.write_bytes(raw)
    try:
        QLambda.load(path)
    except ModelError as exc:
        if "\n" in str(exc) or not str(exc).startswith(str(path)):
            raise Misbehaved(f"model: not one line naming the file: {exc}") from None


@dataclass(frozen=True)
class Target:
    name: str
    inputs: Callable[[], st.SearchStrategy[Any]]
    check: Callable[[Any, Path], None]


@functools.cache
def _replay_lines() -> list[str]:
    """A real replay to mutate: two seconds of the market team, traced (made once a process)."""
    path = Path(tempfile.mkdtemp(prefix="teamplay-fuzz-")) / "replay.jsonl"
    code, _, err = run(
        ["match", "market", "go-to-ball", "--duration", "2", "--quiet", "--replay", str(path)]
    )
    assert code == 0, err
    lines = path.read_text().splitlines()
    shutil.rmtree(path.parent)
    return lines


TARGETS = {
    "strategy": Target("strategy", lambda: g.strategy_files, check_strategy),
    "formula": Target(
        "formula",
        lambda: st.tuples(g.formulas, g.formulas, g.formulas, g.formulas).map(g.formula_team),
        check_strategy,
    ),
    "rules": Target("rules", g.rules_files, check_rules),
    "scenario": Target("scenario", lambda: g.scenario_files, check_scenario),
    "replay": Target("replay", lambda: g.replays(_replay_lines()), check_replay),
    "replay-view": Target(  # (the browser started first: not counted against an input)
        "replay-view", lambda: (_chromium(), g.replays(_replay_lines()))[1], check_replay_view
    ),
    "replay-render": Target(
        "replay-render", lambda: g.replays(_replay_lines()), check_replay_render
    ),
    "model": Target("model", g.model_files, check_model),
}
from . import play_targets  # noqa: E402, F401  (adds its targets to TARGETS)
