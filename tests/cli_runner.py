"""Run ``adverbnav.cli.main`` in-process the way a shell would: exit status and stderr."""

from __future__ import annotations

import contextlib
import io

from adverbnav.cli import main


def run_cli(argv: list[str]) -> tuple[int, str, str]:
    """(exit status, stdout, stderr); argparse's usage errors count as their exit status."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    return int(code), out.getvalue(), err.getvalue()


def assert_one_line_error(argv: list[str], *words: str) -> str:
    """The command fails with status 2 and one error line naming ``words``; returns it."""
    code, _, err = run_cli(argv)
    lines = [line for line in err.strip().splitlines() if not line.startswith("usage:")]
    assert code == 2, err
    assert "Traceback" not in err
    assert len(lines) == 1 or (len(lines) >= 1 and lines[-1].startswith("adverbnav")), err
    for word in words:
        assert word in lines[-1], lines[-1]
    return lines[-1]
