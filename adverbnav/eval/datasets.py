"""Dataset readers: images with per-pixel class labels, from files or the simulator.

A data set is named by a spec:

    sim:N          N frames rendered on the fly by ``adverbnav.sim.dataset`` (seeded)
    sim:N,textures=FAMILY
                   the same with another ground texture family (``adverbnav.sim.textures``:
                   ``heldout``, never used in training, or ``dir:PATH``); ``+`` joins several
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

import csv
import json
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from adverbnav.errors import DatasetError

__all__ = [
    "DATASET_KINDS",
    "Dataset",
    "Sample",
    "normalise_name",
    "open_dataset",
    "read_image",
    "read_label_png",
]

DATASET_KINDS = ("sim", "mujoco", "folder", "rugd", "rellis", "goose")
"""The dataset spec prefixes ``open_dataset`` understands."""

_IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg")
_GOOSE_CAMERA_SUFFIXES = ("_windshield_vis", "_front", "_camera_left", "_realsense", "")
_RELLIS_CLASSES = {
    0: "void", 1: "dirt", 3: "grass", 4: "tree", 5: "pole", 6: "water", 7: "sky",
    8: "vehicle", 9: "object", 10: "asphalt", 12: "building", 15: "log", 17: "person",
    18: "fence", 19: "bush", 23: "concrete", 27: "barrier", 31: "puddle", 33: "mud",
    34: "rubble",
}  # fmt: skip


def normalise_name(name: str) -> str:
    """Lower case, '_' and '-' as spaces, single spaces: how class and query names compare."""
    return " ".join(name.lower().replace("_", " ").replace("-", " ").split())


MAX_IMAGE_PIXELS = 64_000_000
"""Largest image or mask read (pixels): 64 Mpixel, several times any camera data set."""
_PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
_JPEG_MAGIC = b"\xff\xd8\xff"


def _check_file_kind(path: Path, what: str, png_only: bool) -> None:
    """Read the file's first bytes: a PNG (or a JPEG where allowed) of a sane size, or one sentence."""
    try:
        with open(path, "rb") as handle:
            head = handle.read(24)
    except OSError as exc:
        raise DatasetError(f"Cannot open the {what} {path} ({exc.strerror}).") from None
    if head.startswith(_PNG_MAGIC):
        width, height = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
        if width * height > MAX_IMAGE_PIXELS:
            raise DatasetError(
                f"The {what} {path} is {width}x{height} pixels; at most "
                f"{MAX_IMAGE_PIXELS:,} pixels are read."
            )
        return
    looks = "a JPEG" if head.startswith(_JPEG_MAGIC) else "neither a PNG nor a JPEG"
    if png_only or not head.startswith(_JPEG_MAGIC):
        kind = "a PNG" if png_only else "a PNG or JPEG"
        raise DatasetError(
            f"The {what} {path} is not {kind} (its content is {looks}); "
            f"give {kind} file{' (lossless class ids)' if png_only else ''}."
        )


def read_image(path: Path) -> np.ndarray:
    """An RGB uint8 image from a PNG or JPEG file."""
    import cv2

    _check_file_kind(path, "image", png_only=False)
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if image is None:
        raise DatasetError(f"Cannot read the image {path}; check that it is a PNG or JPEG file.")
    return cv2.cvtColor(image, cv2.COLOR_BGR2RGB)


def read_label_png(path: Path, what: str = "mask") -> np.ndarray:
    """A single-channel integer PNG (class ids or query indices) as uint8 or uint16 [H, W].

    A three-channel PNG whose channels are equal (a grey image saved as RGB) is accepted.
    """
    import cv2

    _check_file_kind(path, what, png_only=True)
    data = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if data is None:
        raise DatasetError(f"Cannot read the {what} {path}; check that it is a PNG file.")
    if data.ndim == 3:
        if data.shape[2] == 4:
            data = data[:, :, :3]
        if not (
            np.array_equal(data[:, :, 0], data[:, :, 1])
            and np.array_equal(data[:, :, 0], data[:, :, 2])
        ):
            raise DatasetError(
                f"The {what} {path} is a colour image; it must hold one integer per pixel "
                "(a single-channel PNG of ids)."
            )
        data = np.ascontiguousarray(data[:, :, 0])
    if data.dtype not in (np.uint8, np.uint16):
        raise DatasetError(f"The {what} {path} must be an 8- or 16-bit PNG, not {data.dtype}.")
    return data


