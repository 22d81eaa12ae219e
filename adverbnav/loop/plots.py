"""Figures and the video of a run folder; they only read what the run recorded."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from adverbnav.plan import Plan

__all__ = ["speed_plot", "top_view", "view_limits", "write_video"]


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def top_view(
    path: Path,
    sim: Any,
    rows: list[list[Any]],
    leg_switches: list[tuple[float, float]],
    failures: list[tuple[float, float, str]],
) -> None:
    """The world from above, the true trajectory coloured by speed, leg switches, failures."""
    plt = _pyplot()
    image, extent = sim.world.top_view()
    data = np.array([r[:5] for r in rows], dtype=float) if rows else np.zeros((0, 5))
    xlim, ylim = view_limits(extent, data[:, 1:3])
    fig, ax = plt.subplots(figsize=_figure_size(xlim, ylim), dpi=110)
    ax.imshow(image, extent=extent, origin="upper")
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    if len(data):
        points = ax.scatter(data[:, 1], data[:, 2], c=data[:, 4], s=4, cmap="viridis", vmin=0)
        fig.colorbar(
            points, ax=ax, orientation="horizontal", fraction=0.06, pad=0.18,
            label="true speed (m/s)",
        )  # fmt: skip
    for i, (x, y) in enumerate(leg_switches):
        ax.plot(x, y, marker="D", color="white", markeredgecolor="black", markersize=8)
        ax.annotate(
            f"leg {i + 2}", (x, y), textcoords="offset points", xytext=(6, 6), color="white"
        )
    for x, y, kind in failures:
        ax.plot(x, y, marker="X", color="red", markersize=12)
        ax.annotate(kind, (x, y), textcoords="offset points", xytext=(6, -12), color="red")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Top view: trajectory coloured by speed")
    fig.savefig(path, bbox_inches="tight", pad_inches=0.1)
    plt.close(fig)


def view_limits(
    extent: tuple[float, float, float, float], path_xy: np.ndarray, pad: float = 15.0
) -> tuple[tuple[float, float], tuple[float, float]]:
    """x and y limits around the driven path (the whole world when nothing was driven)."""
    if not len(path_xy):
        return (extent[0], extent[1]), (extent[2], extent[3])
    lo, hi = path_xy.min(axis=0) - pad, path_xy.max(axis=0) + pad
    return (
        (max(extent[0], lo[0]), min(extent[1], hi[0])),
        (max(extent[2], lo[1]), min(extent[3], hi[1])),
    )


def _figure_size(xlim: tuple[float, float], ylim: tuple[float, float]) -> tuple[float, float]:
    """Inches that follow the view's aspect ratio (8 in along the longer side), so the
    figure is not mostly margin; room is kept for the axes, title and colour bar."""
    width, height = xlim[1] - xlim[0], ylim[1] - ylim[0]
    scale = 8.0 / max(width, height, 1e-6)
    return max(width * scale, 3.0) + 1.0, max(height * scale, 2.0) + 2.0


def speed_plot(path: Path, rows: list[list[Any]], plan: Plan) -> None:
    """True and estimated speed over time with the leg's cap and the navigator's cap."""
    plt = _pyplot()
    data = np.array([r[:17] for r in rows], dtype=float) if rows else np.zeros((0, 17))
    fig, ax = plt.subplots(figsize=(9, 4), dpi=110)
    if len(data):
        t = data[:, 0]
        ax.plot(t, data[:, 4], label="true speed", color="black")
        ax.plot(t, data[:, 9], label="estimated speed", color="tab:blue", alpha=0.7)
        ax.step(t, data[:, 16], where="post", label="leg speed (from the plan)", color="tab:red")
        ax.step(
            t,
            data[:, 15],
            where="post",
            label="cap given to the MPC",
            color="tab:orange",
            alpha=0.6,
        )
        for k in np.flatnonzero(np.diff(data[:, 14]) != 0):
            ax.axvline(t[k + 1], color="gray", linestyle=":")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("speed (m/s)")
    ax.set_title(f"Speed and caps over {len(plan.legs)} leg(s)")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def write_video(path: Path, frames: list[np.ndarray], fps: int) -> Path:
    """MP4 through imageio-ffmpeg; a GIF beside it is the fallback if ffmpeg fails."""
    import imageio.v2 as imageio

    try:
        with imageio.get_writer(
            path, fps=fps, codec="libx264", macro_block_size=8, quality=6
        ) as writer:
            for frame in frames:
                writer.append_data(frame)
        return path
    except (RuntimeError, OSError, ValueError):
        gif = path.with_suffix(".gif")
        imageio.mimsave(gif, frames[::2], duration=2.0 / fps)
        if path.exists():
            path.unlink()
        return gif
