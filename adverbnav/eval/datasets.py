"""Dataset readers: images with per-pixel class labels, from files or the simulator.

A data set is named by a spec:

    sim:N          N frames rendered on the fly by ``adverbnav.sim.dataset`` (seeded)
    sim:N,textures=FAMILY
                   the same with another ground texture family (``adverbnav.sim.textures``:
                   ``heldout``, never used in training, or ``dir:PATH``); ``+`` joins several
    sim:N,views=varied
                   the same with ``train-seg --views varied``'s cameras and poses (a third off
                   road, tilted horizons at any height, 0.15-1.7 m cameras): where a pixel lies
                   says little of its class, so a positional shortcut shows; options combine,
                   ``sim:N,textures=FAMILY,views=varied``
    mujoco:N       N frames rendered on the fly in the MuJoCo world (``adverbnav.sim.mujoco.dataset``)
    folder:DIR     images/<stem>.png|.jpg, masks/<stem>.png (class ids), classes.json or
                   classes.txt; the simulator's export has this layout
    rugd:DIR       RUGD: RUGD_frames-with-annotations/<seq>/*.png, colour-coded
                   RUGD_annotations/<seq>/*.png, RUGD_annotation-colormap.txt (id name R G B)
    rellis:DIR     RELLIS-3D: <seq>/pylon_camera_node/*.jpg with class-id PNGs in
                   <seq>/pylon_camera_node_label_id/
    goose:DIR      GOOSE 2D: labels/<split>/<seq>/*_labelids.png beside images/<split>/<seq>/,
                   goose_label_mapping.csv (class_name,label_key,...)

Reading a spec lists the files and pairs each image with its mask (an image without a mask
is an error naming it); pixels are read only when a ``Sample`` is loaded, so workers on other
processes or machines can load their own share. Loading checks sizes and label values.
"""

from __future__ import annotations

from pathlib import Path

from adverbnav.errors import ConfigError, DatasetError
from adverbnav.eval.folders import (
    class_table,
    open_folder,
    open_goose,
    open_rellis,
    open_rugd,
    read_classes_file,
)
from adverbnav.eval.images import read_image, read_label_png
from adverbnav.eval.samples import Dataset, Sample

__all__ = [
    "DATASET_KINDS",
    "Dataset",
    "Sample",
    "normalise_name",
    "open_dataset",
    "read_classes_file",
    "read_image",
    "read_label_png",
]

DATASET_KINDS = ("sim", "mujoco", "folder", "rugd", "rellis", "goose")
"""The dataset spec prefixes ``open_dataset`` understands."""


def normalise_name(name: str) -> str:
    """Lower case, '_' and '-' as spaces, single spaces: how class and query names compare."""
    return " ".join(name.lower().replace("_", " ").replace("-", " ").split())


def open_dataset(spec: str, seed: int = 0, size: tuple[int, int] = (320, 240)) -> Dataset:
    """Open a data set from its spec (see the module doc); ``seed`` and ``size`` (width,
    height in pixels) apply to ``sim:N`` only."""
    kind, sep, argument = spec.partition(":")
    kind = kind.strip().lower()
    if not sep or kind not in DATASET_KINDS or not argument.strip():
        raise DatasetError(
            f"Unknown dataset '{spec}'; use one of sim:N, mujoco:N, folder:DIR, rugd:DIR, rellis:DIR, "
            "goose:DIR."
        )
    argument = argument.strip()
    if kind in ("sim", "mujoco"):
        return _open_sim(spec, argument, seed, size, kind)
    root = Path(argument).expanduser()
    if not root.is_dir():
        raise DatasetError(f"The dataset folder {root} does not exist; check the path in '{spec}'.")
    opener = {"folder": open_folder, "rugd": open_rugd, "rellis": open_rellis,
              "goose": open_goose}[kind]  # fmt: skip
    dataset = opener(spec, root)
    if dataset.size == 0:
        raise DatasetError(f"The dataset '{spec}' holds no labelled image; check the layout.")
    return dataset


def _open_sim(
    spec: str, argument: str, seed: int, size: tuple[int, int], kind: str = "sim"
) -> Dataset:
    count, _, options = argument.partition(",")
    try:
        n = int(count)
    except ValueError:
        n = -1
    if n <= 0:
        raise DatasetError(f"'{spec}' needs a positive number of frames, e.g. {kind}:200.")
    if options and kind == "mujoco":
        raise DatasetError(
            f"'{spec}' takes no options; textures=FAMILY and views=varied are for sim:N."
        )
    try:
        from adverbnav.sim import dataset as simdata
    except ModuleNotFoundError as exc:
        raise DatasetError(
            "The simulator's dataset module (adverbnav.sim.dataset) is not available in this "
            "install; use a folder: dataset instead."
        ) from exc
    textures, views = _sim_options(spec, options)
    classes = class_table(simdata.CLASSES, spec)
    groups = {str(k): tuple(str(v) for v in vals) for k, vals in dict(simdata.GROUPS).items()}
    world = "mujoco" if kind == "mujoco" else "raster"
    return Dataset(
        spec, kind, classes, groups, n,
        _sim=(n, seed, (int(size[0]), int(size[1])), textures, views), _world=world,
    )  # fmt: skip


def _sim_options(spec: str, options: str) -> tuple[tuple[str, ...], str]:
    """The texture families and camera views a ``sim:N,KEY=VALUE,...`` spec asks for."""
    from adverbnav.sim.dataset import VIEWS
    from adverbnav.sim.textures import check_family

    textures: tuple[str, ...] = ("train",)
    views = "default"
    for option in filter(None, (o.strip() for o in options.split(","))):
        key, sep, value = (part.strip() for part in option.partition("="))
        if key == "textures" and sep and value:
            try:
                textures = tuple(check_family(f.strip()) for f in value.split("+"))
            except ConfigError as exc:
                raise DatasetError(f"In '{spec}': {exc}") from exc
        elif key == "views" and value in VIEWS:
            views = value
        else:
            raise DatasetError(
                f"Unknown option '{option}' in '{spec}'; use textures=FAMILY or "
                f"views={'|'.join(VIEWS)}, e.g. sim:200,textures=heldout,views=varied."
            )
    return textures, views
