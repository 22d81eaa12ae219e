"""Queries, class maps, and the lookup table from dataset class ids to query indices.

``--queries "road,other"`` asks the segmenter for "road" and "other" and scores the first,
the target. ``QUERY=CLASS`` asks with the free text ``QUERY`` and scores it against
``CLASS`` (``blacktop=asphalt``). A query class is resolved, in this order, through the class
map (YAML: ``road: [asphalt, concrete, gravel, dirt]``, plus an optional ``ignore:`` list),
the data set's own groups (the simulator's ``road``), and the data set's class names. The
query ``other`` takes every class no other query names; without it, such pixels are left out
of the scores, as are the classes the map ignores. Names compare in lower case with '_' and
'-' read as spaces.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from adverbnav.errors import ConfigError, DatasetError
from adverbnav.eval.datasets import Dataset, normalise_name
from adverbnav.eval.metrics import IGNORE

__all__ = [
    "OTHER",
    "ClassMap",
    "LabelMapping",
    "Query",
    "build_mapping",
    "default_class_map",
    "load_class_map",
    "parse_queries",
]

OTHER = "other"
"""The query class that stands for every pixel no other query names."""

_MAX_QUERIES = 254


@dataclass(frozen=True)
class Query:
    """One query: the text the segmenter is given and the class it is scored against."""

    text: str
    """Free text handed to the segmenter."""
    cls: str
    """Class, group or ``other`` that the truth is taken from."""

    @property
    def is_other(self) -> bool:
        """True for the catch-all query."""
        return normalise_name(self.cls) == OTHER


def parse_queries(spec: str) -> tuple[Query, ...]:
    """Parse ``"road,other"`` or ``"blacktop=asphalt road,other"``; the first is the target."""
    queries: list[Query] = []
    for part in spec.split(","):
        text, sep, cls = part.partition("=")
        text, cls = text.strip(), (cls.strip() if sep else text.strip())
        if not text or not cls:
            raise ConfigError(
                f"The query '{part.strip()}' in --queries '{spec}' is empty on one side; write "
                "QUERY=CLASS or CLASS, separated by commas."
            )
        queries.append(Query(text=text, cls=cls))
    if len(queries) < 2:
        raise ConfigError(
            f"--queries '{spec}' names one query; give the target and at least one more "
            "(e.g. 'road,other')."
        )
    if len(queries) > _MAX_QUERIES:
        raise ConfigError(f"--queries names {len(queries)} queries; at most {_MAX_QUERIES} fit.")
    texts = [normalise_name(q.text) for q in queries]
    for text in texts:
        if texts.count(text) > 1:
            raise ConfigError(f"The query '{text}' appears twice in --queries '{spec}'.")
    if sum(q.is_other for q in queries) > 1:
        raise ConfigError(f"--queries '{spec}' scores 'other' twice; keep one.")
    return tuple(queries)


@dataclass(frozen=True)
class ClassMap:
    """Query class -> dataset class names, and the classes whose pixels are not scored."""

    groups: dict[str, tuple[str, ...]] = field(default_factory=dict)
    """Normalised query class -> dataset class names."""
    ignore: tuple[str, ...] = ()
    """Dataset class names left out of every score (void, unlabelled)."""
    source: str = "none"
    """Where it came from: a file path, or 'default for KIND'."""
    lenient: bool = False
    """Skip names the data set does not have (shipped defaults) instead of failing."""


def _parse_class_map(data: object, source: str, lenient: bool) -> ClassMap:
    if data is None:
        return ClassMap(source=source, lenient=lenient)
    if not isinstance(data, dict):
        raise ConfigError(
            f"The class map {source} must be a mapping like 'road: [asphalt, gravel]'."
        )
    groups: dict[str, tuple[str, ...]] = {}
    ignore: tuple[str, ...] = ()
    for key, value in data.items():
        names = [value] if isinstance(value, str) else value
        if not isinstance(names, list) or not all(isinstance(n, str | int) for n in names):
            raise ConfigError(
                f"The entry '{key}' of the class map {source} must list class names, "
                f"e.g. '{key}: [asphalt, gravel]'."
            )
        if str(key) == "ignore":
            ignore = tuple(str(n) for n in names)
        else:
            groups[normalise_name(str(key))] = tuple(str(n) for n in names)
    return ClassMap(groups=groups, ignore=ignore, source=source, lenient=lenient)


def load_class_map(path: str | Path) -> ClassMap:
    """Read a YAML class map (``road: [asphalt, concrete]``, optional ``ignore: [void]``)."""
    import yaml

    file = Path(path).expanduser()
    if not file.is_file():
        raise ConfigError(f"The class map {file} does not exist; check the --class-map path.")
    try:
        data = yaml.safe_load(file.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        from adverbnav.inputs import parse_reason

        raise ConfigError(
            f"The class map {file} is not valid YAML ({parse_reason(exc)}); fix its syntax."
        ) from None
    return _parse_class_map(data, str(file), lenient=False)


def default_class_map(kind: str) -> ClassMap:
    """The class map shipped for a reader (rugd, rellis, goose); empty for the others."""
    import yaml

    resource = resources.files("adverbnav.eval").joinpath("classmaps", f"{kind}.yaml")
    if not resource.is_file():
        return ClassMap(source=f"the groups of the {kind} data set", lenient=True)
    data = yaml.safe_load(resource.read_text(encoding="utf-8"))
    return _parse_class_map(data, f"default for {kind}", lenient=True)


@dataclass(frozen=True)
class LabelMapping:
    """How one data set's class ids become query indices for scoring."""

    queries: tuple[Query, ...]
    """The queries, target first."""
    lut: np.ndarray = field(repr=False)
    """uint8 [max id + 1]: class id -> query index, or ``IGNORE``."""
    known: np.ndarray = field(repr=False)
    """bool [max id + 1]: whether the data set lists the class id."""
    members: dict[str, tuple[str, ...]]
    """Query text -> the dataset class names it is scored against (not for ``other``)."""
    class_names: dict[int, str]
    """The data set's class table."""
    groups: dict[str, list[str]]
    """Every group a truth-aware segmenter may need: query texts, map and data set groups."""

    def truth(self, labels: np.ndarray, where: str) -> np.ndarray:
        """Query indices (uint8, ``IGNORE`` for unscored pixels) of a class-id label map."""
        present = np.bincount(labels.ravel(), minlength=self.known.size) > 0
        present[: self.known.size] &= ~self.known
        if present.any():
            bad = np.flatnonzero(present)
            raise DatasetError(
                f"The mask {where} holds the class id {bad[0]}, which the class table of the "
                "dataset does not list; add it to the class file or fix the mask."
            )
        return self.lut[labels]


