"""The solver plumbing the MPC and the MHE share: code generation, the compile cache, nlpsol.

With ``jit`` and a C compiler on the PATH, an NLP's functions are generated as C, compiled with
``-O2`` and cached under the user's cache folder (``ADVERBNAV_CACHE``, else
``$XDG_CACHE_HOME/adverbnav/casadi``) keyed by a hash of the code, the flags and the casadi
version, so building the same problem again loads the library instead of compiling (see
``compile_cache``: libraries are verified by size and hash before loading and built under a
lock). Without a compiler (or when compiling fails) the solver runs uncompiled, with one
warning line saying why.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from adverbnav.control.compile_cache import compile_library, compiler_path, warn_once
from adverbnav.lifeline import ctrl_c_noted

__all__ = [
    "SolverSlot",
    "cache_dir",
    "compile_library",
    "compiler_path",
    "silent_options",
    "solver_slot",
    "solver_status",
]


def cache_dir(override: str | None = None) -> Path:
    """Folder that holds compiled solver libraries (created on demand)."""
    if override:
        return Path(override)
    env = os.environ.get("ADVERBNAV_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "adverbnav" / "casadi"


def solver_slot(
    name: str,
    plugin: str,
    nlp: dict[str, ca.SX],
    options: dict[str, Any],
    jit: bool,
    cache: str | None,
    pack: Callable[[ca.Function], ca.Function],
) -> tuple[SolverSlot, bool]:
    """A :class:`SolverSlot` of ``plugin`` for ``nlp``, each instance wrapped by ``pack``, and
    whether it runs compiled code: compiled (and cached, see :func:`compile_library`) when
    ``jit`` and a compiler allow, else plain. fatrop's slot is stateful."""
    plain = ca.nlpsol(name, plugin, nlp, {**options, "expand": True})
    loaded = None
    if jit:
        try:
            library = compile_library(plain, name, cache_dir(cache))
            loaded = None if library is None else ca.nlpsol(name, plugin, str(library), options)
        except (OSError, RuntimeError) as error:  # an unloadable library: run plain
            warn_once(f"the compiled {name} could not be loaded ({str(error).splitlines()[-1]}); "
                      "solving without compiled code (slower).")  # fmt: skip
            loaded = None
    ready = [plain if loaded is None else loaded]

    def make() -> ca.Function:
        if ready:
            return ready.pop()
        if loaded is not None:
            return ca.nlpsol(name, plugin, str(library), options)
        return ca.nlpsol(name, plugin, nlp, {**options, "expand": True})

    slot = SolverSlot(plugin, lambda: pack(make()), stateful=plugin == "fatrop")
    return slot, loaded is not None


def _solve(function: ca.Function, packed: np.ndarray) -> tuple[np.ndarray, dict[str, Any]]:
    out = np.array(function(packed).nonzeros())
    return out, function.stats()


def solve_uninterrupted(
    function: ca.Function, packed: np.ndarray
) -> tuple[np.ndarray, dict[str, Any]]:
    """``function(packed)`` as a flat array, and its stats; a Ctrl-C meanwhile is raised after.

    CasADi polls Python for signals while it solves and consumes a pending KeyboardInterrupt
    (the solve then returns as if nothing happened), and one landing in its numpy conversion
    turns into a SystemError. So while the call and the conversion run, Ctrl-C only notes
    itself; once they are done the interrupt is raised here.
    """
    with ctrl_c_noted():
        return _solve(function, packed)


class SolverSlot:
    """A solver that can be replaced by a fresh instance.

    fatrop keeps internal state from one solve to the next (it shapes the iterations of the
    next solve), which is a warm start for consecutive MPC problems but makes an unrelated
    problem after ``reset`` depend on history; ``refresh`` rebuilds the solver so that the
    same inputs after a reset give the same outputs."""

    def __init__(self, plugin: str, make: Callable[[], ca.Function], stateful: bool) -> None:
        self.plugin = plugin
        self._make = make
        self._stateful = stateful
        self.function = make()
        self._used = False

    def __call__(self, packed: np.ndarray) -> np.ndarray:
        """The solution as a flat array (see :func:`solve_uninterrupted`)."""
        self._used = True
        self._stats: dict[str, Any] = {}
        out, self._stats = solve_uninterrupted(self.function, packed)
        return out

    def stats(self) -> dict[str, Any]:
        """Stats of the last call."""
        return getattr(self, "_stats", {})

    def refresh(self) -> None:
        """Replace a used, stateful solver by a fresh one (keeps the old one if that fails)."""
        if self._stateful and self._used:
            try:
                self.function = self._make()
            except RuntimeError:
                return
            self._used = False


def solver_status(stats: dict[str, Any]) -> str:
    """A readable one-line status from an nlpsol's ``stats()``."""
    done = "converged" if stats.get("success", False) else "did not converge"
    return f"{done} in {stats.get('iter_count', '?')} iterations ({stats.get('return_status')})"


def silent_options(
    plugin: str, max_iter: int, tolerance: float, mu_init: float = 0.1
) -> dict[str, Any]:
    """nlpsol options of ``plugin`` that print nothing, with its iteration limit and tolerance."""
    if plugin == "fatrop":
        return {
            "print_time": False,
            "fatrop": {
                "print_level": 0,
                "max_iter": max_iter,
                "tolerance": tolerance,
                "mu_init": mu_init,
            },
        }
    return {
        "print_time": False,
        "ipopt": {
            "print_level": 0,
            "sb": "yes",
            "max_iter": max_iter,
            "tol": tolerance,
            "warm_start_init_point": "yes",
            "mu_init": 1e-3,
        },
    }