def _read_rgb_png(path: Path) -> np.ndarray:
    import cv2

    _check_file_kind(path, "colour mask", png_only=True)
    data = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if data is None:
        raise DatasetError(f"Cannot read the colour mask {path}; check that it is a PNG file.")
    return cv2.cvtColor(data, cv2.COLOR_BGR2RGB)


@dataclass(frozen=True)
class Sample:
    """One image and its labels, either in memory (sim) or as files loaded on demand.

    ``key`` identifies the sample in results and names its prediction file (``file:``
    sources look for ``<key>.png`` and ``<stem>.png``).
    """

    key: str
    """Unique name: the path below the data set's image folder, without suffix."""
    image_path: Path | None = None
    """Image file (None for in-memory samples)."""
    mask_path: Path | None = None
    """Label file: class-id PNG, or colour PNG when ``colors`` is set."""
    colors: dict[int, int] | None = None
    """Packed colour 0xRRGGBB -> class id, for colour-coded masks (RUGD)."""
    image: np.ndarray | None = field(default=None, repr=False, compare=False)
    """RGB uint8 [H, W, 3] for in-memory samples."""
    labels: np.ndarray | None = field(default=None, repr=False, compare=False)
    """Class ids [H, W] for in-memory samples."""

    @property
    def stem(self) -> str:
        """The last part of the key (the file name without suffix)."""
        return self.key.rsplit("/", 1)[-1]

    def load(self) -> tuple[np.ndarray, np.ndarray]:
        """(RGB uint8 image [H, W, 3], class ids [H, W]); checks that the sizes agree."""
        if self.image is not None and self.labels is not None:
            return self.image, self.labels
        if self.image_path is None or self.mask_path is None:
            raise ValueError(f"sample {self.key} holds neither arrays nor file paths")
        image = read_image(self.image_path)
        if self.colors is not None:
            labels = _decode_colors(_read_rgb_png(self.mask_path), self.colors, self.mask_path)
        else:
            labels = read_label_png(self.mask_path)
        if labels.shape != image.shape[:2]:
            raise DatasetError(
                f"The mask {self.mask_path} is {labels.shape[1]}x{labels.shape[0]} but the image "
                f"{self.image_path} is {image.shape[1]}x{image.shape[0]}; they must be the same "
                "size."
            )
        return image, labels


def _decode_colors(rgb: np.ndarray, colors: dict[int, int], path: Path) -> np.ndarray:
    packed = (
        (rgb[:, :, 0].astype(np.uint32) << 16)
        | (rgb[:, :, 1].astype(np.uint32) << 8)
        | rgb[:, :, 2].astype(np.uint32)
    )
    keys = np.array(sorted(colors), dtype=np.uint32)
    values = np.array([colors[int(k)] for k in keys], dtype=np.uint16)
    where = np.searchsorted(keys, packed)
    where_clipped = np.minimum(where, len(keys) - 1)
    unknown = keys[where_clipped] != packed
    if unknown.any():
        rows, cols = np.nonzero(unknown)
        value = int(packed[rows[0], cols[0]])
        raise DatasetError(
            f"The colour mask {path} holds the colour ({value >> 16}, {(value >> 8) & 255}, "
            f"{value & 255}) at pixel (x={cols[0]}, y={rows[0]}), which the colormap does not "
            "list; add it to the colormap file or fix the mask."
        )
    labels = values[where_clipped]
    return labels.astype(np.uint8) if values.max(initial=0) < 256 else labels


