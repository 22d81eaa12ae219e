"""A run folder written under a ``.partial`` name and renamed when complete."""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

__all__ = ["PartialFolder", "new_run_folder"]


@dataclass
class PartialFolder:
    """A run folder being written: files go into ``partial``; ``finish()`` renames it."""

    partial: Path
    final: Path

    def finish(self) -> Path:
        self.partial.rename(self.final)
        return self.final

    def discard(self) -> None:
        shutil.rmtree(self.partial, ignore_errors=True)


def new_run_folder(out_dir: Path | str | None, name: str) -> PartialFolder | None:
    """``OUT/NAME-YYYYmmdd-HHMMSS[-n].partial`` created (None when ``out_dir`` is None)."""
    if out_dir is None:
        return None
    stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
    base = Path(out_dir) / f"{name}-{stamp}"
    final, n = base, 1
    while final.exists() or final.with_name(final.name + ".partial").exists():
        final = base.with_name(f"{base.name}-{n}")
        n += 1
    partial = final.with_name(final.name + ".partial")
    partial.mkdir(parents=True)
    return PartialFolder(partial, final)
