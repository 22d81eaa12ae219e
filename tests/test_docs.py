"""Every `adverbnav ...` command shown in README.md and docs/ parses with the CLI's own parser.

So the documentation cannot name a command or an option the code does not have. Options in
square brackets are optional parts of one command and are parsed with the rest. A command
written with placeholders (`...`, or upper-case names such as N, FILE, PORT) is checked for
its command and option names only.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import re
import shlex
from pathlib import Path

import pytest

from adverbnav.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^```(\w*)\s*$")
INLINE = re.compile(r"`(adverbnav [^`]+)`")
COMMAND = re.compile(r"(?:^|[|;&(]\s*|\s)(?:\S*/)?(adverbnav\s.*)$")


def _block_commands(text: str) -> list[str]:
    """Commands in shell code blocks, continuation lines joined, comments dropped."""
    found, in_shell, pending = [], False, ""
    for line in text.splitlines():
        fence = FENCE.match(line.strip())
        if fence:
            in_shell = not in_shell and fence.group(1) in ("", "bash", "sh", "shell", "console")
            pending = ""
            continue
        if not in_shell:
            continue
        line = pending + line.strip()
        if line.endswith("\\"):
            pending = line[:-1] + " "
            continue
        pending = ""
        match = COMMAND.search(line)
        if match:
            found.append(match.group(1))
    return found


def _argv(command: str) -> list[str] | None:
    """The arguments after `adverbnav`, or None for a placeholder like `adverbnav ...`."""
    words = shlex.split(command.replace("[", " ").replace("]", " "), comments=True)
    for stop in ("&&", "||", "|", ";", ">", "2>"):
        if stop in words:
            words = words[: words.index(stop)]
    args = words[1:]
    if not args or args[0] in ("...", "COMMAND"):
        return None
    return args


def _names_a_command(argv: list[str]) -> bool:
    """True for a bare command name such as `adverbnav eval-seg` or `adverbnav sim view`."""
    parser = build_parser()
    for word in argv:
        if word.startswith("-"):
            return False
        actions = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if not actions or word not in actions[0].choices:
            return False
        parser = actions[0].choices[word]
    return True


PLACEHOLDER = re.compile(r"^(\.\.\.|[A-Z][A-Z0-9_]*|\{[^}]*\}|[A-Z]+:[A-Z]+|\S*[A-Z]{2,}\S*)$")


def _has_placeholders(argv: list[str]) -> bool:
    return any(PLACEHOLDER.match(word) and not word.startswith("-") for word in argv)


def _option_names_exist(argv: list[str]) -> str | None:
    """None when the command path and every ``--option`` in ``argv`` exist, else what is wrong."""
    parser, words = build_parser(), list(argv)
    while words and not words[0].startswith("-"):
        actions = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if not actions:
            break
        name = words.pop(0)
        if name not in actions[0].choices:
            return f"no command '{name}'"
        parser = actions[0].choices[name]
    known = {option for action in parser._actions for option in action.option_strings}
    for word in words:
        option = word.split("=", 1)[0]
        if option.startswith("-") and option not in known:
            return f"no option {option}"
    return None


def _shown_commands() -> list[tuple[str, str]]:
    shown = []
    for path in DOCS:
        text = path.read_text(encoding="utf-8")
        commands = _block_commands(text)
        commands += [m.group(1) for m in INLINE.finditer(text)]
        shown += [(path.relative_to(ROOT).as_posix(), c) for c in commands]
    return shown


SHOWN = _shown_commands()


def test_the_docs_show_commands_at_all():
    pages = {page for page, _ in SHOWN}
    assert "README.md" in pages
    assert len(pages) >= 5, pages


@pytest.mark.parametrize(("page", "command"), SHOWN, ids=[f"{p}:{c[:60]}" for p, c in SHOWN])
def test_a_command_in_the_docs_parses(page, command):
    argv = _argv(command)
    if argv is None:
        pytest.skip("a placeholder, not a command")
    if _names_a_command(argv):
        return
    if _has_placeholders(argv):
        problem = _option_names_exist(argv)
        assert problem is None, f"{page}: `{command}`: {problem}"
        return
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            build_parser().parse_args(argv)
    except SystemExit as stop:
        assert stop.code == 0, f"{page}: `{command}` does not parse: {err.getvalue().strip()}"


def test_the_checker_rejects_a_wrong_command_name():
    assert _names_a_command(["eval-seg"])
    assert _names_a_command(["sim", "view"])
    assert not _names_a_command(["no-such-command"])


def test_the_placeholder_check_still_catches_wrong_names():
    assert _option_names_exist(["run", "...", "--foxglove", "PORT"]) is None
    assert _option_names_exist(["run", "...", "--no-such-option"]) == "no option --no-such-option"
    assert _option_names_exist(["no-such-command", "..."]) == "no command 'no-such-command'"


def test_the_checker_rejects_a_wrong_option():
    err = io.StringIO()
    with pytest.raises(SystemExit) as stop, contextlib.redirect_stderr(err):
        build_parser().parse_args(_argv("adverbnav run --scenario x --no-such-option 3"))
    assert stop.value.code == 2


def test_the_readme_python_example_runs():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "the README shows the public API in a python block"
    for block in blocks:
        with contextlib.redirect_stdout(io.StringIO()):
            exec(compile(block, "README.md", "exec"), {})


def test_every_command_says_what_it_does_and_shows_an_example():
    from adverbnav.cli import EXAMPLES, command_parsers

    for path, command in command_parsers(build_parser()):
        assert command.description, f"`adverbnav {path}` has no one-line description"
        assert len(command.description.strip().splitlines()[0]) <= 100, path
        assert path in EXAMPLES, f"`adverbnav {path}` shows no example in its --help"
        assert EXAMPLES[path] in command.format_help()
        argv = _argv(EXAMPLES[path])
        with contextlib.redirect_stderr(io.StringIO()):
            build_parser().parse_args(argv)  # a wrong example exits 2 here


def test_a_command_keeps_its_own_notes_above_its_example():
    from adverbnav.cli import command_parsers

    help_text = dict(command_parsers(build_parser()))["eval-seg"].format_help()
    assert "views=varied" in help_text and "prior:bottom=0.4" in help_text
    assert help_text.index("views=varied") < help_text.index("example:")
