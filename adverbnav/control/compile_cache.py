"""The cache of compiled solver libraries: verified before loading, built once, under a lock.

A library ``NAME_KEY.so`` (KEY: a hash of the generated C code, the compiler flags and the
casadi version) has a record ``NAME_KEY.so.sha256`` beside it holding its size and SHA-256.
A library is loaded only when both match, so a truncated or garbage file (which would crash
the process with SIGBUS when loaded) is rebuilt instead. Building takes an exclusive lock
(``NAME_KEY.lock``), so processes that need the same library at once build it once; the
others wait and load it. The C code is generated in a temporary folder named after the
building process, removed afterwards; one left by a killed build is removed by the next
build. A cache that cannot be written still serves the valid libraries it holds. Whenever no
compiled library can be had, one warning line says why and the solver runs uncompiled.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import casadi as ca

from adverbnav.lifeline import process_alive

__all__ = ["compile_library", "compiler_path", "forget_warnings", "library_is_valid", "warn_once"]

FLAGS = ("-O2", "-fPIC", "-shared")
_BUILD_PREFIX = "adverbnav-build-"
_WARNED: set[str] = set()


def compiler_path() -> str | None:
    return shutil.which("gcc") or shutil.which("cc")


def warn_once(message: str) -> None:
    """One line on stderr, once per process and message."""
    if message not in _WARNED:
        _WARNED.add(message)
        print(f"adverbnav: warning: {message}", file=sys.stderr, flush=True)


def forget_warnings() -> None:
    """Let every warning of :func:`warn_once` be given again (a fresh process's state)."""
    _WARNED.clear()


def _digest(path: Path) -> str:
    sha = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            sha.update(block)
    return sha.hexdigest()


def _record(library: Path) -> Path:
    return library.with_name(library.name + ".sha256")


def library_is_valid(library: Path) -> bool:
    """True when the library's size and SHA-256 match the record written beside it."""
    try:
        size_text, digest = _record(library).read_text(encoding="ascii").split()
        return library.stat().st_size == int(size_text) and _digest(library) == digest
    except (OSError, ValueError, UnicodeDecodeError):
        return False


def _remove_stale_builds() -> None:
    """Temp folders of builds whose process is gone (killed mid-build)."""
    for folder in Path(tempfile.gettempdir()).glob(f"{_BUILD_PREFIX}*"):
        pid = folder.name[len(_BUILD_PREFIX) :].split("-", 1)[0]
        if pid.isdigit() and not process_alive(int(pid)):
            shutil.rmtree(folder, ignore_errors=True)


@contextlib.contextmanager
def _lock(path: Path):
    """An exclusive lock on ``path``; yields False (no lock, nothing built) when it cannot be made."""
    try:
        handle = open(path, "a+b")  # noqa: SIM115 (held open for the lock's lifetime)
    except OSError:
        yield False
        return
    try:
        fcntl.flock(handle, fcntl.LOCK_EX)
        yield True
    finally:
        handle.close()


def compile_library(solver: ca.Function, name: str, folder: Path) -> Path | None:
    """The solver's NLP functions as a verified shared library, compiled once per code hash.

    None means no library could be had (no compiler, a failed compilation, or no valid
    library in a cache that cannot be written); the reason was printed as one warning."""
    _remove_stale_builds()
    with tempfile.TemporaryDirectory(prefix=f"{_BUILD_PREFIX}{os.getpid()}-") as tmp:
        generator = ca.CodeGenerator(f"{name}.c", {"with_header": False})
        generator.add(solver.oracle())
        for function in solver.get_function():
            generator.add(solver.get_function(function))
        generator.generate(tmp + os.sep)
        source = Path(tmp) / f"{name}.c"
        key = hashlib.sha256(
            source.read_bytes() + " ".join(FLAGS).encode() + ca.__version__.encode()
        ).hexdigest()
        library = folder / f"{name}_{key[:20]}.so"
        if library_is_valid(library):
            return library
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            warn_once(f"the solver cache {folder} cannot be made ({error.strerror}); "
                      "solving without compiled code (slower).")  # fmt: skip
            return None
        with _lock(folder / f"{name}_{key[:20]}.lock") as locked:
            if library_is_valid(library):  # built by another process while we waited
                return library
            if not locked or not os.access(folder, os.W_OK):
                warn_once(f"the solver cache {folder} is not writable and holds no valid "
                          f"{name} library; solving without compiled code (slower).")  # fmt: skip
                return None
            return _build(source, library, Path(tmp), name)


def _build(source: Path, library: Path, tmp: Path, name: str) -> Path | None:
    compiler = compiler_path()
    if compiler is None:
        warn_once("no C compiler (gcc or cc) on the PATH; solving without compiled code (slower).")
        return None
    built = tmp / f"{name}.so"
    result = subprocess.run(
        [compiler, *FLAGS, str(source), "-o", str(built), "-lm"],
        capture_output=True,
        text=True,
        check=False,
    )
    if result.returncode != 0:
        last = (result.stderr.strip().splitlines() or ["no message"])[-1]
        warn_once(f"compiling {name} failed ({last}); solving without compiled code (slower).")
        return None
    record = f"{built.stat().st_size} {_digest(built)}\n"
    staged = library.with_name(f".{library.name}.{os.getpid()}.tmp")
    staged_record = staged.with_name(staged.name + ".sha256")
    try:
        shutil.copyfile(built, staged)
        staged_record.write_text(record, encoding="ascii")
        os.replace(staged, library)  # atomic: a reader never loads half a library
        os.replace(staged_record, _record(library))
    except OSError as error:
        warn_once(f"the solver cache {library.parent} cannot be written ({error.strerror}); "
                  "solving without compiled code (slower).")  # fmt: skip
        return None
    finally:
        staged.unlink(missing_ok=True)
        staged_record.unlink(missing_ok=True)
    return library
