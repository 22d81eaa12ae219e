"""Class names of real data sets read as the phrases people say.

A data set's ontology (RUGD's ``asphalt``, RELLIS-3D's ``puddle``, GOOSE's ``low_grass``)
becomes our vocabulary so the model stays language-driven: a class that means one of our
concepts takes that concept's name and training synonyms (``asphalt`` -> ``asphalt road``:
"tarmac", "paved road" ...); any other class keeps its own name plus the everyday phrasings
in :data:`EXTRA_NAMES`; unlabelled classes (``void``, ``undefined``) and the class map's
``ignore`` list are left out, so their pixels are not scored.
"""

from __future__ import annotations

from collections.abc import Iterable

from adverbnav.perception import synonyms

__all__ = ["ALIASES", "EXTRA_NAMES", "natural_classes", "natural_names"]

ALIASES: dict[str, str] = {
    "asphalt": "asphalt road",
    "paved": "asphalt road",
    "concrete": "concrete road",
    "cobble": "concrete road",
    "gravel": "gravel road",
    "dirt": "dirt road",
    "soil": "dirt road",
    "sand": "sandy road",
    "low grass": "grass",
    "high grass": "tall grass",
    "puddle": "water",
    "log": "fallen tree",
    "car": "vehicle",
}
"""A data set's class name (normalised) -> our concept of the same meaning."""

EXTRA_NAMES: dict[str, tuple[str, ...]] = {
    "mulch": ("mulch", "wood chips", "bark mulch"),
    "rock bed": ("rock bed", "rocky ground", "stones"),
    "person": ("person", "pedestrian", "people"),
    "building": ("building", "house", "wall"),
    "fence": ("fence", "railing"),
    "pole": ("pole", "post"),
    "sign": ("sign", "signpost"),
    "bicycle": ("bicycle", "bike"),
    "bridge": ("bridge", "footbridge"),
    "picnic table": ("picnic table", "bench"),
    "vegetation": ("vegetation", "plants", "greenery"),
    "trail": ("trail", "path", "footpath"),
}
"""Everyday phrasings of real data sets' classes our simulator has no synonyms for."""

UNLABELLED = frozenset({"void", "undefined", "unlabelled", "unlabeled", "unknown", "ignore"})
"""Class names that mean "not annotated"."""


def _norm(name: str) -> str:
    return " ".join(name.lower().replace("_", " ").replace("-", " ").split())


def concept_of(name: str) -> str:
    """Our concept for a data set's class name (the normalised name when none matches)."""
    key = _norm(name)
    return ALIASES.get(key, key)


def natural_names(concept: str) -> tuple[str, ...]:
    """The phrases training may call ``concept`` (at least the concept itself)."""
    if concept in synonyms.TRAIN_NAMES or concept == "other":
        return synonyms.training_names(concept)
    return EXTRA_NAMES.get(concept, (concept,))


def natural_classes(
    classes: dict[int, str], groups: dict[str, list[str]], ignore: Iterable[str] = ()
) -> tuple[dict[int, str], dict[str, list[str]]]:
    """The class table and groups in our vocabulary, unlabelled and ignored classes left out."""
    skip = UNLABELLED | {_norm(n) for n in ignore}
    table = {i: concept_of(n) for i, n in classes.items() if _norm(n) not in skip}
    named = {}
    for group, members in groups.items():
        mapped = sorted({concept_of(m) for m in members if _norm(m) not in skip})
        key = concept_of(group)
        if mapped and mapped != [key]:
            named[key] = mapped
    return table, named
