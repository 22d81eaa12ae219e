"""The compile cache: libraries verified before loading, built once under a lock, clean temps."""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

import casadi as ca
import pytest

from adverbnav.control import compile_cache
from adverbnav.control.compile_cache import compile_library, compiler_path, library_is_valid

pytestmark = pytest.mark.skipif(compiler_path() is None, reason="needs a C compiler")

TINY = """
import casadi as ca
x = ca.SX.sym("x", 2)
TINY = ca.nlpsol("tiny", "ipopt", {"x": x, "f": (x[0] - 1) ** 2 + (x[1] - 2) ** 2},
                 {"print_time": False, "ipopt": {"print_level": 0, "sb": "yes"}})
"""


def _tiny() -> ca.Function:
    scope: dict = {}
    exec(TINY, scope)
    return scope["TINY"]


def _solves(library: Path) -> bool:
    solver = ca.nlpsol("tiny", "ipopt", str(library), {"print_time": False,
                       "ipopt": {"print_level": 0, "sb": "yes"}})  # fmt: skip
    return abs(float(solver(x0=[0, 0])["x"][1]) - 2.0) < 1e-6


def test_a_truncated_or_garbage_library_is_rebuilt_not_loaded(tmp_path):
    library = compile_library(_tiny(), "tiny", tmp_path)
    assert library is not None and library_is_valid(library) and _solves(library)
    data = library.read_bytes()
    library.write_bytes(data[: len(data) // 2])
    assert not library_is_valid(library)
    again = compile_library(_tiny(), "tiny", tmp_path)
    assert again == library and library_is_valid(library) and _solves(library)
    library.with_name(library.name + ".sha256").write_text("garbage")
    assert not library_is_valid(library)
    assert library_is_valid(compile_library(_tiny(), "tiny", tmp_path))


def test_an_unusable_cache_gives_one_warning_line_and_no_library(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    compile_cache.forget_warnings()
    assert compile_library(_tiny(), "tiny", blocker / "cache") is None
    assert compile_library(_tiny(), "tiny", blocker / "cache") is None
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("adverbnav: warning: the solver cache")


def test_a_killed_builds_temp_folder_is_removed_by_the_next_build(tmp_path):
    stale = Path(tempfile.gettempdir()) / "adverbnav-build-4194399-leftover"
    stale.mkdir(exist_ok=True)
    (stale / "tiny.c").write_text("/* half written */")
    compile_library(_tiny(), "tiny", tmp_path)
    assert not stale.exists()
    assert not list(Path(tempfile.gettempdir()).glob("adverbnav-build-*-leftover"))


@pytest.mark.slow
def test_processes_compiling_the_same_solver_at_once_build_it_once(tmp_path):
    script = (
        TINY
        + f"""
import sys
from pathlib import Path
sys.path.insert(0, {str(Path(__file__).resolve().parents[2])!r})
from adverbnav.control.compile_cache import compile_library
library = compile_library(TINY, "tiny", Path({str(tmp_path)!r}))
print(library.stat().st_ino)
"""
    )
    procs = [
        subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
        for _ in range(4)
    ]
    inodes = {proc.communicate(timeout=300)[0].strip() for proc in procs}
    assert all(proc.returncode == 0 for proc in procs)
    assert len(inodes) == 1, "the library was built (and replaced) more than once"
    assert sorted(p.suffix for p in tmp_path.iterdir()) == [".lock", ".sha256", ".so"]
