"""Worker processes that die with their parent and leave Ctrl-C to it.

Ctrl-C in a terminal reaches every process of the foreground group, so a worker that kept the
default handler would print its own KeyboardInterrupt traceback. Workers therefore ignore
SIGINT (they start with it blocked, see ``spawning``) and the parent, which owns the run,
stops them. When the parent is killed outright
(SIGKILL, a crash) nothing in it runs any more, so each worker watches for that itself:
Linux's parent-death signal where available, and a thread that notices being re-parented.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import signal
import sys
import threading
from collections.abc import Iterator
from typing import Any

__all__ = [
    "ctrl_c_held_back",
    "ctrl_c_noted",
    "process_alive",
    "spawning",
    "stop_pool",
    "worker_init",
]

_PR_SET_PDEATHSIG = 1
_POLL_S = 0.5


def worker_init() -> None:
    """Call first in every worker process: ignore Ctrl-C, exit when the parent is gone."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    import multiprocessing

    # The spawning process, not getppid(): a worker started while its parent was exiting
    # may already belong to init by the time it gets here.
    spawner = multiprocessing.parent_process()
    parent = spawner.pid if spawner is not None and spawner.pid else os.getppid()
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent:  # the parent is already gone
        os._exit(1)
    threading.Thread(target=_watch, args=(parent,), daemon=True, name="lifeline").start()


def _watch(parent: int) -> None:
    event = threading.Event()
    while not event.wait(_POLL_S):
        if os.getppid() != parent:
            os._exit(1)


@contextlib.contextmanager
def ctrl_c_held_back() -> Iterator[None]:
    """Hold Ctrl-C back for a short, must-finish step; it is raised when the step is done.

    A child started meanwhile inherits the blocked signal, so a Ctrl-C that lands while a
    worker is still importing never reaches it. Off the main thread it does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


@contextlib.contextmanager
def ctrl_c_noted() -> Iterator[None]:
    """Inside, Ctrl-C only notes itself; it is raised as KeyboardInterrupt when the block ends.

    For calls into CasADi: its solvers poll Python for signals and consume a pending
    KeyboardInterrupt, and its SWIG layer swallows one raised in an argument conversion, so
    an interrupt raised inside would be lost. Blocking the signal is not enough: with other
    threads running, one of them takes it and Python still raises it in the main thread.
    Off the main thread, or under another handler than Python's default, it does nothing."""
    if (
        threading.current_thread() is not threading.main_thread()
        or signal.getsignal(signal.SIGINT) is not signal.default_int_handler
    ):
        yield
        return
    noted: list[int] = []
    signal.signal(signal.SIGINT, lambda signum, frame: noted.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    if noted:
        raise KeyboardInterrupt


spawning = ctrl_c_held_back
"""Wrap pool creation and ``submit`` in it: workers start with Ctrl-C held back."""


def process_alive(pid: int) -> bool:
    """Whether process ``pid`` exists (one owned by another user counts as alive)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def stop_pool(pool: Any) -> None:
    """Stop a ``ProcessPoolExecutor`` now: cancel what is queued and kill its workers, so an
    interrupted or failed run does not wait for the chunks still being computed."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    for process in processes:
        with contextlib.suppress(OSError, AttributeError, ValueError):
            process.kill()
    pool.shutdown(wait=True, cancel_futures=True)
