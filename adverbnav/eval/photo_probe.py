"""A small labelled probe of real photographs: outdoor scenes from Debian's wallpaper packages.

No labelled real off-road images install here, but three Debian wallpaper packages carry
photographs of ground a robot could drive on: a meadow below a wooded mountain and a dirt trail
through alpine grass (``lomiri-wallpapers-16.04``, CC BY 4.0, Aitzol Berasategi), a footpath on
a forest floor of grass and moss (``plasma-workspace-wallpapers``, LGPL-3, Risto Saukonpää) and a
motorway with a grass verge under a storm (``mate-backgrounds``, GPL-2+, Sergey Nazarov).
:data:`PHOTOS` names each file by package, path and SHA-256 and labels it coarsely with
polygons on the 320x240 frame cut from its centre (4:3). The labels were drawn by the project
before any Dice was computed on them (after a first look at which classes two weights files
gave the lower halves), and nothing was tuned on them; a band of
:data:`BOUNDARY_BAND_PX` pixels along every label edge is ``void`` (left out of every score),
since the polygons follow the edges only roughly.

It is a probe, not a data set: four photographs say where a segmenter fails on real ground, not
how often. ``build_probe`` writes a ``folder:`` data set (``images/``, ``masks/``,
``classes.json``) and ``classmap.yaml`` (``void`` ignored) for ``eval-seg``:

    apt-get download lomiri-wallpapers-16.04 plasma-workspace-wallpapers mate-backgrounds
    for deb in *.deb; do dpkg-deb -x "$deb" ROOT; done
    python -m adverbnav.eval.photo_probe ROOT OUT
    adverbnav eval-seg --dataset folder:OUT --class-map OUT/classmap.yaml --queries grass,other \\
        --segmenters lseg-mini,prior:bottom=0.4,oracle:all-but=sky
"""

from __future__ import annotations

import hashlib
import json
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from adverbnav.errors import DatasetError

__all__ = ["BOUNDARY_BAND_PX", "CLASSES", "PHOTOS", "ProbePhoto", "build_probe", "label_image"]

FRAME_SIZE = (320, 240)
"""Width and height of the probe frames (the camera's frame size)."""

BOUNDARY_BAND_PX = 3
"""Pixels on each side of a label edge that are ``void``."""

CLASSES: dict[int, str] = {
    0: "void", 1: "sky", 2: "grass", 3: "dirt road", 4: "asphalt road", 5: "trees", 6: "rock",
    7: "barrier",
}  # fmt: skip
"""Class ids of the probe's masks."""

GROUPS = {"road": ["dirt road", "asphalt road"]}
"""Groups a query may name (``road`` scores both road surfaces)."""

Polygon = tuple[tuple[int, int], ...]


@dataclass(frozen=True)
class ProbePhoto:
    """One photograph: where it is, whose it is, and its labels on the 320x240 centre cut."""

    name: str
    package: str
    path: str
    sha256: str
    credit: str
    regions: tuple[tuple[str, Polygon], ...]
    """(class name, polygon) pairs, painted in order: a later one covers an earlier one."""

    @property
    def stem(self) -> str:
        """The file name (no suffix) of its image and mask in the probe folder."""
        return self.name.replace(" ", "_")


