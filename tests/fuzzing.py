"""What the fuzz tests share: hypothesis settings, hostile values and paths, and the exit check
(``adverbnav.cli.main`` in-process: exit 0 or 2, never a traceback)."""

from __future__ import annotations

import os
from pathlib import Path

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from tests.cli_runner import run_cli

FUZZ = settings(
    max_examples=25,
    deadline=None,
    database=None,
    # the same examples on every run, so CI is repeatable; ADVERBNAV_FUZZ_RANDOM=1 explores anew
    derandomize=not os.environ.get("ADVERBNAV_FUZZ_RANDOM"),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)

TEXT = st.text(
    alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"), max_size=12
)
NUMBER = st.one_of(
    st.sampled_from(["-1", "0", "nan", "inf", "-inf", "1e308", "1e-308", "-0", "1_0", "0x10",
                     "99999999999999999999", "", " ", "1,5", "½", "٣"]),
    st.integers(-(2**70), 2**70).map(str),
    st.floats().map(repr),
    TEXT,
)  # fmt: skip
SIZE = st.one_of(
    st.sampled_from(["0x0", "7x7", "8x8", "100000x100000", "4097x8", "x", "32x", "-8x8", ""]),
    st.tuples(st.integers(-5, 70000), st.integers(-5, 70000)).map(lambda t: f"{t[0]}x{t[1]}"),
    TEXT,
)
SMALL_SIZE = st.sampled_from(["32x24", "16x12"])


def hostile_path(kind: str, root: Path) -> str:
    """A path of a given hostile kind inside ``root`` (made on demand)."""
    (root / "afile").write_text("x")
    (root / "adir").mkdir(exist_ok=True)
    return {
        "missing": str(root / "missing" / "deeper"),
        "file": str(root / "afile"),
        "under_file": str(root / "afile" / "x.json"),
        "dir": str(root / "adir"),
        "fresh": str(root / "fresh"),
        "proc": "/proc/adverbnav-fuzz/x",
    }[kind]


PATH_KIND = st.sampled_from(["missing", "file", "under_file", "dir", "fresh", "proc"])


def check_exit(argv: list[str], allowed: tuple[int, ...] = (0, 2)) -> None:
    """``adverbnav ARGV`` exits with an allowed status, never a traceback; 2 says why."""
    code, _, err = run_cli(argv)
    assert code in allowed, (argv, code, err)
    assert "Traceback" not in err, (argv, err)
    if code == 2:
        assert err.strip(), argv


def some_options(draw, table: dict) -> list[str]:
    """Some of the options in ``table`` (name -> strategy of values, None for a flag)."""
    argv: list[str] = []
    for name in draw(st.lists(st.sampled_from(sorted(table)), unique=True, max_size=len(table))):
        value = table[name]
        if value is None:
            argv.append(name)
        else:
            argv.append(f"{name}={draw(value)}")
    return argv