@dataclass(frozen=True)
class Dataset:
    """A data set: its class table, its own groups, and its samples (listed or generated)."""

    spec: str
    """The spec it was opened from, as given."""
    kind: str
    """One of ``DATASET_KINDS``."""
    classes: dict[int, str]
    """Class id -> class name."""
    groups: dict[str, tuple[str, ...]]
    """Group name -> class names, as the data set itself defines them (may be empty)."""
    size: int
    """Number of samples."""
    _samples: tuple[Sample, ...] = field(default=(), repr=False)
    _sim: tuple[int, int, tuple[int, int], tuple[str, ...]] | None = field(default=None, repr=False)
    _world: str = field(default="raster", repr=False)
    """Which simulator renders ``sim`` frames: raster or mujoco."""

    def __len__(self) -> int:
        return self.size

    def __iter__(self) -> Iterator[Sample]:
        """Samples in a fixed order; sim frames are rendered as they are asked for."""
        if self._sim is None:
            yield from self._samples
            return
        n, seed, size, textures = self._sim
        if self._world == "mujoco":
            from adverbnav.sim.mujoco.dataset import generate_frames as mujoco_frames

            frames = mujoco_frames(n, seed=seed, size=size)
        else:
            from adverbnav.sim.dataset import DatasetConfig, generate_frames

            frames = generate_frames(
                n, seed=seed, size=size, config=DatasetConfig(textures=textures)
            )
        for index, frame in enumerate(frames):
            yield Sample(key=f"{index:06d}", image=frame.image, labels=frame.labels)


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
    opener = {"folder": _open_folder, "rugd": _open_rugd, "rellis": _open_rellis,
              "goose": _open_goose}[kind]  # fmt: skip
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
    textures: tuple[str, ...] = ("train",)
    if options:
        key, sep, value = options.partition("=")
        if key.strip() != "textures" or not sep or not value.strip():
            raise DatasetError(
                f"Unknown option '{options}' in '{spec}'; the only one is textures=FAMILY, "
                "e.g. sim:200,textures=heldout."
            )
        from adverbnav.errors import ConfigError
        from adverbnav.sim.textures import check_family

        try:
            textures = tuple(check_family(f.strip()) for f in value.split("+"))
        except ConfigError as exc:
            raise DatasetError(f"In '{spec}': {exc}") from exc
    if options and kind == "mujoco":
        raise DatasetError(f"'{spec}' takes no options; textures=FAMILY is for sim:N.")
    try:
        from adverbnav.sim import dataset as simdata
    except ModuleNotFoundError as exc:
        raise DatasetError(
            "The simulator's dataset module (adverbnav.sim.dataset) is not available in this "
            "install; use a folder: dataset instead."
        ) from exc
    classes = _class_table(simdata.CLASSES, spec)
    groups = {str(k): tuple(str(v) for v in vals) for k, vals in dict(simdata.GROUPS).items()}
    world = "mujoco" if kind == "mujoco" else "raster"
    return Dataset(
        spec, kind, classes, groups, n,
        _sim=(n, seed, (int(size[0]), int(size[1])), textures), _world=world,
    )  # fmt: skip


MAX_CLASS_ID = 65535
"""Largest class id: masks are 8- or 16-bit PNGs."""


def _class_id(value: object, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int | str):
        raise DatasetError(f"The class id {value!r} in {where} must be a whole number.")
    try:
        class_id = int(value)
    except ValueError:
        raise DatasetError(f"The class id {value!r} in {where} must be a whole number.") from None
    if not 0 <= class_id <= MAX_CLASS_ID:
        raise DatasetError(
            f"The class id {class_id} in {where} must lie in 0..{MAX_CLASS_ID} "
            "(masks are 8- or 16-bit PNGs)."
        )
    return class_id


def _class_table(classes: object, where: str) -> dict[int, str]:
    """Accept {id: name}, a list of names (index = id), or a list of objects with id, name."""
    if isinstance(classes, dict):
        return {_class_id(k, where): str(v) for k, v in classes.items()}
    if not isinstance(classes, list | tuple):
        raise DatasetError(f"The class table of {where} must be a list or a mapping of classes.")
    if len(classes) > MAX_CLASS_ID + 1:
        raise DatasetError(
            f"The class table of {where} names more than {MAX_CLASS_ID + 1} classes."
        )
    table: dict[int, str] = {}
    for index, item in enumerate(classes):
        if isinstance(item, str):
            table[index] = item
        elif isinstance(item, dict):
            table[_class_id(item["id"], where)] = str(item["name"])
        else:
            table[_class_id(item.id, where)] = str(item.name)
    if not table:
        raise DatasetError(f"The class table of {where} is empty.")
    return table


def _stem_index(folder: Path, suffixes: tuple[str, ...]) -> dict[str, Path]:
    files: dict[str, Path] = {}
    for path in sorted(folder.rglob("*")):
        if path.is_file() and path.suffix.lower() in suffixes:
            key = path.relative_to(folder).with_suffix("").as_posix()
            if key in files:
                raise DatasetError(
                    f"{files[key]} and {path} share the name '{key}'; keep one of them."
                )
            files[key] = path
    return files


def _pair(images: dict[str, Path], masks: dict[str, Path], mask_dir: Path) -> list[Sample]:
    samples = []
    for key, image_path in images.items():
        mask_path = masks.get(key)
        if mask_path is None:
            raise DatasetError(
                f"The image {image_path} has no mask; expected {mask_dir / (key + '.png')}."
            )
        samples.append(Sample(key=key, image_path=image_path, mask_path=mask_path))
    return samples