PHOTOS: tuple[ProbePhoto, ...] = (
    ProbePhoto(
        name="meadow",
        package="lomiri-wallpapers-16.04",
        path="usr/share/backgrounds/aitzgorri_by_Aitzol_Berasategi.jpg",
        sha256="66268e7b48f8854d",
        credit="Aitzol Berasategi, 2018, CC BY 4.0 (lomiri-wallpapers-16.04)",
        regions=(
            ("sky", ((0, 0), (320, 0), (320, 44), (300, 38), (250, 32), (170, 26), (130, 32),
                     (100, 33), (60, 42), (0, 50))),
            ("rock", ((0, 50), (60, 42), (100, 33), (130, 32), (170, 26), (250, 32), (300, 38),
                      (320, 44), (320, 100), (290, 100), (270, 110), (262, 120), (250, 95),
                      (240, 100), (235, 130), (215, 135), (200, 125), (160, 110), (100, 95),
                      (40, 72), (0, 62))),
            ("trees", ((0, 62), (40, 72), (100, 95), (160, 110), (200, 125), (215, 135),
                       (235, 130), (240, 100), (250, 95), (262, 120), (270, 110), (290, 100),
                       (320, 100), (320, 175), (300, 170), (230, 160), (200, 156), (100, 150),
                       (0, 143))),
            ("grass", ((0, 143), (100, 150), (200, 156), (230, 160), (300, 170), (320, 175),
                       (320, 240), (0, 240))),
        ),
    ),
    ProbePhoto(
        name="alpine trail",
        package="lomiri-wallpapers-16.04",
        path="usr/share/backgrounds/picosdeeuropa_by_Aitzol_Berasategi.jpg",
        sha256="414d0072b2f6f2c5",
        credit="Aitzol Berasategi, 2018, CC BY 4.0 (lomiri-wallpapers-16.04)",
        regions=(
            ("sky", ((0, 0), (320, 0), (320, 32), (290, 38), (260, 48), (220, 56), (190, 46),
                     (160, 48), (140, 55), (130, 75), (110, 95), (95, 95), (75, 82), (50, 70),
                     (20, 50), (0, 45))),
            ("rock", ((0, 45), (20, 50), (50, 70), (75, 82), (95, 95), (110, 95), (130, 75),
                      (140, 55), (160, 48), (190, 46), (220, 56), (260, 48), (290, 38),
                      (320, 32), (320, 158), (270, 150), (220, 146), (170, 140), (130, 136),
                      (100, 120), (70, 112), (0, 104))),
            ("grass", ((0, 104), (70, 112), (100, 120), (130, 136), (170, 140), (220, 146),
                       (270, 150), (320, 158), (320, 240), (0, 240))),
            ("dirt road", ((30, 240), (150, 240), (120, 195), (110, 170), (138, 147),
                           (128, 145), (85, 166), (50, 198))),
            ("void", ((92, 240), (112, 240), (106, 200), (100, 178), (94, 182), (92, 205))),
            ("void", ((0, 205), (45, 178), (80, 158), (128, 141), (132, 146), (85, 168),
                      (50, 194), (28, 240), (0, 240))),
            ("void", ((150, 154), (164, 154), (164, 166), (150, 166))),
            ("void", ((240, 210), (262, 210), (262, 230), (240, 230))),
        ),
    ),
    ProbePhoto(
        name="forest path",
        package="plasma-workspace-wallpapers",
        path="usr/share/wallpapers/Path/contents/images/1280x1024.jpg",
        sha256="7477457d7f17b736",
        credit="Risto Saukonpää, LGPL-3 (plasma-workspace-wallpapers, Path)",
        regions=(
            ("trees", ((0, 0), (320, 0), (320, 118), (0, 118))),
            ("grass", ((0, 124), (320, 124), (320, 240), (0, 240))),
            ("dirt road", ((48, 240), (80, 240), (73, 205), (70, 172), (78, 150), (86, 128),
                           (81, 127), (68, 148), (56, 172), (50, 205))),
        ),
    ),
    ProbePhoto(
        name="motorway",
        package="mate-backgrounds",
        path="usr/share/backgrounds/mate/nature/Storm.jpg",
        sha256="77ca53077831d323",
        credit="Sergey Nazarov, 2008, GPL-2+ (mate-backgrounds, Storm)",
        regions=(
            ("sky", ((0, 0), (320, 0), (320, 140), (0, 140))),
            ("barrier", ((0, 165), (320, 167), (320, 182), (0, 180))),
            ("grass", ((0, 185), (320, 187), (320, 196), (0, 194))),
            ("asphalt road", ((0, 200), (320, 202), (320, 240), (0, 240))),
        ),
    ),
)  # fmt: skip
"""The probe's photographs; pixels no region covers are ``void``."""


