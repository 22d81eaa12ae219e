"""Label sets for training: which phrases name an image's classes, and the per-pixel targets.

Each image gets its own label set: a random subset of the classes it shows (the members of a
group sometimes merged into the group, e.g. ``road``), the rest of its pixels named by an
``other`` query, sometimes (``negatives``) every class of a set that it does not show. Every
class is named by a random synonym from :data:`adverbnav.perception.synonyms.TRAIN_NAMES`;
held-out synonyms are never used.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from adverbnav.perception import synonyms

__all__ = ["LabelSetSampler"]


class LabelSetSampler:
    """Draws each image's label set and the per-pixel targets over it.

    Returns, per image, the names of its queries and a target map of indices into them
    (-1 where a pixel is not scored). The vocabulary of every name it can draw is ``names``.
    """

    MIN_FRACTION = 0.002
    """A class counts as shown when it covers at least this fraction of the image."""

    def __init__(
        self,
        class_names: dict[int, str],
        groups: dict[str, list[str]],
        seed: int,
        negatives: Sequence[tuple[Sequence[str], float]] = (),
    ) -> None:
        self.class_names = dict(class_names)
        self.negatives = [
            ([n for n in names if n in self.class_names.values()], share)
            for names, share in negatives
        ]
        """(classes, share): in ``share`` of label sets every one of these classes that the
        image does not show is named too."""
        self.groups = {
            g: [m for m in members if m in self.class_names.values()]
            for g, members in groups.items()
        }
        self.groups = {g: m for g, m in self.groups.items() if m}
        self.rng = np.random.default_rng(seed)
        self._id_of = {name: i for i, name in self.class_names.items()}
        self._group_of = {m: g for g, members in self.groups.items() for m in members}
        self._lookup = np.zeros(256, dtype=np.int64)

    @property
    def names(self) -> list[str]:
        """Every phrase the sampler can put in a label set (sorted)."""
        out: set[str] = set(synonyms.OTHER_NAMES)
        for name in list(self.class_names.values()) + list(self.groups):
            out.update(synonyms.training_names(name))
        return sorted(out)

    def _name(self, concept: str, used: set[str]) -> str:
        options = [n for n in synonyms.training_names(concept) if n not in used]
        name = options[int(self.rng.integers(len(options)))] if options else concept
        used.add(name)
        return name

    def sample(self, labels: np.ndarray) -> tuple[list[str], np.ndarray]:
        """Label set and target map (int64, same shape as ``labels``) for one image."""
        rng = self.rng
        counts = np.bincount(labels.ravel(), minlength=256)
        shown = [
            i
            for i in np.flatnonzero(counts >= self.MIN_FRACTION * labels.size)
            if int(i) in self.class_names
        ]
        shown_names = [self.class_names[int(i)] for i in shown]
        # concepts: a class, or a group standing for its shown members
        concepts: dict[str, list[int]] = {}
        merged = {g for g in self.groups if rng.random() < 0.4}
        for i, name in zip(shown, shown_names, strict=True):
            group = self._group_of.get(name)
            key = group if group in merged else name
            concepts.setdefault(key, []).append(int(i))
        keys = sorted(concepts)
        if "road" in concepts and rng.random() < 0.3:
            named = ["road"]  # the reference's query pair: road vs other
        else:
            keep = 0.8 if rng.random() < 0.5 else 0.5
            named = [k for k in keys if rng.random() < keep]
            if not named and keys:
                named = [keys[int(rng.integers(len(keys)))]]
        rest = [k for k in keys if k not in named]
        used: set[str] = set()
        queries: list[str] = []
        lookup = self._lookup
        lookup[:] = -1
        for k in named:
            for class_id in concepts[k]:
                lookup[class_id] = len(queries)
            queries.append(self._name(k, used))
        if rest or rng.random() < 0.5:
            for k in rest:
                for class_id in concepts[k]:
                    lookup[class_id] = len(queries)
            queries.append(self._name("other", used))
        # distractors: classes not shown whose meaning does not overlap a shown class
        blocked = set(shown_names) | set(concepts) | {self._group_of.get(n) for n in shown_names}
        absent = sorted(
            {c for c in self.class_names.values() if c not in blocked}
            | {g for g in self.groups if g not in blocked}
        )
        absent = [a for a in absent if not any(m in blocked for m in self.groups.get(a, []))]
        distractors: list[str] = []
        chosen = False
        for names, share in self.negatives:
            if share > 0.0 and rng.random() < share:
                chosen = True
                distractors += [a for a in absent if a in names]
        if not chosen:
            n_distract = int(rng.integers(0, 3)) if absent else 0
            distractors = [str(k) for k in rng.permutation(absent)[:n_distract]]
        for k in distractors:
            queries.append(self._name(k, used))
        target = lookup[labels]
        return queries, target
