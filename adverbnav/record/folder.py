"""A run folder written under a unique ``.partial`` name and published by a rename.

The rename is the only way a run folder comes to exist, and renaming a folder onto a non-empty
one fails, so processes writing into one output folder at once never share or mix a folder.
"""

from __future__ import annotations

import errno
import os
import shutil
import tempfile
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

__all__ = ["MAX_SAME_NAME", "PartialFolder", "new_run_folder", "publish"]

MAX_SAME_NAME = 10_000
"""Most run folders of one name and second in one output folder."""


def publish(partial: Path, out_dir: Path, name: str) -> Path:
    """Rename ``partial`` to the first free ``NAME``, ``NAME-1``, ... under ``out_dir``."""
    for n in range(MAX_SAME_NAME):
        final = out_dir / (name if n == 0 else f"{name}-{n}")
        if final.exists():
            continue
        try:
            os.rename(partial, final)
        except OSError as error:
            if error.errno in (errno.EEXIST, errno.ENOTEMPTY):
                continue
            raise
        return final
    raise RuntimeError(f"more than {MAX_SAME_NAME} run folders named {name} in {out_dir}")


@dataclass
class PartialFolder:
    """A run folder being written: files go into ``partial``; ``finish()`` publishes it."""

    partial: Path
    out_dir: Path
    name: str

    def finish(self) -> Path:
        return publish(self.partial, self.out_dir, self.name)

    def discard(self) -> None:
        shutil.rmtree(self.partial, ignore_errors=True)


def new_run_folder(out_dir: Path | str | None, name: str) -> PartialFolder | None:
    """A fresh ``OUT/NAME-YYYYmmdd-HHMMSS.XXXX.partial`` (None when ``out_dir`` is None)."""
    if out_dir is None:
        return None
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stem = f"{name}-{datetime.now(UTC).strftime('%Y%m%d-%H%M%S')}"
    partial = Path(tempfile.mkdtemp(prefix=f"{stem}.", suffix=".partial", dir=out))
    umask = os.umask(0)
    os.umask(umask)
    partial.chmod(0o777 & ~umask)
    return PartialFolder(partial, out, stem)
