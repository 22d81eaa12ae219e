"""The public surface of adverbnav.eval: sorted, each name loaded from the module it names."""

from __future__ import annotations

import importlib

import pytest

import adverbnav.eval as evaluation


def test_every_exported_name_comes_from_its_home_module() -> None:
    assert evaluation.__all__ == sorted(evaluation.__all__)
    assert set(evaluation._HOMES) == set(evaluation.__all__)
    for name in evaluation.__all__:
        home = importlib.import_module(f"adverbnav.eval.{evaluation._HOMES[name]}")
        assert getattr(evaluation, name) is getattr(home, name)
        assert name in home.__all__, f"{name} is not public in {home.__name__}"


def test_an_unknown_name_is_an_attribute_error() -> None:
    with pytest.raises(AttributeError, match="no_such_name"):
        evaluation.no_such_name  # noqa: B018