def _open_folder(spec: str, root: Path) -> Dataset:
    image_dir, mask_dir = root / "images", root / "masks"
    for folder in (image_dir, mask_dir):
        if not folder.is_dir():
            raise DatasetError(
                f"The folder {folder} is missing; a folder: dataset needs images/ and masks/."
            )
    classes, groups = read_classes_file(root)
    images = _stem_index(image_dir, _IMAGE_SUFFIXES)
    masks = _stem_index(mask_dir, (".png",))
    samples = _pair(images, masks, mask_dir)
    orphans = sorted(set(masks) - set(images))
    if orphans:
        raise DatasetError(
            f"The mask {masks[orphans[0]]} has no image; expected {image_dir / orphans[0]}.png "
            "or .jpg."
        )
    return Dataset(spec, "folder", classes, groups, len(samples), tuple(samples))


def read_classes_file(root: Path) -> tuple[dict[int, str], dict[str, tuple[str, ...]]]:
    """Classes and groups from ``classes.json`` (the simulator's export) or ``classes.txt``."""
    json_path, txt_path = root / "classes.json", root / "classes.txt"
    if json_path.is_file():
        try:
            data = json.loads(json_path.read_text(encoding="utf-8"))
            classes = _class_table(data["classes"], str(json_path))
            groups: dict[str, list[str]] = {
                str(k): [str(v) for v in vals] for k, vals in (data.get("groups") or {}).items()
            }
            for item in data["classes"]:
                group = item.get("group") if isinstance(item, dict) else None
                if group and str(item["name"]) not in groups.setdefault(str(group), []):
                    groups[str(group)].append(str(item["name"]))
        except (ValueError, KeyError, TypeError, AttributeError) as exc:
            raise DatasetError(
                f"Cannot read {json_path}: {exc}; it must be "
                '{"classes": [{"id": 0, "name": "sky", "group": null}, ...], "groups": {...}}.'
            ) from exc
        return classes, {k: tuple(v) for k, v in groups.items()}
    if txt_path.is_file():
        return _read_id_name_lines(txt_path), {}
    raise DatasetError(
        f"The dataset folder {root} has no classes.json or classes.txt; add one that names "
        "each class id."
    )


def _read_id_name_lines(path: Path) -> dict[int, str]:
    classes: dict[int, str] = {}
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split(maxsplit=1)
        if len(parts) != 2 or not parts[0].isdigit():
            raise DatasetError(f"Line {number} of {path} must read 'ID NAME', not '{line}'.")
        classes[_class_id(parts[0], f"line {number} of {path}")] = parts[1].strip()
    if not classes:
        raise DatasetError(f"The class file {path} names no class.")
    return classes


def _find_file(root: Path, name: str) -> Path | None:
    direct = root / name
    if direct.is_file():
        return direct
    return next(iter(sorted(root.rglob(name))), None)


def _open_rugd(spec: str, root: Path) -> Dataset:
    frames, annotations = root / "RUGD_frames-with-annotations", root / "RUGD_annotations"
    for folder in (frames, annotations):
        if not folder.is_dir():
            raise DatasetError(
                f"The folder {folder} is missing; rugd: expects RUGD_frames-with-annotations/ "
                "and RUGD_annotations/."
            )
    colormap = _find_file(root, "RUGD_annotation-colormap.txt")
    if colormap is None:
        raise DatasetError(
            f"RUGD_annotation-colormap.txt is missing under {root}; it comes with the RUGD "
            "annotations."
        )
    classes: dict[int, str] = {}
    colors: dict[int, int] = {}
    for number, line in enumerate(colormap.read_text(encoding="utf-8").splitlines(), 1):
        parts = line.split()
        if not parts:
            continue
        if len(parts) < 5 or not all(p.isdigit() for p in [parts[0], *parts[-3:]]):
            raise DatasetError(
                f"Line {number} of {colormap} must read 'ID NAME R G B', not '{line.strip()}'."
            )
        class_id = int(parts[0])
        r, g, b = (int(p) for p in parts[-3:])
        classes[class_id] = " ".join(parts[1:-3])
        colors[(r << 16) | (g << 8) | b] = class_id
    images = _stem_index(frames, (".png",))
    masks = _stem_index(annotations, (".png",))
    samples = [
        Sample(key=s.key, image_path=s.image_path, mask_path=s.mask_path, colors=colors)
        for s in _pair(images, masks, annotations)
    ]
    return Dataset(spec, "rugd", classes, {}, len(samples), tuple(samples))


