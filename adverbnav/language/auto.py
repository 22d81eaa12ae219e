"""The ``auto`` parser: the rules parser first, the LLM only where the rules had to guess.

The rules parser answers every instruction in about a millisecond. When its plan carries
warnings (something assumed or ignored) or it cannot read the instruction at all, and a model
is configured, the LLM is asked too; both answers have passed the same safety rules, and the
plan with fewer warnings is kept (the rules parser's on a tie: it is deterministic).
"""

from __future__ import annotations

from typing import Any

from adverbnav.errors import AdverbnavError
from adverbnav.language.llm import PlanSource
from adverbnav.plan import Plan

__all__ = ["AutoParser"]


class AutoParser:
    """``parse(text) -> Plan`` by the rules parser, asking ``llm`` where the rules guessed."""

    def __init__(self, rules: Any, llm: Any | None = None) -> None:
        self.rules = rules
        self.llm = llm
        self.last_source = PlanSource.RULES
        """Which parser gave the last plan: 'rules' or 'llm'."""

    def parse(self, text: str) -> Plan:
        self.last_source = PlanSource.RULES
        try:
            plan = self.rules.parse(text)
        except AdverbnavError:
            if self.llm is None:
                raise
            plan = None
        if self.llm is None or (plan is not None and not plan.warnings):
            return plan
        try:
            result = self.llm.parse_detailed(text)
        except AdverbnavError:
            if plan is None:
                raise
            return plan
        if (
            result.source is not PlanSource.LLM
        ):  # the LLM failed and its own fallback is the rules parser
            if plan is None:
                return result.plan
            return plan
        if plan is None or len(result.plan.warnings) < len(plan.warnings):
            self.last_source = PlanSource.LLM
            return result.plan
        return plan

    def close(self) -> None:
        if self.llm is not None:
            self.llm.close()
