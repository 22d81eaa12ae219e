"""Helpers for tests that run adverbnav as a real process and signal it like a terminal does."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PATIENCE_S = 120.0
"""How long a test waits for something to happen before it fails (s)."""


def start(*args: str, cwd: Path, stderr: int | None = None) -> subprocess.Popen:
    """``python -m adverbnav ARGS`` in its own process group (a terminal's foreground job)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    return subprocess.Popen(
        [sys.executable, "-m", "adverbnav", *args],
        cwd=cwd,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE if stderr is None else stderr,
        text=True,
        start_new_session=True,
    )


class Terminal:
    """A pseudo-terminal for a process's stderr, so it draws its progress bar there; a thread
    drains it so the process never blocks on a full terminal."""

    def __init__(self) -> None:
        import pty
        import threading

        self.master, self.slave = pty.openpty()
        self._chunks: list[bytes] = []
        self._reader = threading.Thread(target=self._drain, daemon=True)
        self._reader.start()

    def _drain(self) -> None:
        while True:
            try:
                chunk = os.read(self.master, 65536)
            except OSError:
                return
            if not chunk:
                return
            self._chunks.append(chunk)

    def read(self) -> str:
        """Everything written so far."""
        return b"".join(self._chunks).decode("utf-8", "replace")

    def close(self) -> None:
        with contextlib.suppress(OSError):
            os.close(self.slave)
        self._reader.join(timeout=5)
        with contextlib.suppress(OSError):
            os.close(self.master)


def wait_until(
    condition: Callable[[], bool], what: str, proc: subprocess.Popen | None = None
) -> None:
    """Poll ``condition`` until it holds; fail naming ``what`` if it never does."""
    deadline = time.monotonic() + PATIENCE_S
    while not condition():
        if proc is not None and proc.poll() is not None:
            out, err = proc.communicate()
            raise AssertionError(f"the process ended before {what}: rc {proc.returncode}\n{err}")
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


def ctrl_c(proc: subprocess.Popen) -> None:
    """SIGINT to the whole process group, as Ctrl-C in a terminal sends it."""
    os.killpg(proc.pid, signal.SIGINT)


def descendants(pid: int) -> set[int]:
    """Process ids below ``pid`` (Linux /proc)."""
    parents: dict[int, int] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            parents[int(entry.name)] = int(stat.rsplit(")", 1)[1].split()[1])
    found, frontier = set(), {pid}
    while frontier:
        frontier = {child for child, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def alive(pid: int) -> bool:
    """True while ``pid`` exists and is not a zombie."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def finish(proc: subprocess.Popen) -> tuple[int, str, str]:
    """Wait for the process; (return code, stdout, stderr)."""
    out, err = proc.communicate(timeout=PATIENCE_S)
    return proc.returncode, out, err