def centre_cut(image: np.ndarray) -> np.ndarray:
    """The largest 4:3 cut from the centre of ``image``, resized to :data:`FRAME_SIZE`."""
    import cv2

    height, width = image.shape[:2]
    if width * 3 > height * 4:
        cut = height * 4 // 3
        image = image[:, (width - cut) // 2 : (width - cut) // 2 + cut]
    else:
        cut = width * 3 // 4
        image = image[(height - cut) // 2 : (height - cut) // 2 + cut]
    return cv2.resize(image, FRAME_SIZE, interpolation=cv2.INTER_AREA)


def label_image(
    regions: tuple[tuple[str, Polygon], ...], band: int = BOUNDARY_BAND_PX
) -> np.ndarray:
    """uint8 class ids [240, 320] of ``regions`` painted in order; label edges ``void``."""
    import cv2

    ids = {name: class_id for class_id, name in CLASSES.items()}
    labels = np.zeros(FRAME_SIZE[::-1], dtype=np.uint8)
    for name, polygon in regions:
        if name not in ids:
            raise DatasetError(f"The probe region class '{name}' is not one of {sorted(ids)}.")
        cv2.fillPoly(labels, [np.asarray(polygon, dtype=np.int32)], int(ids[name]))
    if band > 0:
        kernel = np.ones((2 * band + 1, 2 * band + 1), dtype=np.uint8)
        edge = cv2.dilate(labels, kernel) != cv2.erode(labels, kernel)
        labels[edge] = 0
    return labels


def _source_image(root: Path, photo: ProbePhoto) -> np.ndarray:
    from PIL import Image

    path = root / photo.path
    if not path.is_file():
        raise DatasetError(
            f"The probe photograph {path} is missing; extract the Debian package "
            f"{photo.package} into {root} (apt-get download {photo.package}, then "
            f"dpkg-deb -x {photo.package}_*.deb {root})."
        )
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    if not digest.startswith(photo.sha256):
        raise DatasetError(
            f"The probe photograph {path} is not the file the labels were drawn on (SHA-256 "
            f"{digest[:16]}, expected {photo.sha256}); extract {photo.package} again."
        )
    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"))


def build_probe(root: Path, out: Path, photos: tuple[ProbePhoto, ...] = PHOTOS) -> list[Path]:
    """Write the probe as a ``folder:`` data set in ``out`` (a new folder); the image paths.

    Every photograph is checked before anything is written, and the folder appears whole or
    not at all.
    """
    from PIL import Image

    out = Path(out)
    if out.exists():
        raise DatasetError(f"The probe folder {out} exists already; name a new folder.")
    frames = [(photo, centre_cut(_source_image(Path(root), photo))) for photo in photos]
    out.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".probe-", dir=out.parent))
    try:
        (staging / "images").mkdir()
        (staging / "masks").mkdir()
        for photo, frame in frames:
            Image.fromarray(frame).save(staging / "images" / f"{photo.stem}.png")
            mask = label_image(photo.regions)
            Image.fromarray(mask).save(staging / "masks" / f"{photo.stem}.png")
        classes = [{"id": k, "name": v} for k, v in CLASSES.items()]
        (staging / "classes.json").write_text(
            json.dumps({"classes": classes, "groups": GROUPS}, indent=1), encoding="utf-8"
        )
        (staging / "classmap.yaml").write_text("ignore: [void]\n", encoding="utf-8")
        (staging / "SOURCES.txt").write_text(
            "".join(f"{p.name}: {p.path} from {p.package}; {p.credit}\n" for p in photos),
            encoding="utf-8",
        )
        staging.rename(out)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return [out / "images" / f"{photo.stem}.png" for photo in photos]


def main(argv: list[str] | None = None) -> int:
    """``python -m adverbnav.eval.photo_probe ROOT OUT``: write the probe data set."""
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2:
        print("usage: python -m adverbnav.eval.photo_probe ROOT OUT", file=sys.stderr)
        return 2
    try:
        written = build_probe(Path(args[0]), Path(args[1]))
    except DatasetError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print(f"Wrote {len(written)} probe photographs to {args[1]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
