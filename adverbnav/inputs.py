"""Checks for numbers, sizes and paths a user types, shared by every command.

Each ``argparse`` type here turns text into a value or rejects it with one sentence naming
the allowed range, so a bad option ends in exit status 2 before any work starts. The bounds
keep every allocation derived from an option sane: a frame is at most ``MAX_SIDE`` pixels on
a side, a seed fits 32 bits, worker counts are capped.
"""

from __future__ import annotations

import argparse
import math
import os
import tempfile
from collections.abc import Callable
from pathlib import Path

from adverbnav.errors import ConfigError

__all__ = [
    "MAX_SEED",
    "MAX_SIDE",
    "MAX_WORKERS",
    "bounded_float",
    "bounded_int",
    "check_input_file",
    "check_output_file",
    "check_output_folder",
    "frame_size",
    "parse_frame_size",
    "parse_reason",
    "run_seconds",
    "seed",
]

MAX_SEED = 2**32 - 1
"""Largest seed: seeds are 32-bit so every generator (numpy, torch, the simulator) takes them."""
MIN_SIDE = 8
MAX_SIDE = 4096
"""Largest camera frame side (pixels); a 4096x4096 frame and its labels take about 100 MB."""
MAX_WORKERS = 256
"""Most worker processes one command may start."""


def _int(text: str) -> int:
    try:
        return int(str(text).strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None


def seed(text: str) -> int:
    """A seed: a whole number from 0 to ``MAX_SEED``."""
    value = _int(text)
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(
            f"the seed must be a whole number from 0 to {MAX_SEED}, not {text}"
        )
    return value


def bounded_int(low: int, high: int) -> Callable[[str], int]:
    """An argparse type for a whole number in [low, high]."""

    def parse(text: str) -> int:
        value = _int(text)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(
                f"must be a whole number from {low} to {high}, not {text}"
            )
        return value

    parse.__name__ = "whole number"
    return parse


def bounded_float(
    low: float, high: float, *, low_open: bool = False, high_open: bool = False
) -> Callable[[str], float]:
    """An argparse type for a finite number in [low, high] (an open end excludes the bound)."""
    span = f"{'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"

    def parse(text: str) -> float:
        try:
            value = float(str(text).strip())
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None
        ok = math.isfinite(value) and (value > low if low_open else value >= low)
        ok = ok and (value < high if high_open else value <= high)
        if not ok:
            raise argparse.ArgumentTypeError(f"must be a finite number in {span}, not {text}")
        return value

    parse.__name__ = "number"
    return parse


run_seconds = bounded_float(0.0, 86400.0, low_open=True)
"""The argparse type of a run's time limit (``--max-time``): seconds, more than 0, at most a day."""


def parse_frame_size(text: str, option: str = "--size") -> tuple[int, int]:
    """'320x240' -> (320, 240); each side from ``MIN_SIDE`` to ``MAX_SIDE`` pixels."""
    w, sep, h = str(text).strip().lower().partition("x")
    if not sep or not w.isdigit() or not h.isdigit():
        raise ConfigError(f"{option} '{text}' must look like WIDTHxHEIGHT, for example 320x240.")
    width, height = int(w), int(h)
    if not (MIN_SIDE <= width <= MAX_SIDE and MIN_SIDE <= height <= MAX_SIDE):
        raise ConfigError(
            f"{option} '{text}' must be {MIN_SIDE} to {MAX_SIDE} pixels on each side, "
            "for example 320x240."
        )
    return width, height


def frame_size(text: str) -> tuple[int, int]:
    """``parse_frame_size`` as an argparse type."""
    try:
        return parse_frame_size(text)
    except ConfigError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix(f"--size '{text}' ")) from None


def _writable_dir(folder: Path, option: str, path: Path) -> None:
    probe = folder
    while not probe.exists():
        if probe.parent == probe:
            break
        probe = probe.parent
    if not probe.is_dir():
        raise ConfigError(f"{option} {path}: '{probe}' is a file, not a folder; give another path.")
    try:
        fd, name = tempfile.mkstemp(prefix=".adverbnav-probe.", dir=probe)
    except OSError as exc:
        raise ConfigError(
            f"{option} {path}: cannot write in '{probe}' ({exc.strerror}); give another path."
        ) from None
    os.close(fd)
    os.unlink(name)


def check_output_folder(path: str | Path, option: str) -> Path:
    """Fail now, not after the work, when ``path`` cannot become a folder to write into."""
    out = Path(path).expanduser()
    if out.exists() and not out.is_dir():
        raise ConfigError(f"{option} {out} is a file; give a folder.")
    _writable_dir(out, option, out)
    return out


def check_output_file(path: str | Path, option: str) -> Path:
    """Fail now, not after the work, when ``path`` cannot be written as a file."""
    out = Path(path).expanduser()
    if out.is_dir() or str(path).endswith(("/", os.sep)):
        raise ConfigError(f"{option} {out} is a folder; give a file name.")
    _writable_dir(out.parent, option, out)
    return out


def check_input_file(
    path: Path,
    what: str,
    max_bytes: int,
    error: type[Exception],
    missing: str,
    too_large: str,
) -> None:
    """``path`` must be a file of at most ``max_bytes``; else ``error`` with one sentence,
    "{what} '{path}' does not exist; {missing}." or "... is larger than N MiB; {too_large}."."""
    if not path.is_file():
        raise error(f"{what} '{path}' does not exist; {missing}.")
    if path.stat().st_size > max_bytes:
        size = f"{max_bytes >> 20} MiB" if max_bytes >= 1 << 20 else f"{max_bytes >> 10} KiB"
        raise error(f"{what} '{path}' is larger than {size}; {too_large}.")


def parse_reason(exc: BaseException) -> str:
    """A parser's complaint as one short line: 'line 3, column 5: found a tab' for YAML."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or getattr(exc, "context", None)
    if mark is not None and problem:
        return f"line {mark.line + 1}, column {mark.column + 1}: {' '.join(problem.split())}"
    return " ".join(str(exc).split()) or type(exc).__name__
