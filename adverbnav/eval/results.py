"""The results file of an evaluation: per-image counts in a CSV, appended as they finish, with
the run's fingerprint beside it so an interrupted run resumes and a different one is refused."""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from adverbnav.errors import ConfigError
from adverbnav.eval.metrics import TargetCounts

__all__ = ["ImageResult", "ResultStore", "replace_atomically"]


@dataclass(frozen=True)
class ImageResult:
    """Counts of the target for one (segmenter, image), and the segmenter's time on it."""

    segmenter: str
    """The segmenter spec as given."""
    key: str
    """The image's key in the data set."""
    counts: TargetCounts
    """Pixel counts of the target."""
    ms: float | None
    """Milliseconds the segmenter spent on the image (None for file: predictions)."""


_COLUMNS = (
    "segmenter", "key", "dice", "iou", "coverage",
    "intersection", "predicted", "truth", "valid", "ms",
)  # fmt: skip


class ResultStore:
    """Per-image results in a CSV, with the run's fingerprint in a JSON file beside it.

    ``open`` reads what an earlier run with the same fingerprint left (dropping a line cut
    short by an interruption) and refuses a file from a different run; ``append`` adds rows
    as they finish; ``finish`` rewrites the file in data set order.
    """

    def __init__(self, path: Path, fingerprint: dict) -> None:
        self.path = path
        self.meta = path.with_name(path.name + ".run.json")
        self.fingerprint = fingerprint

    def open(self) -> dict[tuple[str, str], ImageResult]:
        """Read back the results of an earlier run with the same fingerprint (nothing is
        written until the first result comes in)."""
        if self.meta.is_file():
            try:
                previous = json.loads(self.meta.read_text(encoding="utf-8"))
            except ValueError:
                previous = None
            if previous != self.fingerprint:
                raise ConfigError(
                    f"{self.path} holds results of a different run (another dataset, query set "
                    "or class mapping); choose another output or delete it."
                )
        elif self.path.exists():
            raise ConfigError(
                f"{self.path} exists but was not written by eval-seg (no {self.meta.name}); "
                "choose another output or delete it."
            )
        return self._read() if self.path.exists() else {}

    def _create(self) -> None:
        if not self.meta.is_file():
            _write_atomic(self.meta, json.dumps(self.fingerprint, indent=1) + "\n")
        if not self.path.exists():
            _write_atomic(self.path, ",".join(_COLUMNS) + "\n")

    def _read(self) -> dict[tuple[str, str], ImageResult]:
        raw = self.path.read_bytes()
        if raw and not raw.endswith(b"\n"):
            raw = raw[: raw.rfind(b"\n") + 1]
            with self.path.open("r+b") as handle:
                handle.truncate(len(raw))
        rows = list(csv.reader(io.StringIO(raw.decode("utf-8"))))
        if not rows or tuple(rows[0]) != _COLUMNS:
            raise ConfigError(
                f"{self.path} does not start with the eval-seg columns; delete it to start over."
            )
        done: dict[tuple[str, str], ImageResult] = {}
        for number, row in enumerate(rows[1:], 2):
            try:
                record = dict(zip(_COLUMNS, row, strict=True))
                counts = TargetCounts(
                    int(record["intersection"]), int(record["predicted"]),
                    int(record["truth"]), int(record["valid"]),
                )  # fmt: skip
                ms = float(record["ms"]) if record["ms"] else None
            except ValueError as exc:
                raise ConfigError(
                    f"Line {number} of {self.path} cannot be read ({exc}); delete the file to "
                    "start over."
                ) from exc
            done[(record["segmenter"], record["key"])] = ImageResult(
                record["segmenter"], record["key"], counts, ms
            )
        return done

    def append(self, results: list[ImageResult]) -> None:
        """Add finished rows; each batch goes out in one write of whole lines."""
        if results:
            self._create()
            with self.path.open("a", encoding="utf-8", newline="") as handle:
                handle.write(_rows_text(results))
                handle.flush()

    def finish(self, results: Iterable[ImageResult]) -> None:
        """Rewrite the file, complete, in data set order."""
        self._create()
        _write_atomic(self.path, ",".join(_COLUMNS) + "\n" + _rows_text(list(results)))

    def discard(self) -> None:
        """Remove both files (used when they were only a resume point)."""
        for path in (self.path, self.meta):
            path.unlink(missing_ok=True)


def _rows_text(results: list[ImageResult]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    for r in results:
        c = r.counts
        writer.writerow([
            r.segmenter, r.key, f"{c.dice:.6f}", f"{c.iou:.6f}", f"{c.coverage:.6f}",
            c.intersection, c.predicted, c.truth, c.valid,
            "" if r.ms is None else f"{r.ms:.3f}",
        ])  # fmt: skip
    return buffer.getvalue()


def replace_atomically(path: Path, write: Callable[[Path], object]) -> None:
    """Let ``write(temp)`` make the file beside ``path``, then rename it into place, so a
    reader never sees half a file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    temp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        write(temp)
        os.replace(temp, path)
    finally:
        temp.unlink(missing_ok=True)


def _write_atomic(path: Path, text: str) -> None:
    replace_atomically(path, lambda temp: temp.write_text(text, encoding="utf-8"))
