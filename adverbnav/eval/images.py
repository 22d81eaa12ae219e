"""Reading the files of a data set: RGB images, integer label PNGs and colour-coded masks,
each checked by its first bytes and its size before it is decoded (one sentence on bad input)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from adverbnav.errors import DatasetError

__all__ = [
    "MAX_IMAGE_PIXELS",
    "check_file_kind",
    "decode_colors",
    "read_image",
    "read_label_png",
    "read_rgb_png",
]

MAX_IMAGE_PIXELS = 64_000_000
"""Largest image or mask read (pixels): 64 Mpixel, several times any camera data set."""
_PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
_JPEG_MAGIC = b"\xff\xd8\xff"


def check_file_kind(path: Path, what: str, png_only: bool) -> None:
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
    return _read_colour(path, "image", png_only=False)


def _read_colour(path: Path, what: str, png_only: bool) -> np.ndarray:
    """An RGB uint8 image from a checked PNG (or JPEG unless ``png_only``) file."""
    import cv2

    check_file_kind(path, what, png_only=png_only)
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if image is None:
        kind = "a PNG" if png_only else "a PNG or JPEG"
        raise DatasetError(f"Cannot read the {what} {path}; check that it is {kind} file.")
    return cv2.cvtColor(image, cv2.COLOR_BGR2RGB)


def read_label_png(path: Path, what: str = "mask") -> np.ndarray:
    """A single-channel integer PNG (class ids or query indices) as uint8 or uint16 [H, W].

    A three-channel PNG whose channels are equal (a grey image saved as RGB) is accepted.
    """
    import cv2

    check_file_kind(path, what, png_only=True)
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


def read_rgb_png(path: Path) -> np.ndarray:
    """An RGB uint8 image from a PNG file (a colour-coded mask)."""
    return _read_colour(path, "colour mask", png_only=True)


def decode_colors(rgb: np.ndarray, colors: dict[int, int], path: Path) -> np.ndarray:
    """Class ids of a colour-coded mask (``colors``: packed 0xRRGGBB -> id); an unlisted colour is one sentence."""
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
