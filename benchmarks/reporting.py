"""What every benchmark does with its figures besides printing them: an optional JSON file.

Imported by the benchmark scripts beside it (``python benchmarks/NAME.py`` puts this folder
on the import path).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

__all__ = ["write_json"]


def write_json(path: Path | None, report: Any, announce: bool = False) -> None:
    """Write ``report`` as indented JSON to ``path`` (its folder made); nothing when None."""
    if path is None:
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(report, indent=1), encoding="utf-8")
    if announce:
        print(f"wrote {path}")
