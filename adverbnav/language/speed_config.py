"""Speed tiers of one robot (m/s) and the TOML file that overrides them.

Five tiers, slowest first, and a cruise speed used when nothing about speed is said
(defaults for a 1/10 RC car, the figures of DESIGN.md):

    very_slow 0.75 | slow 1.5 | moderate 2.0 | fast 3.0 | very_fast 4.0 | cruise 3.0
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from adverbnav.errors import ConfigError
from adverbnav.inputs import check_input_file

__all__ = ["DEFAULT_MAX_SPEED", "TIER_ORDER", "SpeedConfig", "load_speed_config"]

TIER_ORDER = ("very_slow", "slow", "moderate", "fast", "very_fast")
_DEFAULT_TIERS = {"very_slow": 0.75, "slow": 1.5, "moderate": 2.0, "fast": 3.0, "very_fast": 4.0}
DEFAULT_MAX_SPEED = 4.0


@dataclass(frozen=True)
class SpeedConfig:
    """Speed tiers of one robot; every value in m/s."""

    cruise: float = 3.0
    """Speed when the instruction says nothing about speed (m/s)."""
    tiers: MappingProxyType = field(default_factory=lambda: MappingProxyType(dict(_DEFAULT_TIERS)))
    """Tier name -> speed (m/s), for the names in TIER_ORDER."""
    words: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    """Extra adverb phrases -> tier name, added to the built-in lexicon."""
    max_speed: float = DEFAULT_MAX_SPEED
    """The robot's top speed (m/s): a said speed above it is an error, not a plan."""

    def tier(self, name: str) -> float:
        return float(self.tiers[name])


_MAX_CONFIG_BYTES = 1 << 20


def _table(data: dict, key: str, source: Path) -> dict:
    """The sub-table ``key`` of a config (empty when absent); anything else is one sentence."""
    value = data.get(key)
    if value is None:
        return {}
    if not isinstance(value, dict):
        example = "slow = 1.2" if key == "tiers" else '"crawl" = "very_slow"'
        raise ConfigError(
            f"'{key}' in {source} must be a table like [{key}] {example}, not {value!r}."
        )
    return value


def _check_speed(value: Any, key: str, source: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"'{key}' in {source} must be a number of m/s, not {value!r}.")
    if not 0 < value <= 50:
        raise ConfigError(f"'{key}' in {source} must be between 0 and 50 m/s, not {value}.")
    return float(value)


def load_speed_config(path: str | Path | None = None) -> SpeedConfig:
    """Read tiers from a TOML or YAML file (keys: cruise, tiers, words); None gives the defaults.

    A file may hold the settings at its top level or under a ``[speed]`` table.
    """
    if path is None:
        return SpeedConfig()
    source = Path(path)
    check_input_file(
        source, "The config file", _MAX_CONFIG_BYTES, ConfigError,
        missing="give the path of a TOML or YAML file", too_large="give a file of speed settings",
    )  # fmt: skip
    text = source.read_text(encoding="utf-8", errors="replace")
    try:
        if source.suffix.lower() == ".toml":
            data = tomllib.loads(text)
        else:
            import yaml

            data = yaml.safe_load(text) or {}
    except Exception as exc:  # both parsers raise their own error families
        from adverbnav.inputs import parse_reason

        reason = parse_reason(exc)
        raise ConfigError(
            f"The config file '{source}' cannot be parsed ({reason}); fix its syntax."
        ) from None
    if not isinstance(data, dict):
        raise ConfigError(f"The config file '{source}' must hold a table of settings.")
    data = data.get("speed", data)
    if not isinstance(data, dict):
        raise ConfigError(
            f"'speed' in {source} must be a table of cruise, tiers, words and max_speed, "
            f"not {data!r}."
        )
    unknown = set(data) - {"cruise", "tiers", "words", "max_speed"}
    if unknown:
        raise ConfigError(
            f"Unknown key '{sorted(unknown, key=str)[0]}' in {source}; the speed settings are "
            "cruise, tiers, words and max_speed."
        )
    tiers = dict(_DEFAULT_TIERS)
    for key, value in _table(data, "tiers", source).items():
        if key not in TIER_ORDER:
            raise ConfigError(
                f"Unknown tier '{key}' in {source}; tiers are {', '.join(TIER_ORDER)}."
            )
        tiers[key] = _check_speed(value, f"tiers.{key}", str(source))
    ordered = [tiers[name] for name in TIER_ORDER]
    if ordered != sorted(ordered) or len(set(ordered)) != len(ordered):
        raise ConfigError(f"The tiers in {source} must increase from very_slow to very_fast.")
    words = {}
    for phrase, tier in _table(data, "words", source).items():
        if not isinstance(tier, str) or tier not in TIER_ORDER:
            raise ConfigError(
                f"Word '{phrase}' in {source} maps to unknown tier {tier!r}; "
                f"use one of {', '.join(TIER_ORDER)}."
            )
        key = " ".join(str(phrase).lower().split())
        if not key or len(key) > 100:
            raise ConfigError(
                f"Word {phrase!r} in {source} must be a phrase of 1 to 100 characters."
            )
        words[key] = tier
    cruise = _check_speed(data.get("cruise", 3.0), "cruise", str(source))
    top = max(DEFAULT_MAX_SPEED, *tiers.values(), cruise)
    max_speed = _check_speed(data.get("max_speed", top), "max_speed", str(source))
    if max(*tiers.values(), cruise) > max_speed:
        raise ConfigError(
            f"The tiers and cruise in {source} must not exceed max_speed ({max_speed:g} m/s)."
        )
    return SpeedConfig(
        cruise=cruise,
        tiers=MappingProxyType(tiers),
        words=MappingProxyType(words),
        max_speed=max_speed,
    )
