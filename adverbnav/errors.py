"""One error hierarchy for everything a user can cause or a backend can report.

    AdverbnavError                 base: its message is one sentence naming the input and the fix
     +-- InstructionError          text that holds nothing a robot can act on
     +-- PlanError                 a Plan (JSON or object) that breaks the contract
     +-- ConfigError               a configuration file or value that cannot be used
     +-- AudioError                audio that cannot be read or holds no speech
     +-- LLMError                  an LLM backend that cannot be reached or answers nonsense
     +-- ScenarioError             a scenario file or name that cannot be loaded
     +-- DatasetError              a dataset folder or file that cannot be read
     +-- ModelError                model weights that are missing or do not fit
     +-- SolverFailed              every optimisation solver failed (carries the status)
     +-- DependencyNotInstalled    an optional dependency is missing (names the extra)

The CLI prints the message of any of these as one line and exits with status 2.
"""

from __future__ import annotations

__all__ = [
    "AdverbnavError",
    "AudioError",
    "ConfigError",
    "DatasetError",
    "DependencyNotInstalled",
    "InstructionError",
    "LLMError",
    "ModelError",
    "PlanError",
    "ScenarioError",
    "SolverFailed",
    "reraise_interrupt",
]


class AdverbnavError(Exception):
    """Base of every error adverbnav raises on purpose."""


class InstructionError(AdverbnavError):
    """The instruction text holds no terrain, speed or landmark, or is empty."""


class PlanError(AdverbnavError):
    """A plan breaks the Plan contract; the message names the field."""


class ConfigError(AdverbnavError):
    """A configuration file or value cannot be used."""


class AudioError(AdverbnavError):
    """An audio input is missing, unreadable, too short, or holds no speech."""


class LLMError(AdverbnavError):
    """An LLM backend failed or answered something that is not a plan."""


class ScenarioError(AdverbnavError):
    """A scenario name or file cannot be loaded."""


class DatasetError(AdverbnavError):
    """A dataset folder or one of its files cannot be read."""


class ModelError(AdverbnavError):
    """Model weights are missing, incomplete or do not fit the model."""


class SolverFailed(AdverbnavError):
    """Every solver failed; ``status`` holds the last solver's return status."""

    def __init__(self, message: str, status: str = "unknown") -> None:
        super().__init__(message)
        self.status = status


class DependencyNotInstalled(AdverbnavError):
    """An optional dependency is missing; ``extra`` names the pip extra that brings it."""

    def __init__(self, package: str, extra: str) -> None:
        super().__init__(
            f"The optional dependency '{package}' is not installed; "
            f"install it with: pip install 'adverbnav[{extra}]'."
        )
        self.package = package
        self.extra = extra


def reraise_interrupt(error: BaseException) -> None:
    """Raise KeyboardInterrupt when ``error`` is one in disguise: a Ctrl-C that lands inside
    a C extension (CasADi, OpenCV, ONNX Runtime) can come out as a SystemError whose context
    is the KeyboardInterrupt; a catch-all must not turn it into a safe stop."""
    seen = error
    while seen is not None:
        if isinstance(seen, KeyboardInterrupt):
            raise KeyboardInterrupt from None
        seen = seen.__context__ or seen.__cause__
