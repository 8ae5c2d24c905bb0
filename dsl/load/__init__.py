"""Load a strategy file: YAML with places, `extends` merged in, formulas parsed, structure
checked, into the frozen strategy model (`dsl/strategy.py`).

Every problem is collected as a diagnostic rather than raised, so the linter reports them all.
Each section has its own reader: `sections` (params, let, broadcast, memory), `behaviours`,
`assign` and `learn`; `files` reads the files and merges them.
"""

from __future__ import annotations

from pathlib import Path

from ..diagnostics import Diagnostic
from ..strategy import Strategy
from .files import Draft, Loader


def load_strategy(path: str | Path) -> tuple[Strategy, list[Diagnostic]]:
    """Read a strategy file and its bases; return the model and the diagnostics found so far."""
    path = Path(path)
    loader = Loader()
    draft = Draft(path=str(path))
    loader.load(path, draft)
    return draft.freeze(loader.sources), loader.diagnostics