def _open_rellis(spec: str, root: Path) -> Dataset:
    label_dirs = sorted(p for p in root.rglob("pylon_camera_node_label_id") if p.is_dir())
    if not label_dirs:
        raise DatasetError(
            f"No pylon_camera_node_label_id/ folder under {root}; rellis: expects the RELLIS-3D "
            "image archive (<seq>/pylon_camera_node/ and <seq>/pylon_camera_node_label_id/)."
        )
    custom = root / "classes.txt"
    classes = _read_id_name_lines(custom) if custom.is_file() else dict(_RELLIS_CLASSES)
    samples: list[Sample] = []
    for label_dir in label_dirs:
        image_dir = label_dir.parent / "pylon_camera_node"
        prefix = label_dir.parent.relative_to(root).as_posix()
        masks = _stem_index(label_dir, (".png",))
        images = _stem_index(image_dir, _IMAGE_SUFFIXES) if image_dir.is_dir() else {}
        for key, path in images.items():
            if key not in masks:
                raise DatasetError(
                    f"The image {path} has no label; expected {label_dir / (key + '.png')}."
                )
        for key, mask_path in masks.items():
            if key not in images:
                raise DatasetError(
                    f"The label {mask_path} has no image; expected {image_dir / key}.jpg."
                )
            full_key = f"{prefix}/{key}" if prefix != "." else key
            samples.append(Sample(key=full_key, image_path=images[key], mask_path=mask_path))
    return Dataset(spec, "rellis", classes, {}, len(samples), tuple(samples))


def _open_goose(spec: str, root: Path) -> Dataset:
    mapping = _find_file(root, "goose_label_mapping.csv")
    if mapping is None:
        raise DatasetError(
            f"goose_label_mapping.csv is missing under {root}; it comes with every GOOSE archive."
        )
    classes: dict[int, str] = {}
    with mapping.open(newline="", encoding="utf-8") as handle:
        for row in csv.DictReader(handle):
            try:
                classes[int(row["label_key"])] = row["class_name"].strip()
            except (KeyError, TypeError, ValueError) as exc:
                raise DatasetError(
                    f"Cannot read {mapping}: it needs the columns class_name and label_key."
                ) from exc
    label_files = sorted(root.rglob("*_labelids.png"))
    samples: list[Sample] = []
    label_dirs: set[Path] = set()
    matched: set[Path] = set()
    for label_path in label_files:
        parts = label_path.relative_to(root).parts
        if "labels" not in parts:
            raise DatasetError(
                f"The label {label_path} is not below a labels/ folder; goose: expects "
                "labels/<split>/<seq>/ beside images/<split>/<seq>/."
            )
        at = len(parts) - 1 - parts[::-1].index("labels")
        image_dir = root.joinpath(*parts[:at], "images", *parts[at + 1 : -1])
        label_dirs.add(label_path.parent)
        name = label_path.name[: -len("_labelids.png")]
        image_path = next(
            (
                image_dir / f"{name}{suffix}{ext}"
                for suffix in _GOOSE_CAMERA_SUFFIXES
                for ext in _IMAGE_SUFFIXES
                if (image_dir / f"{name}{suffix}{ext}").is_file()
            ),
            None,
        )
        if image_path is None:
            raise DatasetError(
                f"The label {label_path} has no image; expected {image_dir / name}"
                "_windshield_vis.png (or another camera suffix)."
            )
        matched.add(image_path)
        key = "/".join([*parts[at + 1 : -1], name])
        samples.append(Sample(key=key, image_path=image_path, mask_path=label_path))
    for label_dir in label_dirs:
        parts = label_dir.relative_to(root).parts
        at = len(parts) - 1 - parts[::-1].index("labels")
        image_dir = root.joinpath(*parts[:at], "images", *parts[at + 1 :])
        for image_path in sorted(image_dir.glob("*")):
            if image_path.suffix.lower() in _IMAGE_SUFFIXES and image_path not in matched:
                raise DatasetError(
                    f"The image {image_path} has no label; expected a *_labelids.png for it in "
                    f"{label_dir}."
                )
    return Dataset(spec, "goose", classes, {}, len(samples), tuple(samples))
