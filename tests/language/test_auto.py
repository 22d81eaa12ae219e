"""--parser auto: rules first; the LLM only where the rules plan has warnings."""

from adverbnav.language.auto import AutoParser
from adverbnav.language.llm import LLMParser
from adverbnav.language.rules import RulesParser
from tests.language.llm_helpers import Replay


def test_a_plan_without_warnings_never_asks_the_llm():
    backend = Replay([])
    auto = AutoParser(RulesParser(), LLMParser(backend))
    plan = auto.parse("drive slowly on the dirt road until the red barn")
    assert plan.legs[0].until == "red barn" and not backend.calls
    assert auto.last_source == "rules"


def test_the_llm_answer_with_fewer_warnings_wins():
    backend = Replay(["* grass: fast\n# oak tree"])
    auto = AutoParser(RulesParser(), LLMParser(backend))
    plan = auto.parse("Maybe drive fast on the grass until the oak tree")
    assert len(backend.calls) == 1
    assert auto.last_source == "llm" and plan.warnings == []
    assert (plan.legs[0].terrain, plan.legs[0].until) == (["grass"], "oak tree")


def test_an_unsafe_llm_answer_loses_to_the_rules_plan():
    backend = Replay(["* mud: fast", "* mud: fast"])
    auto = AutoParser(RulesParser(), LLMParser(backend, on_fallback=lambda message: None))
    plan = auto.parse("Maybe keep well clear of the mud, and take the gravel road")
    assert auto.last_source == "rules"
    assert plan.legs[0].terrain == ["gravel road"] and "mud" in plan.legs[0].avoid
