"""--confirm: the plan is read back and nothing drives without a yes."""

import io

import pytest

from adverbnav.errors import InstructionError
from adverbnav.language.confirm import confirm_plan
from adverbnav.language.rules import RulesParser


def _plan():
    return RulesParser().parse("Maybe drive slowly on the grass until the red barn")


def test_yes_lets_the_plan_drive_after_the_readback():
    out = io.StringIO()
    confirm_plan(_plan(), ask=lambda prompt: "y", out=out)
    assert "until you see 'red barn'" in out.getvalue()
    assert "Note: ignored 'maybe'" in out.getvalue()


@pytest.mark.parametrize("answer", ["", "n", "no", "later"])
def test_anything_but_yes_refuses(answer):
    with pytest.raises(InstructionError, match="not confirmed"):
        confirm_plan(_plan(), ask=lambda prompt: answer, out=io.StringIO())


def test_end_of_input_refuses():
    def closed(prompt):
        raise EOFError

    with pytest.raises(InstructionError, match="not confirmed"):
        confirm_plan(_plan(), ask=closed, out=io.StringIO())
