"""Running scenarios: every seed of a scenario (on worker processes, in seed order whatever
the count), and a replay with a viewer page of each failing seed."""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

from teamplay.util.errors import OutputError
from teamplay.util.files import cannot_write, no_temporaries_left

from ..pool import worker_pool
from .model import Scenario
from .run import Outcome, SeedOutcome, play_seed

__all__ = ["Outcome", "record_failures", "run", "run_many"]


def _job(job: tuple[Scenario, int]) -> SeedOutcome:
    scenario, seed = job
    return play_seed(scenario, seed)


def run_many(
    scenarios: Sequence[Scenario],
    workers: int = 1,
    failures: Path | None = None,
    seeds: dict[str, Sequence[int]] | None = None,
) -> list[Outcome]:
    """Every scenario over its seeds (or `seeds[name]`); with `failures`, each failing seed
    is played again into a replay and a viewer page there."""
    jobs = [
        (scenario, seed)
        for scenario in scenarios
        for seed in (seeds or {}).get(scenario.name, scenario.seeds)
    ]
    if workers > 1 and len(jobs) > 1:
        with worker_pool(min(workers, len(jobs))) as pool:
            played = list(pool.imap(_job, jobs, chunksize=1))
    else:
        played = [_job(job) for job in jobs]
    out: dict[int, Outcome] = {}
    for (scenario, _), seed_outcome in zip(jobs, played):
        outcome = out.setdefault(id(scenario), Outcome(scenario, []))
        outcome.seeds.append(seed_outcome)
    results = [out[id(s)] for s in scenarios if id(s) in out]
    if failures is not None:
        record_failures(results, failures)
    return results


def record_failures(results: Sequence[Outcome], folder: Path) -> None:
    """A replay and a viewer page of each failing seed in `folder`; one that cannot be written
    is an `OutputError` (raised once the others are written), and leaves no temporary file."""
    error: OutputError | None = None
    for outcome in results:
        for seed in outcome.seeds:
            if seed.passed:
                continue
            try:
                _record(outcome.scenario, seed, folder)
            except OSError as exc:
                error = error or cannot_write(folder, "the replay of a failing run", exc)
    if error is not None:
        raise error


def run(scenario: Scenario, workers: int = 1, failures: Path | None = None) -> Outcome:
    return run_many([scenario], workers, failures)[0]


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]+", "-", text).strip("-")[:60] or "scenario"


def replay_stem(scenario: Scenario) -> str:
    """The start of the names of a scenario's failure files: its file's and its own name, made
    safe for any file system (and cut short), then a digest of the file's full path and the
    exact name, so that no two scenarios share one (names that agree in their first 60
    characters, differ only in punctuation, or the same file name in two folders)."""
    from hashlib import sha256

    try:
        where = str(Path(scenario.path).resolve())
    except OSError:  # (a path the system cannot look up: as written)
        where = scenario.path
    digest = sha256(f"{where}\0{scenario.name}".encode("utf-8", "surrogatepass")).hexdigest()
    name = Path(scenario.path).name.removesuffix(".scenario.yaml")
    return f"{_slug(name)}-{_slug(scenario.name)}-{digest[:10]}"


def _record(scenario: Scenario, seed: SeedOutcome, folder: Path) -> None:
    """The failing seed once more, to the end, into a replay and its viewer page."""
    from ..viewer import write_viewer

    folder.mkdir(parents=True, exist_ok=True)
    replay = folder / f"{replay_stem(scenario)}-seed{seed.seed}.jsonl.gz"
    with no_temporaries_left(replay):
        play_seed(scenario, seed.seed, replay)
    seed.replay = str(replay)
    page = replay.with_name(replay.name.removesuffix(".jsonl.gz") + ".html")
    write_viewer(replay, page)
    seed.page = str(page)
