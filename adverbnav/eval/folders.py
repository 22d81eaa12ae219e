"""Data sets on disk: our folder layout (the simulator's export), RUGD, RELLIS-3D and GOOSE.

Each reader lists the files, pairs each image with its mask (an image without a mask is an
error naming it) and reads the class table; pixels are read only when a sample is loaded.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

from adverbnav.errors import DatasetError
from adverbnav.eval.samples import Dataset, Sample

__all__ = [
    "MAX_CLASS_ID",
    "class_id",
    "class_table",
    "open_folder",
    "open_goose",
    "open_rellis",
    "open_rugd",
    "read_classes_file",
]

_IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg")
_GOOSE_CAMERA_SUFFIXES = ("_windshield_vis", "_front", "_camera_left", "_realsense", "")
_RELLIS_CLASSES = {
    0: "void", 1: "dirt", 3: "grass", 4: "tree", 5: "pole", 6: "water", 7: "sky",
    8: "vehicle", 9: "object", 10: "asphalt", 12: "building", 15: "log", 17: "person",
    18: "fence", 19: "bush", 23: "concrete", 27: "barrier", 31: "puddle", 33: "mud",
    34: "rubble",
}  # fmt: skip


MAX_CLASS_ID = 65535
"""Largest class id: masks are 8- or 16-bit PNGs."""


def class_id(value: object, where: str) -> int:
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


def class_table(classes: object, where: str) -> dict[int, str]:
    """Accept {id: name}, a list of names (index = id), or a list of objects with id, name."""
    if isinstance(classes, dict):
        return {class_id(k, where): str(v) for k, v in classes.items()}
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
            table[class_id(item["id"], where)] = str(item["name"])
        else:
            table[class_id(item.id, where)] = str(item.name)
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


def _require_folders(folders: tuple[Path, ...], layout: str) -> None:
    """The first of ``folders`` that is missing is one sentence ending in what ``layout`` needs."""
    for folder in folders:
        if not folder.is_dir():
            raise DatasetError(f"The folder {folder} is missing; {layout}.")


def open_folder(spec: str, root: Path) -> Dataset:
    image_dir, mask_dir = root / "images", root / "masks"
    _require_folders((image_dir, mask_dir), "a folder: dataset needs images/ and masks/")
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
            classes = class_table(data["classes"], str(json_path))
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
        classes[class_id(parts[0], f"line {number} of {path}")] = parts[1].strip()
    if not classes:
        raise DatasetError(f"The class file {path} names no class.")
    return classes


def _find_file(root: Path, name: str) -> Path | None:
    direct = root / name
    if direct.is_file():
        return direct
    return next(iter(sorted(root.rglob(name))), None)


def open_rugd(spec: str, root: Path) -> Dataset:
    frames, annotations = root / "RUGD_frames-with-annotations", root / "RUGD_annotations"
    _require_folders(
        (frames, annotations), "rugd: expects RUGD_frames-with-annotations/ and RUGD_annotations/"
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


def open_rellis(spec: str, root: Path) -> Dataset:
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


def open_goose(spec: str, root: Path) -> Dataset:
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
