"""The public surface of adverbnav.control: sorted, complete, and each name from its home."""

from __future__ import annotations

import inspect

import adverbnav.control as control


def test_all_is_sorted_and_names_what_the_package_defines() -> None:
    assert control.__all__ == sorted(control.__all__)
    namespace: dict = {}
    exec("from adverbnav.control import *", namespace)
    assert set(namespace) - {"__builtins__"} == set(control.__all__)
    for name in control.__all__:
        value = getattr(control, name)
        assert inspect.isclass(value) and value.__module__.startswith("adverbnav.control."), name
        assert value.__name__ == name