def _lookup(names: dict[str, list[int]], name: str) -> list[int]:
    return names.get(normalise_name(name), [])


def build_mapping(
    queries: tuple[Query, ...], dataset: Dataset, class_map: ClassMap
) -> LabelMapping:
    """Resolve each query's class to dataset class ids and build the lookup table."""
    by_name: dict[str, list[int]] = {}
    for class_id, name in dataset.classes.items():
        by_name.setdefault(normalise_name(name), []).append(class_id)
    own_groups = {normalise_name(k): v for k, v in dataset.groups.items()}

    def resolve_names(names: tuple[str, ...], what: str, lenient: bool) -> list[str]:
        found = []
        for name in names:
            if _lookup(by_name, name):
                found.append(name)
            elif not lenient:
                raise DatasetError(
                    f"The class '{name}' of {what} is not a class of '{dataset.spec}'; "
                    f"its classes are: {', '.join(sorted(dataset.classes.values()))}."
                )
        return found

    members: dict[str, tuple[str, ...]] = {}
    claimed: dict[int, str] = {}
    for query in queries:
        if query.is_other:
            continue
        key = normalise_name(query.cls)
        if key in class_map.groups:
            names = resolve_names(
                class_map.groups[key],
                f"'{key}' in the class map {class_map.source}",
                class_map.lenient,
            )
        elif key in own_groups:
            names = resolve_names(own_groups[key], f"the dataset group '{key}'", True)
        elif _lookup(by_name, query.cls):
            names = [query.cls]
        else:
            raise DatasetError(
                f"The query class '{query.cls}' is neither a class of '{dataset.spec}' nor a "
                f"group of the class map ({class_map.source}); use one of its classes "
                f"({', '.join(sorted(dataset.classes.values()))}) or add it to --class-map."
            )
        if not names:
            raise DatasetError(
                f"The query class '{query.cls}' matches no class of '{dataset.spec}'; "
                "fix its entry in --class-map."
            )
        members[query.text] = tuple(dataset.classes[i] for n in names for i in _lookup(by_name, n))
        for name in names:
            for class_id in _lookup(by_name, name):
                if class_id in claimed and claimed[class_id] != query.text:
                    raise ConfigError(
                        f"The class '{dataset.classes[class_id]}' belongs to both queries "
                        f"'{claimed[class_id]}' and '{query.text}'; each class may be scored "
                        "for one query only."
                    )
                claimed[class_id] = query.text
    ignored: set[int] = set()
    for name in resolve_names(class_map.ignore, f"'ignore' in {class_map.source}",
                              class_map.lenient):  # fmt: skip
        for class_id in _lookup(by_name, name):
            if class_id in claimed:
                raise ConfigError(
                    f"The class '{name}' is both ignored by the class map and scored for the "
                    f"query '{claimed[class_id]}'; drop one of the two."
                )
            ignored.add(class_id)
    size = max(dataset.classes) + 1
    lut = np.full(size, IGNORE, dtype=np.uint8)
    known = np.zeros(size, dtype=bool)
    index_of = {q.text: i for i, q in enumerate(queries)}
    other = next((i for i, q in enumerate(queries) if q.is_other), None)
    for class_id in dataset.classes:
        known[class_id] = True
        if class_id in claimed:
            lut[class_id] = index_of[claimed[class_id]]
        elif class_id not in ignored and other is not None:
            lut[class_id] = other
    groups: dict[str, list[str]] = {k: list(v) for k, v in dataset.groups.items()}
    groups.update({k: list(v) for k, v in class_map.groups.items()})
    groups.update({k: list(v) for k, v in members.items()})
    return LabelMapping(queries, lut, known, members, dict(dataset.classes), groups)
