"""The fuzzer's targets for what plays: scenario files played by `teamplay test` and by pytest
(hostile names, team paths, seeds, set-ups, rules and expectations), and the environment's
options, seeds and actions. Every input either plays, or is refused as a user should see it:
`test` exits 0, 1 or 2 with clear lines, pytest reports failures without a traceback, and the
environment raises `OptionError` (a `TeamplayError`) and nothing else. No terminal escape from
an input reaches the output raw."""

from __future__ import annotations

import contextlib
import io
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from hypothesis import strategies as st

from teamplay.engine.rules import Fault, Rules
from teamplay.util.errors import TeamplayError

from . import generators as g
from .targets import _DIAGNOSTIC, TARGETS, Misbehaved, Target, _clear_error, run

RAW = ("\x1b", "\x07", "\x9b", "\u202e")  # what must never reach a terminal from an input

# ------------------------------------------------------------------ scenario files, played


def _mostly(good: Any, bad: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    """`good` three times in four, else a hostile value (so that most files still play)."""
    return st.one_of(st.just(good), st.just(good), st.just(good), bad)


_names = st.one_of(
    st.sampled_from(
        [
            "plain",
            "a::b",
            "a :: b [seed 1]",
            "x" * 70 + " one",
            "goal, then?",
            "goal; then!",
            "\x1b]0;title\x07\x1b[31mred",
            "\u202ereversed",
            "\x9b2J",
            "../../escape",
            "name\nwith lines",
            "-k",
        ]
    ),
    st.text(min_size=1, max_size=12),
)
_teams = st.sampled_from(
    [
        "idle",
        "go-to-ball",
        "basic-team",
        "market",
        "mine.yaml",
        "sub/mine.yaml",
        "../outside.yaml",
        "/etc/passwd",
        "/dev/zero",
        "/proc/self/environ",
        "missing.yaml",
        "market-ql=../m.npz",
        "x" * 300,
        "sub",
        "",
    ]
)
_seeds = st.one_of(
    st.integers(-2, 4),
    st.sampled_from([2**53, 2**64, 10**30, 1001, "x", 1.5, True, None]),
    st.lists(st.one_of(st.integers(-1, 5), st.just(2**70), st.just(2**53 - 1)), max_size=4),
)
_durations = st.sampled_from([0.05, 0.3, 1, 0, -1, ".nan", ".inf", "x", 1e9, 86401])
_players = st.sampled_from([0, 1, 4, 5, 99, -1, "1", 1.5, True])
_spots = st.sampled_from(
    [[0.1, 0.0], [0.1, 0.0, 1.0], [9.0, 0.0], [".nan", 0], [1], "x", {"at": [0.2, 0.1]}, None]
)
_expectations = st.tuples(
    st.sampled_from(["eventually", "always", "never", "at_end", "sometimes"]),
    st.one_of(
        g.formulas,
        st.sampled_from(["goals_for >= 0", "dist(robot(99) - ball) < 1", "role(1) == \x1b"]),
    ),
    st.sampled_from([None, ("within", 0.1), ("after", 0.1), ("until", 1e9), ("within", "x")]),
)


def _yaml(value: Any) -> str:
    """A value as YAML flow text (JSON is YAML), `.nan`-style words left as they are."""
    if isinstance(value, str) and value.startswith("."):
        return value
    return json.dumps(value)


@st.composite
def played_scenario_files(draw: st.DrawFn) -> str:
    """A scenario file of one to three short scenarios, each field drawn from hostile values."""
    lines = ["scenarios:"]
    for _ in range(draw(st.integers(1, 2))):
        lines.append(f"  - name: {_yaml(draw(_names))}")
        lines.append(f"    team: {_yaml(draw(_mostly('go-to-ball', _teams)))}")
        if draw(st.booleans()):
            lines.append(f"    opponent: {_yaml(draw(_mostly('mine.yaml', _teams)))}")
        duration = draw(_mostly(0.3, _durations))
        lines.append(f"    rules: {{duration: {_yaml(duration)}, noise: 0.0}}")
        if draw(st.booleans()):
            lines.append(f"    seeds: {_yaml(draw(_mostly(2, _seeds)))}")
        if draw(st.booleans()):
            side = draw(st.sampled_from(["home", "away"]))
            player = draw(_mostly(1, _players))
            spot = draw(_mostly([0.3, 0.2], _spots))
            lines.append(f"    setup: {{{side}: {{{_yaml(player)}: {_yaml(spot)}}}}}")
        if draw(st.booleans()):
            lines.append(
                "    faults: [{team: "
                + draw(_mostly("home", st.sampled_from(["away", "north"])))
                + f", player: {_yaml(draw(_mostly(2, _players)))}, at: 0.1}}]"
            )
        lines.append("    expect:")
        sane = st.tuples(
            st.sampled_from(["eventually", "at_end", "never", "always"]),
            st.sampled_from(["goals_for >= 0", "goals_for >= 5", "dist(robot(1) - ball) < 0.1"]),
            st.just(None),
        )
        chosen = st.one_of(sane, sane, sane, _expectations)
        for kind, formula, window in draw(st.lists(chosen, min_size=1, max_size=2)):
            lines.append(f"      - {kind}: {_yaml(formula)}")
            if window is not None:
                lines.append(f"        {window[0]}: {_yaml(window[1])}")
    text = "\n".join(lines) + "\n"
    mutate = draw(st.integers(0, 3)) == 0
    return draw(g.mutated_text(text, formulas_too=False)) if mutate else text


def _beside(work: Path) -> None:
    """The files the generated scenarios name: a team in the folder and in a subfolder, and
    one outside the folder (which must never be opened)."""
    team = (g.ROOT / "strategies" / "go-to-ball.yaml").read_text()
    (work / "project" / "sub").mkdir(parents=True, exist_ok=True)
    (work / "project" / "mine.yaml").write_text(team)
    (work / "project" / "sub" / "mine.yaml").write_text(team)
    (work / "outside.yaml").write_text(team)


def _no_raw(text: str, what: str) -> None:
    for char in RAW:
        if char in text:
            raise Misbehaved(f"{what}: {char!r} printed raw:\n{text}")


def check_played_scenario(data: tuple[str, bool], work: Path) -> None:
    """`teamplay test` on the file (0, 1 or 2 with clear lines); then, when asked, pytest."""
    text, by_pytest = data
    _beside(work)
    path = work / "project" / "fuzz.scenario.yaml"
    path.write_text(text, encoding="utf-8")
    failures = work / "failures"
    code, out, err = run(["test", str(path), "--workers", "1", "--failures", str(failures)])
    if code not in (0, 1, 2):
        raise Misbehaved(f"test exit {code}:\n{out}{err}")
    if code == 2 and "nothing was played" in out:  # a file that does not check: diagnostics
        if not any(_DIAGNOSTIC.match(line) for line in out.splitlines()):
            raise Misbehaved(f"test exit 2 without a diagnostic line:\n{out}")
    else:
        _clear_error(code, err, "test")
    _no_raw(out + err, "test")
    if code == 1:  # each failing run its own replay and page
        replays = list(failures.glob("*.jsonl.gz"))
        if len(list(failures.glob("*.html"))) != len(replays) or not replays:
            raise Misbehaved(f"test: failing runs without their own replay and page:\n{out}")
    if by_pytest:
        _pytest(path, work)


def _pytest(path: Path, work: Path) -> None:
    import pytest

    out = io.StringIO()
    argv = [str(path), "-q", "-p", "no:cacheprovider", "-p", "no:randomly"]
    argv += ["--teamplay-failures", str(work / "pytest-failures"), "--rootdir", str(work)]
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        code = pytest.main(argv)
    shown = out.getvalue()
    if int(code) not in (0, 1, 5) or "Traceback" in shown or "INTERNALERROR" in shown:
        raise Misbehaved(f"pytest exit {int(code)}:\n{shown}")
    if "ERROR collecting" in shown:
        raise Misbehaved(f"pytest: the file failed to collect:\n{shown}")
    _no_raw(shown, "pytest")


# ------------------------------------------------------------------ the environment

_hostile = [None, "x", -1, 0, 1, 2.5, math.nan, math.inf, True, 2**64, 1 + 2j, [], {}, ["x"]]
_faults = st.lists(
    st.one_of(
        st.sampled_from(["x", None, 3]),
        st.builds(
            Fault,
            st.sampled_from(["home", "away", "north"]),
            st.sampled_from([0, 4, 5, 99, -1, True]),
            st.sampled_from([0.0, 1.0, -1.0, math.nan, 1e9]),
            st.sampled_from(["stop", "mute", "explode"]),
        ),
    ),
    max_size=2,
)
_env_options = st.fixed_dictionaries(
    {"control": st.sampled_from(["roles", "motors", "roles", "motors", "joystick"])},
    optional={
        "side": _mostly("east", st.sampled_from(["north", None, 1])),
        "faults": _mostly([Fault("home", 1, 0.5)], st.one_of(_faults, st.sampled_from(_hostile))),
        "max_cycles": _mostly(3, st.sampled_from([1, 0, True, 2.5, 10**9, None, "3"])),
        "message_size": _mostly(0, st.sampled_from([2, 16, 17, -1, True, "2"])),
        "shaping": _mostly(
            None,
            st.one_of(
                st.dictionaries(
                    st.sampled_from(["kick", "ball_progress", "ball_distance", "goals", 3]),
                    st.sampled_from([*_hostile, 0.5]),
                    max_size=2,
                ),
                st.sampled_from(["x", 3]),
            ),
        ),
        "rules": _mostly(
            {"duration": 2.0},
            st.one_of(
                st.dictionaries(
                    st.sampled_from(["duration", "step", "noise", "stepp", "faults"]),
                    st.sampled_from([*_hostile, 0.5, 5, "east", [[1, 0]]]),
                    max_size=2,
                ),
                st.sampled_from([Rules(duration=2), "fast", 3]),
            ),
        ),
        "seed": _mostly(3, st.sampled_from(_hostile)),
        "replay": _mostly(
            "episode.jsonl.gz", st.sampled_from([None, 3, "", "/no/such/r.jsonl", "."])
        ),
        "render_mode": _mostly(None, st.sampled_from(["rgb_array", "ansi", 3])),
        "model": _mostly(None, st.sampled_from(["missing.npz", 3])),
    },
)
_actions = st.one_of(
    st.sampled_from([None, 5, "west_1", ["west_1"], {}]),
    st.dictionaries(
        st.sampled_from(["west_0", "west_1", "west_3", "east_1", "nobody", 0]),
        st.one_of(
            st.sampled_from([*_hostile, 0, 1, 2, np.int64(1), "1"]),
            st.lists(st.sampled_from([0.0, 0.5, 1.0, math.nan, 1j, None, 9.0]), max_size=4),
        ),
        max_size=3,
    ),
)
_env_inputs = st.tuples(
    _env_options,
    st.lists(st.sampled_from(_hostile[:10]), max_size=2),  # reset seeds
    st.lists(_actions, max_size=4),
)


def check_env(data: tuple[dict[str, Any], list[Any], list[Any]], work: Path) -> None:
    """Construct, reset and step the environment: it plays, or raises `TeamplayError`."""
    from teamplay.env import soccer_v0

    options, seeds, actions = data
    options = dict(options)
    team = "market-ql-grid" if options["control"] == "roles" else "go-to-ball"
    if isinstance(options.get("replay"), str) and options["replay"] == "episode.jsonl.gz":
        options["replay"] = str(work / "episode.jsonl.gz")
    if not isinstance(options.get("rules"), Rules | str | int):  # short episodes
        options["rules"] = {"duration": 2.0, **(options.get("rules") or {})}
    try:
        env = soccer_v0.parallel_env(team=team, opponent="riy", **options)
    except TeamplayError:
        return
    try:
        for seed in [*seeds, 1]:
            try:
                env.reset(seed=seed)
                break
            except TeamplayError:
                continue
        for step in actions:
            if not env.agents:
                break
            try:
                env.step(step)
            except TeamplayError:
                continue
    finally:
        env.close()
    left = [p.name for p in work.iterdir() if p.name.startswith(".episode")]
    if left:
        raise Misbehaved(f"env: temporary files left after close: {left}")


PLAY_TARGETS = {
    "scenario-play": Target(
        "scenario-play",
        lambda: st.tuples(played_scenario_files(), st.booleans()),
        check_played_scenario,
    ),
    "env": Target("env", lambda: _env_inputs, check_env),
}
TARGETS.update(PLAY_TARGETS)
