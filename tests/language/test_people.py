"""Instructions as people say them: the sets fixes were made against stay exact and safe.

The dev set and the first two unseen sets (``people_test``, ``people_test2``) were used for
fixes, so they join the gold set here; ``people_test3`` is still unseen and is only held to
the safety targets.
"""

import pytest

from adverbnav.language.rules import RulesParser
from tests.benchmarks import load_benchmark

bench = load_benchmark("parser_accuracy")


class _Args:
    parser = "rules"
    show_errors = False
    record = None


@pytest.mark.parametrize("name", ["gold", "dev", "test", "test2"])
def test_tuned_sets_are_exact_and_safe(name):
    row = bench.score_plans(RulesParser(), _Args(), name, bench.SETS[name])
    assert row["exact"] == 1.0
    assert row["faster_than_asked"] == 0 and row["prefers_avoided"] == 0


def test_unseen_set_is_safe():
    row = bench.score_plans(RulesParser(), _Args(), "test3", bench.SETS["test3"])
    assert row["faster_than_asked"] == 0 and row["prefers_avoided"] == 0


def test_every_number_misreading_ends_in_an_error_or_the_right_value():
    row = bench.score_numbers(RulesParser(), _Args(), bench.SETS["numbers"])
    assert row["right"] == 1.0 and row["misread"] == 0


def test_said_turns_and_landmark_routes():
    parser = RulesParser()
    left = parser.parse("take the left road at the red barn")
    assert [(leg.until, leg.turn) for leg in left.legs] == [("red barn", None), (None, "left")]
    again = parser.parse("take another right at the fork")
    assert [(leg.until, leg.turn) for leg in again.legs] == [("fork", None), (None, "right")]
    route = parser.parse("Go by the fountain, the statue, the kiosk and the clock tower.")
    assert [leg.until for leg in route.legs] == ["fountain", "statue", "kiosk", "clock tower"]
    assert all(leg.terrain == [] for leg in route.legs)
