"""The ``lseg-mini`` network (LSeg's design at robot scale) and its ONNX export.

A small U-Net (3x3 conv + BN + ReLU, down to 1/16, one dilated block, decoder back to 1/2 with
skips, 1x1 head) gives L2-normalised pixel embeddings of a 160x120 input at 80x60; a learned
Linear(384->64) maps frozen MiniLM sentence embeddings into that space;
logits = learned scale x cosine(pixel, text).

``width`` scales every layer's channels and ``context`` adds dilated 3x3 blocks (dilation
4, 8, ...) at 1/16, widening what each pixel sees of the scene: a model that can carry more
texture variety, trained from scratch; ``width=1, context=0`` is the shipped network.
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

import torch
from torch import nn
from torch.nn import functional as F

from adverbnav.perception.lseg_mini import INPUT_HEIGHT, INPUT_WIDTH
from adverbnav.perception.text_encoder import EMBED_DIM

__all__ = ["LSegNet", "export_onnx"]

MEAN = (0.485, 0.456, 0.406)
STD = (0.229, 0.224, 0.225)


def _conv(cin: int, cout: int, stride: int = 1, dilation: int = 1) -> nn.Sequential:
    return nn.Sequential(
        nn.Conv2d(cin, cout, 3, stride=stride, padding=dilation, dilation=dilation, bias=False),
        nn.BatchNorm2d(cout),
        nn.ReLU(inplace=True),
    )


class LSegNet(nn.Module):
    """Image -> unit pixel embeddings at 1/2 resolution; text -> the same space; a scale."""

    def __init__(
        self, embed_dim: int = 64, text_dim: int = EMBED_DIM, width: float = 1.0, context: int = 0
    ) -> None:
        super().__init__()
        self.width, self.context = width, context
        c1, c2, c3, c4, d2, d1 = (
            max(8, 8 * round(c * width / 8)) for c in (24, 48, 96, 160, 64, 32)
        )
        self.enc1 = nn.Sequential(_conv(3, c1, 2), _conv(c1, c1))
        self.enc2 = nn.Sequential(_conv(c1, c2, 2), _conv(c2, c2))
        self.enc3 = nn.Sequential(_conv(c2, c3, 2), _conv(c3, c3))
        self.enc4 = nn.Sequential(
            _conv(c3, c4, 2),
            _conv(c4, c4, dilation=2),
            *(_conv(c4, c4, dilation=4 * 2**k) for k in range(context)),
        )
        self.dec3 = _conv(c4 + c3, c3)
        self.dec2 = _conv(c3 + c2, d2)
        self.dec1 = _conv(d2 + c1, d1)
        self.head = nn.Conv2d(d1, embed_dim, 1)
        self.text_proj = nn.Linear(text_dim, embed_dim)
        self.log_scale = nn.Parameter(torch.tensor(math.log(10.0)))
        self.register_buffer("mean", torch.tensor(MEAN).view(1, 3, 1, 1) * 255.0)
        self.register_buffer("std", torch.tensor(STD).view(1, 3, 1, 1) * 255.0)

    def pixel_embeddings(self, image: torch.Tensor) -> torch.Tensor:
        """uint8/float [B, 3, H, W] in 0..255 -> unit embeddings [B, D, H/2, W/2]."""
        x = (image.float() - self.mean) / self.std
        e1 = self.enc1(x)
        e2 = self.enc2(e1)
        e3 = self.enc3(e2)
        e4 = self.enc4(e3)
        d3 = F.interpolate(e4, size=e3.shape[-2:], mode="bilinear", align_corners=False)
        d3 = self.dec3(torch.cat([d3, e3], dim=1))
        d2 = F.interpolate(d3, size=e2.shape[-2:], mode="bilinear", align_corners=False)
        d2 = self.dec2(torch.cat([d2, e2], dim=1))
        d1 = F.interpolate(d2, size=e1.shape[-2:], mode="bilinear", align_corners=False)
        d1 = self.dec1(torch.cat([d1, e1], dim=1))
        return F.normalize(self.head(d1).float(), dim=1)

    def text_embeddings(self, text: torch.Tensor) -> torch.Tensor:
        """MiniLM embeddings [Q, 384] -> unit joint-space embeddings [Q, D]."""
        return F.normalize(self.text_proj(text.float()), dim=-1)

    def scale(self) -> torch.Tensor:
        """The logit scale (inverse temperature), kept in [1, 100]."""
        return self.log_scale.exp().clamp(1.0, 100.0)

    def forward(self, image: torch.Tensor, text: torch.Tensor) -> torch.Tensor:
        """Logits [B, Q, H/2, W/2] of every pixel against every text row."""
        pixels = self.pixel_embeddings(image)
        texts = self.text_embeddings(text)
        return self.scale() * torch.einsum("bdhw,qd->bqhw", pixels, texts)


class _OnnxWrapper(nn.Module):
    """The exported graph: uint8 image [1, H, W, 3] RGB + text [Q, 384] -> probs [1, Q, h, w]."""

    def __init__(self, net: LSegNet) -> None:
        super().__init__()
        self.net = net

    def forward(self, image: torch.Tensor, text: torch.Tensor) -> torch.Tensor:
        logits = self.net(image.permute(0, 3, 1, 2), text)
        return torch.softmax(logits, dim=1)


def export_onnx(net: LSegNet, path: Path, metadata: dict[str, str] | None = None) -> Path:
    """Write ``net`` as the ONNX file ``lseg-mini`` runs (atomically: temp file, rename)."""
    import warnings

    import onnx

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    wrapper = _OnnxWrapper(net).eval()
    image = torch.zeros(1, INPUT_HEIGHT, INPUT_WIDTH, 3, dtype=torch.uint8)
    text = torch.zeros(3, EMBED_DIM)
    fd, tmp = tempfile.mkstemp(prefix=path.stem, suffix=".onnx.tmp", dir=path.parent)
    os.close(fd)
    try:
        with warnings.catch_warnings(), torch.no_grad():
            warnings.simplefilter("ignore")
            torch.onnx.export(
                wrapper,
                (image, text),
                tmp,
                input_names=["image", "text"],
                output_names=["probs"],
                dynamic_axes={"text": {0: "queries"}, "probs": {1: "queries"}},
                opset_version=17,
                dynamo=False,
            )
        model = onnx.load(tmp)
        meta = {"input_height": str(INPUT_HEIGHT), "input_width": str(INPUT_WIDTH)}
        meta.update(metadata or {})
        for key, value in meta.items():
            entry = model.metadata_props.add()
            entry.key, entry.value = key, value
        onnx.save(model, tmp)
        os.chmod(tmp, 0o644)  # mkstemp makes it private; weights are package data
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
