"""Reading a scenario file (`*.scenario.yaml`): one or more scenarios, each a situation and
what the team under test should do in it. Every problem is a diagnostic (codes, places,
did-you-mean), as for strategy files; the formulas are checked by `formulas.py`."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

from teamplay.dsl.diagnostics import Diagnostic
from teamplay.dsl.load.reader import Reader, is_number, is_whole
from teamplay.dsl.nodes import Span
from teamplay.engine.rules import OPTION_RANGES, Fault, Rules, match_setup
from teamplay.util.errors import MatchFileError, Place, SourceError
from teamplay.util.names import closest_name
from teamplay.util.yamlsource import YamlList, YamlMap, load_yaml, read_text

from .model import KINDS, Expectation, Placement, Scenario

FILE_KEYS = {
    "scenarios": "a list of scenarios",
    "defaults": "fields every scenario of the file takes unless it gives its own",
}
SCENARIO_KEYS = {
    "name": "what the scenario shows (required; the test's name)",
    "doc": "more words on it",
    "team": "the team under test: a strategy file (relative to this file) or a shipped name",
    "opponent": "its opponent (default idle: robots that stand still)",
    "side": "the end the team under test plays from: west (default) or east",
    "set": "params of the team under test set to other values, {name: value}",
    "opponent_set": "params of the opponent set to other values",
    "rules": "rule overrides, as in a match file (duration default 10 s)",
    "faults": "faults, as in a match file: {team: home|away, player, at, kind}",
    "setup": "{ball, home, away}: where the ball and robots start (others: kick-off formation)",
    "seeds": "a number of seeds (1..N) or a list of them (default 1)",
    "rate": "the share of the seeds in which every expectation must hold (default 1)",
    "each_seed": "true: one test per seed instead of one for the scenario",
    "expect": "a list of expectations: {eventually|always|never|at_end: formula, ...}",
}
EXPECT_KEYS = {
    "eventually": "holds at some step (within `within` s)",
    "always": "holds at every step (between `after` and `until`)",
    "never": "holds at no step (between `after` and `until`)",
    "at_end": "holds at the last step",
    "within": "for `eventually`: by this time (s)",
    "after": "for `always`, `never`: from this time (s)",
    "until": "for `always`, `never`: to this time (s)",
}
SETUP_KEYS = {
    "ball": "[x, y], or {at: [x, y], velocity: [vx, vy]}",
    "home": "the team under test's robots: {player: [x, y] or [x, y, heading] or {at, heading}}",
    "away": "the opponent's robots, likewise",
}
DEFAULT_DURATION = 10.0
IDLE = Path(__file__).with_name("idle.yaml")  # the default opponent: robots that stand still


def team_spec(value: str, folder: Path) -> str:
    """A scenario's team: a file relative to the scenario's folder, `idle`, or a shipped
    name (left to the team finder)."""
    local = folder / value
    try:
        if local.is_file():
            return str(local)
    except OSError:  # a name the system cannot look up (too long, say): not a file here
        pass
    return str(IDLE) if value == IDLE.stem else value


def outside(value: str, folder: Path) -> str | None:
    """Why a scenario's `team: value` is refused before anything is opened, or None: like
    `extends`, a team is a file in the scenario's folder or below it (relative to the
    scenario file), `idle`, or a shipped team's name; a learning team's `=MODEL.npz` likewise
    names a file in that folder tree."""
    from teamplay.dsl.teams import shipped_teams, split_spec

    name, model = split_spec(value)
    top = folder.resolve()
    for part in (name, model):
        if part is None or part == IDLE.stem or (part is name and part in shipped_teams()):
            continue
        if "\x00" in part:
            return f"{part!r} is not a file name"
        try:
            inside = (folder / part).resolve().is_relative_to(top)
        except (OSError, ValueError):  # (a name the system cannot look up: too long, say)
            return f"{part[:40]!r} cannot be looked up"
        if not inside:
            return (
                f"{part!r} is outside this scenario's folder ({top}); a team is a file in that "
                "folder or below it, or a shipped team's name (such as `market`)"
            )
    return None


MAX_SEEDS = 1000


class ScenarioReader(Reader):
    def __init__(self, path: Path):
        super().__init__()
        self.path = path

    def read(self) -> tuple[list[Scenario], str]:
        name = str(self.path)
        try:
            text = read_text(self.path)
            data = load_yaml(text, name)
        except SourceError as exc:
            hint = getattr(exc, "hint", None)
            self.report("TP001", exc.message, exc.place or Place(name), hint=hint)
            return [], ""
        if not isinstance(data, YamlMap) or not isinstance(data.get("scenarios"), YamlList):
            place = data.place if isinstance(data, YamlMap | YamlList) else Place(name, 1, 1)
            self.report(
                "TP002",
                "a scenario file is a mapping with `scenarios:`, a list of scenarios",
                place,
            )
            return [], text
        self.unknown_keys(data, FILE_KEYS, "unknown section `{}`", "a scenario file")
        defaults = data.get("defaults")
        if defaults is not None and not isinstance(defaults, YamlMap):
            self.report("TP002", "`defaults` takes a mapping of scenario fields", data.place)
            defaults = None
        out = []
        names: set[str] = set()
        items = data["scenarios"]
        for index, item in enumerate(items):
            if not isinstance(item, YamlMap):
                self.report(
                    "TP002", "each scenario is a mapping {name, team, ...}", items.item_place(index)
                )
                continue
            merged = _merged(defaults, item)
            scenario = self.scenario(merged, items.item_place(index))
            if scenario is None:
                continue
            if scenario.name in names:
                self.report(
                    "TP002", f"two scenarios are called {scenario.name!r}", merged.key_place("name")
                )
            names.add(scenario.name)
            out.append(scenario)
        return out, text

    # -------------------------------------------------------------- one scenario

    def scenario(self, item: YamlMap, place: Place) -> Scenario | None:
        self.unknown_keys(item, SCENARIO_KEYS, "unknown field `{}` in a scenario", "a scenario")
        name = item.get("name")
        if not isinstance(name, str) or not name.strip():
            self.report("TP002", "a scenario needs a `name`", place)
            return None
        span = Span.at(item.key_place("name") if "name" in item else place, 4)
        team = self.team(item, "team", required=True)
        opponent = self.team(item, "opponent") or str(IDLE)
        side = item.get("side", "west")
        if side not in ("west", "east"):
            self.report("TP113", "`side` is west or east", item.value_place("side"))
            side = "west"
        rules, faults = self.rules(item)
        scenario = Scenario(
            name=name.strip(),
            path=str(self.path),
            span=span,
            team=team or "",
            opponent=opponent,
            side=side,
            team_set=self.sets(item, "set"),
            opponent_set=self.sets(item, "opponent_set"),
            rules=rules,
            faults=faults,
            seeds=self.seeds(item),
            rate=self.rate(item),
            each_seed=item.get("each_seed") is True,
            doc=item["doc"] if isinstance(item.get("doc"), str) else "",
            places=tuple(
                (key, Span.at(item.value_place(key), len(str(item[key]))))
                for key in ("team", "opponent")
                if key in item
            ),
        )
        if "setup" in item:
            scenario = self.setup(item, scenario)
        expect = item.get("expect")
        if not isinstance(expect, YamlList) or not expect:
            self.report(
                "TP002",
                "a scenario needs `expect`: a list such as `- eventually: goals_for > 0`",
                item.key_place("expect") if "expect" in item else item.place,
            )
            return None if team is None else scenario
        expectations = [self.expectation(expect, i, rules.duration) for i in range(len(expect))]
        return replace(scenario, expect=tuple(e for e in expectations if e is not None))

    def team(self, item: YamlMap, key: str, required: bool = False) -> str | None:
        value = item.get(key)
        if value is None:
            if required:
                self.report(
                    "TP002",
                    f"a scenario needs `{key}`: a strategy file or a shipped name",
                    item.place,
                )
            return None
        if not isinstance(value, str) or not value.strip():
            self.report(
                "TP002", f"`{key}` takes a strategy file or a shipped name", item.value_place(key)
            )
            return None
        refused = outside(value, self.path.parent)
        if refused is not None:
            self.report("TP124", f"`{key}` {refused}", item.value_place(key), len(value))
            return None
        return team_spec(value, self.path.parent)

    def sets(self, item: YamlMap, key: str) -> tuple[tuple[str, float], ...]:
        value = item.get(key)
        if value is None:
            return ()
        if not isinstance(value, YamlMap) or not all(
            isinstance(k, str) and is_number(v) and math.isfinite(v) for k, v in value.items()
        ):
            self.report("TP002", f"`{key}` takes {{param: number, ...}}", item.value_place(key))
            return ()
        return tuple((k, float(v)) for k, v in value.items())

    def rules(self, item: YamlMap) -> tuple[Rules, tuple[Fault, ...]]:
        data = YamlMap()
        data.place, data.key_places, data.value_places, data.text_origins = item.place, {}, {}, {}
        given = item.get("rules")
        if given is not None and not isinstance(given, YamlMap):
            self.report(
                "TP002",
                "`rules` takes a mapping of rule names to values",
                item.value_place("rules"),
            )
            given = None
        for source in [given] if given is not None else []:
            for key, value in source.items():
                data[key] = value
                data.key_places[key] = source.key_place(key)
                data.value_places[key] = source.value_place(key)
        if "faults" in item:
            data["faults"] = item["faults"]
            data.key_places["faults"] = item.key_place("faults")
            data.value_places["faults"] = item.value_place("faults")
        if "duration" not in data:
            data["duration"] = DEFAULT_DURATION
        try:
            setup = match_setup(data)
        except MatchFileError as exc:
            for problem in exc.problems:
                self.report("TP113", problem.message, problem.place or item.place)
            return Rules(duration=DEFAULT_DURATION), ()
        return setup.rules, setup.faults

    def seeds(self, item: YamlMap) -> tuple[int, ...]:
        value = item.get("seeds", 1)
        if is_whole(value) and 1 <= value <= MAX_SEEDS:
            return tuple(range(1, value + 1))
        listed = isinstance(value, YamlList) and 0 < len(value) <= MAX_SEEDS
        seed = OPTION_RANGES["seed"]
        if listed and all(seed.contains(v) for v in value) and len(set(value)) == len(value):
            return tuple(value)
        self.report(
            "TP113",
            f"`seeds` takes a number of seeds (1 to {MAX_SEEDS}) or a list of different seeds, "
            f"each a whole number from 0 to {int(seed.high)} (2**53 - 1)",
            item.value_place("seeds"),
        )
        return (1,)

    def rate(self, item: YamlMap) -> float:
        value = item.get("rate", 1.0)
        if is_number(value) and 0 < value <= 1:
            return float(value)
        self.report(
            "TP113",
            "`rate` is a share of the seeds, more than 0 and at most 1",
            item.value_place("rate"),
        )
        return 1.0

    def setup(self, item: YamlMap, scenario: Scenario) -> Scenario:
        given = item["setup"]
        if not isinstance(given, YamlMap):
            self.report("TP002", "`setup` takes {ball, home, away}", item.value_place("setup"))
            return scenario
        self.unknown_keys(given, SETUP_KEYS, "unknown field `{}` in `setup`", "a setup")
        ball = self.placement(given, "ball", ball=True) if "ball" in given else None
        teams: dict[str, tuple[tuple[int, Placement], ...]] = {}
        for side in ("home", "away"):
            robots = given.get(side)
            if robots is None:
                teams[side] = ()
                continue
            if not isinstance(robots, YamlMap):
                self.report(
                    "TP002", f"`{side}` takes {{player: [x, y], ...}}", given.value_place(side)
                )
                teams[side] = ()
                continue
            placed = []
            for player in robots:
                if not is_whole(player) or not 0 <= player < scenario.rules.team_size:
                    top = scenario.rules.team_size - 1
                    message = f"player {player!r} does not exist: players are 0 to {top}"
                    self.report("TP123", message, robots.key_place(player))
                    continue
                spot = self.placement(robots, player)
                if spot is not None:
                    placed.append((player, spot))
            teams[side] = tuple(placed)
        return replace(scenario, ball=ball, home=teams["home"], away=teams["away"])

    def placement(self, container: YamlMap, key: Any, ball: bool = False) -> Placement | None:
        value = container[key]
        place = container.value_place(key)
        span = Span.at(place)
        heading = None
        velocity = (0.0, 0.0)
        if isinstance(value, YamlMap):
            self.unknown_keys(
                value,
                {"at", "velocity"} if ball else {"at", "heading"},
                "unknown field `{}`",
                "a placement",
            )
            point = value.get("at")
            if not ball and "heading" in value:
                heading = value["heading"] if is_number(value["heading"]) else math.nan
            if ball and "velocity" in value:
                velocity = _pair(value["velocity"]) or (math.nan, math.nan)
        else:
            point = value
            if not ball and isinstance(value, YamlList) and len(value) == 3:
                point, heading = value[:2], value[2] if is_number(value[2]) else math.nan
        xy = _pair(point)
        shape = (
            "[x, y] or {at: [x, y], velocity: [vx, vy]}"
            if ball
            else "[x, y], [x, y, heading] or {at: [x, y], heading}"
        )
        if xy is None or (heading is not None and not math.isfinite(heading)):
            self.report("TP002", f"a placement takes {shape}, in metres and radians", place)
            return None
        if not all(math.isfinite(v) for v in velocity):
            self.report("TP002", "`velocity` takes [vx, vy] in m/s", place)
            return None
        return Placement(xy[0], xy[1], span, heading, velocity[0], velocity[1])

    def expectation(self, items: YamlList, index: int, duration: float) -> Expectation | None:
        item = items[index]
        place = items.item_place(index)
        if not isinstance(item, YamlMap):
            self.report(
                "TP002", "an expectation is {eventually|always|never|at_end: formula}", place
            )
            return None
        self.unknown_keys(
            item, EXPECT_KEYS, "unknown field `{}` in an expectation", "an expectation"
        )
        kinds = [k for k in KINDS if k in item]
        if len(kinds) != 1:
            misspelt = any(k not in EXPECT_KEYS and closest_name(str(k), KINDS) for k in item)
            if kinds or not misspelt:  # (a misspelt kind was reported just now)
                self.report(
                    "TP002",
                    "an expectation takes exactly one of eventually, always, never, at_end",
                    item.place,
                )
            return None
        kind = kinds[0]
        formula = self.formula(item, kind, f"`{kind}`")
        if formula is None:
            return None
        times = {}
        for key, allowed in (
            ("within", ("eventually",)),
            ("after", ("always", "never")),
            ("until", ("always", "never")),
        ):
            if key not in item:
                continue
            if kind not in allowed:
                self.report(
                    "TP002",
                    f"`{key}` goes with {' and '.join(allowed)}",
                    item.key_place(key),
                    len(key),
                )
                continue
            value = item[key]
            if not is_number(value) or not 0 <= value <= duration:
                self.report(
                    "TP113",
                    f"`{key}` is a time in seconds, 0 to the duration ({duration:g})",
                    item.value_place(key),
                )
                continue
            times[key] = float(value)
        return Expectation(
            kind,
            formula,
            Span.at(item.key_place(kind), len(kind)),
            times.get("within"),
            times.get("after", 0.0),
            times.get("until"),
        )


def _merged(defaults: YamlMap | None, item: YamlMap) -> YamlMap:
    if defaults is None:
        return item
    out = YamlMap({**defaults, **item})
    out.place = item.place
    out.key_places = {**defaults.key_places, **item.key_places}
    out.value_places = {**defaults.value_places, **item.value_places}
    out.text_origins = {**defaults.text_origins, **item.text_origins}
    return out


def _pair(value: Any) -> tuple[float, float] | None:
    if isinstance(value, YamlList | list) and len(value) == 2 and all(is_number(v) for v in value):
        x, y = float(value[0]), float(value[1])
        return (x, y) if math.isfinite(x) and math.isfinite(y) else None
    return None


def read_scenarios(path: str | Path) -> tuple[list[Scenario], list[Diagnostic], str]:
    """The scenarios of a file, the diagnostics of its structure and its text."""
    reader = ScenarioReader(Path(path))
    scenarios, text = reader.read()
    return scenarios, reader.diagnostics, text
