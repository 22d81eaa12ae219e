"""The bottom prior: a baseline that only knows where the target usually lies."""

from __future__ import annotations

import numpy as np
import pytest

from adverbnav.errors import ConfigError
from adverbnav.perception.segmenter import Segmenter, available, create


def test_registered_and_named() -> None:
    assert "prior" in available()
    segmenter = create("prior:bottom=0.4")
    assert isinstance(segmenter, Segmenter)
    assert segmenter.name == "prior:bottom=0.4"


def test_lower_share_is_the_target_and_the_rest_other() -> None:
    image = np.zeros((10, 6, 3), dtype=np.uint8)
    labels = create("prior:bottom=0.4").segment(image, ["grass", "road", "other"]).argmax(axis=0)
    assert (labels[6:] == 0).all()
    assert (labels[:6] == 2).all()


def test_without_other_the_last_query_takes_the_rest() -> None:
    image = np.zeros((4, 3, 3), dtype=np.uint8)
    scores = create("prior:bottom=0.5").segment(image, ["road", "sky"])
    np.testing.assert_array_equal(scores.sum(axis=0), 1.0)
    np.testing.assert_array_equal(scores.argmax(axis=0)[:, 0], [1, 1, 0, 0])


@pytest.mark.parametrize("spec", ["prior", "prior:bottom=", "prior:top=0.4", "prior:bottom=1.5"])
def test_bad_options_are_refused(spec: str) -> None:
    with pytest.raises(ConfigError, match="prior"):
        create(spec)


def test_one_query_is_refused() -> None:
    with pytest.raises(ConfigError, match="two queries"):
        create("prior:bottom=0.4").segment(np.zeros((4, 4, 3), np.uint8), ["road"])
