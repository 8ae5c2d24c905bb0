"""Small runs of the commands that write, for the output and signal tests: quick to play."""

from __future__ import annotations

from pathlib import Path

EXPERIMENT = """\
name: small
seed: 2
training:
  teams: [market-ql, market-ql-grid]
  against: [go-to-ball, basic-team]
  matches: {train}
evaluation:
  team: market-ql-grid
  against: [go-to-ball, basic-team]
  matches: {matches}
  cells: true
"""

FAILING_SCENARIO = """\
defaults:
  opponent: idle
  rules: {duration: 1, noise: 0.0}
scenarios:
  - name: scores five goals in a second
    team: go-to-ball
    seeds: 2
    expect:
      - at_end: goals_for >= 5
"""


def experiment(folder: Path, train: int = 2, matches: int = 2) -> Path:
    """Two teams trained side by side, `train` matches each; `matches` per opponent."""
    path = folder / "small.yaml"
    path.write_text(EXPERIMENT.format(train=train, matches=matches))
    return path


def failing_scenario(folder: Path) -> Path:
    path = folder / "fails.scenario.yaml"
    path.write_text(FAILING_SCENARIO)
    return path


def tree(folder: Path, leave_out: tuple[str, ...] = ()) -> dict[str, bytes]:
    """Every file under `folder` by its relative path, with its bytes."""
    return {
        str(p.relative_to(folder)): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file() and p.name not in leave_out
    }


def report_without_timing(path: Path) -> str:
    """report.md less the line that says how long each part took (the only one that varies)."""
    return "\n".join(line for line in path.read_text().splitlines() if " min" not in line)
