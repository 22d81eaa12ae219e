"""Read a plan back to the speaker and ask before the robot drives it (``--confirm``)."""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import TextIO

from adverbnav.errors import InstructionError
from adverbnav.plan import Plan

__all__ = ["confirm_plan"]

_YES = {"y", "yes", "yeah", "yep", "ok", "okay", "sure", "go", "drive"}


def confirm_plan(plan: Plan, ask: Callable[[str], str] = input, out: TextIO | None = None) -> None:
    """Show the readback (with its warnings) and ask; anything but a yes raises InstructionError.

    End of input (no terminal) counts as no: nothing drives unconfirmed.
    """
    out = out or sys.stderr
    print(plan.readback(), file=out, flush=True)
    try:
        answer = ask("Drive this plan? [y/N] ")
    except EOFError:
        answer = ""
    if answer.strip().lower() not in _YES:
        raise InstructionError(
            "The plan was not confirmed, so the robot does not drive; say the instruction again "
            "or answer 'y'."
        )
