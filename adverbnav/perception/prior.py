"""The ``prior`` segmenter: a positional baseline that never looks at the pixels.

``prior:bottom=0.4`` calls the lower 40 % of the frame the first query (the target) and every
other pixel ``other`` (or the last query when none is called ``other``). A segmenter that
only learned where the road usually lies in our renderer's frames scores about as well as
this; one that recognises surfaces must beat it, so ``eval-seg`` reports it beside every
model (with ``oracle:all-but=sky``).
"""

from __future__ import annotations

import numpy as np

from adverbnav.errors import ConfigError
from adverbnav.perception.segmenter import register

__all__ = ["BottomPrior"]


class BottomPrior:
    """Scores the lower ``fraction`` of the frame as the first query."""

    def __init__(self, fraction: float) -> None:
        if not 0.0 < fraction <= 1.0:
            raise ConfigError(
                f"The prior's bottom share must lie in (0, 1], got {fraction}; "
                "write e.g. 'prior:bottom=0.4'."
            )
        self.fraction = float(fraction)
        self.name = f"prior:bottom={fraction:g}"

    def segment(self, image: np.ndarray, queries: list[str]) -> np.ndarray:
        """One-hot float32 scores [Q, H, W]: target below the line, ``other`` above."""
        if len(queries) < 2:
            raise ConfigError("The bottom prior needs at least two queries, e.g. road,other.")
        height, width = image.shape[:2]
        rest = next(
            (i for i, q in enumerate(queries) if " ".join(q.lower().split()) == "other"),
            len(queries) - 1,
        )
        first = height - int(round(self.fraction * height))
        scores = np.zeros((len(queries), height, width), dtype=np.float32)
        scores[0, first:] = 1.0
        scores[rest, :first] = 1.0
        return scores

    def close(self) -> None:
        """Nothing to release."""


def _factory(argument: str | None) -> BottomPrior:
    key, sep, value = (argument or "").partition("=")
    try:
        fraction = float(value)
    except ValueError:
        fraction = float("nan")
    if key.strip() != "bottom" or not sep or not np.isfinite(fraction):
        raise ConfigError(
            f"Unknown prior '{argument}'; write 'prior:bottom=0.4' (the lower 40 % of the "
            "frame is the target)."
        )
    return BottomPrior(fraction)


register("prior", _factory)
